// The push-recovery experiment (the Closed loop issue, `latentwalk push`): a robot standing on a
// stable pose in Bullet or MuJoCo gets a horizontal force on its base at its centre of mass for a
// short time, and a feedback controller (feedback_controllers.h) on the observed state
// (observation.h) through the posture tracker (posture_tracker.h) has to catch it. A trial
// succeeds when the robot never falls and its last observed state is stable by the LP. Typed
// results only: the app writes the tables, JSON and figures.
#pragma once
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "feedback_controllers.h"
#include "model_mismatch.h"
#include "observation.h"
#include "physics_engine.h"
#include "physics_simulation.h"
#include "posture_tracker.h"

namespace lw {

struct PushTrial {
  int trial = 0;  // its index in the sweep (pushTrials' order)
  int start = 0;  // index into the start poses
  int direction = 0;         // its index among the sweep's directions
  double direction_rad = 0;  // of the force in the world's horizontal plane (0: +x, the robot's front)
  double impulse_mps = 0;    // force x duration / robot mass
  std::string method;
  PhysicsEngineKind engine = PhysicsEngineKind::Bullet;
};

struct PushOptions {
  double duration_s = 0.1;  // the push
  double after_s = 3.0;     // physics after the push
  double control_hz = 200;  // controller ticks; at most the physics rate
  double dt_s = 1e-3;       // physics step
  double settle_s = 0.5;    // standing on the start pose (its own contact set) before the push
  std::optional<PostureTrackingGains> gains;  // none: the robot's (postureTrackingGainsFor)
  FeedbackOptions feedback;
  SensorNoise noise;
  std::uint64_t noise_seed = 1;
  // Model mismatch (model_mismatch.h): each start pose and direction gets its own robot, drawn
  // from this seed, the same for every method, engine and impulse (so they compare on it).
  std::optional<std::uint64_t> randomize_seed;
  // The controller observes the state this late (the posture tracker's joint loop does not; its
  // base and contact estimate does).
  double latency_s = 0;
  double fall_angle_rad = 0.8;  // fell: |roll| or |pitch| above this, the base below the config's
                                // fall height, or a knee at the ground
  // Time to stable: from the push's start to the control tick after which every tick is LP-stable
  // with the base slower than this.
  double settled_speed_mps = 0.1;
  // The contact estimate the controller, the tracker and the LP use (contact_estimate.h).
  double contact_debounce_s = 0.02;
  double lift_height_m = 0.01;
  bool record = false;  // keep one SimulationRow per control tick
  // Every this many control ticks the latent predictor's p_stable and the LP's verdict on the
  // observed state are kept for the calibration (0: none; needs a trained model).
  int calibration_every_ticks = 10;
};

struct PushTrialResult {
  PushTrial trial;
  bool fell = false;
  bool stable = false;  // the last observed state, by the LP
  double time_to_stable_s = std::numeric_limits<double>::quiet_NaN();
  int steps = 0;  // touch-downs after the push's start (the contact estimate's, at control ticks)
  int swings = 0;  // steps the controller asked for that the tracker took (capture steps)
  double max_joint_velocity_rad_s = 0;
  double slip_max_m = 0;  // the largest slide of a stance foot's contact point in one contact phase
  std::string error;      // the engine's, when it gave up (counted as a fall)
  std::optional<ModelMismatch> mismatch;  // what the engine simulated, when randomised
  std::vector<std::pair<double, bool>> calibration;  // (latent p_stable, LP verdict) on observed states
  std::vector<SimulationRow> rows;  // PushOptions::record: per control tick, target as the plan columns
  bool success() const { return !fell && stable; }
};

// The start poses: the nominal stance first, then stable four-foot test poses of `data` drawn
// with `seed` (fewer when it holds fewer; none from it when it is null).
std::vector<Snapshot> pushStartPoses(const RobotModel& model, const RobotConfig& config, const Dataset* data, int count,
                                     std::uint64_t seed);

// Every combination in a fixed order (engine, method, impulse, start, direction from outer to
// inner), numbered; directions evenly spaced from 0.
std::vector<PushTrial> pushTrials(int starts, int directions, const std::vector<double>& impulses_mps,
                                  const std::vector<std::string>& methods, const std::vector<PhysicsEngineKind>& engines);

// Throws std::invalid_argument on options no trial can run with (a duration or control rate out
// of range).
void validatePushOptions(const PushOptions& options);

// The seed of a trial's model mismatch (PushOptions::randomize_seed).
std::uint64_t mismatchSeed(std::uint64_t randomize_seed, const PushTrial& trial);

PushTrialResult runPushTrial(const ControllerContext& context, const Snapshot& start, const PushTrial& trial, const PushOptions& options);

// The trials on `threads` threads, results in the trials' order; `progress(done, total)` after
// each; stops between trials when `cancel` is set (the results so far come back).
std::vector<PushTrialResult> runPushTrials(const ControllerContext& context, const std::vector<Snapshot>& starts,
                                           const std::vector<PushTrial>& trials, const PushOptions& options, int threads,
                                           const std::function<void(int, int)>& progress = {},
                                           const std::atomic<bool>* cancel = nullptr);

}  // namespace lw
