// A robot standing in Bullet or MuJoCo under a feedback controller, one physics step at a time
// (the Closed loop and Studio physics issues): the engine, the contact tracker and estimate, the
// posture tracker, the controller and the observation it reads. A push trial (push_recovery.h)
// and the studio's live physics mode both run on it; the forces on the base are the caller's.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "contact_estimate.h"
#include "contact_tracker.h"
#include "feedback_controllers.h"
#include "model_mismatch.h"
#include "observation.h"
#include "posture_tracker.h"
#include "random.h"

namespace lw {

struct PushOptions;

// What the last control tick saw and did.
struct ClosedLoopTick {
  double time_s = 0;  // since settle() ended
  Snapshot observed;  // what the controller read (with latency and noise)
  ContactSet contact{};
  bool observed_stable = false;  // the LP on `observed`
  bool judged_stable = false;    // the LP on the true state (what a trial is judged on)
  ControlDecision decision;      // none (the default) when no controller runs
};

class ClosedLoopSession {
 public:
  // The engine of `kind` (with `mismatch` when given); `options` (the push experiment's: rates,
  // gains, the contact estimate, latency, noise, the fall rule) must outlive the session.
  ClosedLoopSession(const ControllerContext& context, PhysicsEngineKind kind, const PushOptions& options,
                    const std::optional<ModelMismatch>& mismatch = std::nullopt, std::uint64_t noise_seed = 1);

  // Stands the robot on `start` for options.settle_s, the start's own contact set standing, then
  // hands it to the controller `method` ("off": none), which holds the pose the engine settled to.
  void settle(const Snapshot& start, const std::string& method);
  // Another controller from now on, holding the pose the robot has now. "off": the joints go limp.
  // Throws std::invalid_argument on an unknown name or one whose needs the context lacks.
  void setController(const std::string& method);
  const std::string& controller() const { return method_; }

  // A control tick is due before the next physics step.
  bool controlDue() const { return k_ % period_ == 0; }
  // Observes, judges, decides and sets the tracker's target; checks the fall rule.
  void controlTick();
  // One physics step with this force and torque on the base (world; N at its centre of mass,
  // N m about it), then the contacts. The base under the fall height is a fall.
  void physicsStep(const Eigen::Vector3d& force, const Eigen::Vector3d& torque = Eigen::Vector3d::Zero());
  // Both: a control tick when one is due (after a fall too), then a physics step. Returns whether it ticked.
  bool step(const Eigen::Vector3d& force, const Eigen::Vector3d& torque = Eigen::Vector3d::Zero());

  bool fell() const { return fell_; }
  double time() const { return k_ * dt_; }
  double controlPeriod() const { return period_ * dt_; }
  const ClosedLoopTick& lastTick() const { return tick_; }
  const MeasuredState& measured() const { return m_; }
  const ContactSet& contactEstimate() const { return estimate_.contact(); }
  const ContactTracker& contacts() const { return contacts_; }
  const PostureTracker& tracker() const { return tracker_; }
  PhysicsEngine& engine() { return *engine_; }
  double totalMass() const { return engine_->totalMass(); }
  int touchDowns() const { return touch_downs_; }  // feet that joined the contact estimate since settle()
  int swings() const { return swings_; }           // steps the controller asked for that the tracker took
  double slipMax() const { return slip_max_; }     // the largest slide of a contact phase that ended

 private:
  void stepEngine(const Eigen::Vector3d& force, const Eigen::Vector3d& torque);
  bool fallenNow() const;

  const ControllerContext& context_;
  const RobotModel& model_;
  const RobotConfig& config_;
  const PushOptions& o_;
  const int period_;
  const double dt_;
  ContactTracker contacts_;
  ContactEstimate estimate_;
  PostureTracker tracker_;
  LatencyBuffer latency_;
  Rng noise_rng_;
  std::unique_ptr<PhysicsEngine> engine_;
  std::unique_ptr<FeedbackController> controller_;
  std::string method_ = "off";
  MeasuredState m_;
  ClosedLoopTick tick_;
  long k_ = 0;  // physics steps since settle()
  bool fell_ = false, limp_ = false;
  int touch_downs_ = 0, swings_ = 0;
  double slip_max_ = 0;
};

}  // namespace lw
