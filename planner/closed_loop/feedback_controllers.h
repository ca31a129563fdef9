// Controllers that close the loop around the physics (the Closed loop issue): each control tick
// one of them reads the observed state (observation.h) and sets the posture that the
// stance-aware posture tracker holds (posture_tracker.h). All share one rule: a controller
// corrects only while its own judge calls the observed state unstable (latent-AM and input-AM
// their predictor, nearest_stable the LP) and otherwise holds its last posture, which starts as
// the pose held before the push. The registry below is the one list of them: a new controller is
// one entry there and its class.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dataset.h"
#include "robot_config.h"
#include "robot_model.h"
#include "settings.h"
#include "snapshot.h"
#include "training.h"

namespace lw {

struct FeedbackOptions {
  int am_steps_per_tick = 1;        // gradient steps per control tick (latent-AM, input-AM)
  double am_step = 0.01;            // normalised step per gradient step (the open-loop AM's)
  double stop_probability = 0.999;  // corrects while the predictor's p_stable is at or below this
  // nearest_stable: the joint speed at which the posture moves to the nearest stable pose (rad/s;
  // the paper's feasibility limit).
  double max_joint_velocity = 12.0;
  // latent_am / input_am: encode the observed q, feet and gravity with the statics of that pose
  // (minimum-norm lambda, tau = -J^T lambda: the dataset's own definitions) in place of the
  // engine's measured lambda and tau, which a push moves away from anything the model saw.
  bool static_forces = false;
  // Steps (capture steps): latent_am and input_am lift a standing foot into a swing
  // (PostureTracker::startSwing) once the target their AM steps decode has raised it more than
  // step_lift_m above where it stands. The tracker keeps a standing foot on its anchor whatever
  // the posture's joints say, so the target's raise of each standing foot is the change the AM
  // steps decode for it, summed over the ticks of one correction; the landing is the foot moved
  // by that sum's horizontal part. false: every foot stays where it stands.
  bool steps = true;
  double step_lift_m = 0.02;
  // latent_am_step: a stance goal that steps, added while it corrects on four feet: the stance
  // term (weighted this) of the walk stance that lifts the least-loaded standing foot.
  double step_goal_weight = 1.0;
};

// FeedbackOptions' settings, declared once (settings.h): `latentwalk push`'s flags, its
// results.json record, Python's push keywords and validatePushOptions' check.
using FeedbackSetting = Setting<FeedbackOptions>;
const std::vector<FeedbackSetting>& feedbackSettings();

// What a controller may use: the robot, the trained model (latent_am, input_am) and the dataset
// (nearest_stable: its stable training poses).
struct ControllerContext {
  const RobotModel& model;
  const RobotConfig& config;
  const TrainedModel* trained = nullptr;
  const Dataset* data = nullptr;
};

struct ControlDecision {
  JointVector posture = JointVector::Zero();
  double p_stable = -1;  // the controller's own prediction for the observed state (-1: it has none)
  bool correcting = false;
  int lift_leg = -1;  // a standing leg to lift into a swing this tick (-1: none)
  Eigen::Vector3d landing_in_base = Eigen::Vector3d::Zero();  // where it lands, the observed base's frame
};

class FeedbackController {
 public:
  virtual ~FeedbackController() = default;
  // The pose held before the push (observed after settling).
  virtual void reset(const Snapshot& held) = 0;
  // One control tick on the observed state; dt_s is the control period.
  virtual ControlDecision update(const Snapshot& observed, double dt_s) = 0;
};

struct FeedbackControllerEntry {
  std::string name;
  std::string description;  // one line, for --help and reports
  bool needs_model = false, needs_dataset = false;
  bool in_default_sweep = true;  // `push` runs it unless --methods says otherwise
  std::function<std::unique_ptr<FeedbackController>(const ControllerContext&, const FeedbackOptions&)> make;
};

// Every controller, in the reports' order: latent_am, hold, input_am, nearest_stable, latent_am_step,
// capture_step.
const std::vector<FeedbackControllerEntry>& feedbackControllers();
// The names of the entries in the default sweep, in the registry's order.
std::vector<std::string> defaultPushMethods();
// The entry named `name`, or nullptr.
const FeedbackControllerEntry* findFeedbackController(const std::string& name);
// Throws std::invalid_argument naming an unknown controller or what it needs and lacks.
std::unique_ptr<FeedbackController> makeFeedbackController(const std::string& name, const ControllerContext& context,
                                                           const FeedbackOptions& options);

}  // namespace lw
