// The physics check of a planned motion (docs/method.md "Locomotion", Validation; the Physics
// issue): the robot on a flat ground in Bullet or MuJoCo (physics_engine.h), tracking a planned
// trajectory with the stance-aware controller or joint PD alone (tracking_controller.h).
// Reports what the robot really did: joint tracking, base pose against the plan's, feet, the
// engine's contact forces and contacts, and slip as physics defines it. Not a planner and not a
// renderer.
#pragma once
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact_tracker.h"
#include "model_mismatch.h"
#include "physics_engine.h"
#include "robot_config.h"
#include "robot_model.h"
#include "tracking_controller.h"
#include "trajectory_io.h"

namespace lw {

// Where the base must be for the lowest foot sphere in `contact` (all feet if none) to touch
// the ground (z = 0, or the inclined plane: moved vertically), keeping the state's base x, y and
// orientation.
Eigen::Isometry3d baseOnGround(const RobotModel& model, const Snapshot& state, const GroundPlane& ground = {});

struct SimulationOptions {
  PhysicsEngineKind engine = PhysicsEngineKind::Bullet;
  TrackingMode tracking = TrackingMode::Stance;
  double dt_s = 1e-3;  // docs/method.md, "Engines": kd 20 was clean at 1 ms, chattered at 1/400 s
  JointPdGains gains;  // joint PD of TrackingMode::JointPd
  StanceTrackingGains stance;
  double settle_seconds = 0.5;      // standing on the first pose before tracking starts
  // After the last tick the tracker holds it this long and the walk's end pose (distance, drift,
  // heading, the goal's reached pose) is measured there, where the robot has come to rest: at
  // the last tick it is still moving, its base a smoothing lag behind the plan's (16 mm on the
  // default walk of seed 1, which rests 1 mm past the plan's end; docs/experiments.md, "The
  // standing legs' PD inside the distribution"). 0: measured at the last tick.
  double end_hold_seconds = 0.5;
  GroundPlane ground;               // the engine's ground (ground_plane.h): level by default
  // JointPd only: add gravityFeedforwardTorques of the planned pose. Off by default because on
  // statically unstable poses (evaluate's episode starts) its min-norm forces pull on the
  // ground and it tracked no better than PD alone.
  bool gravity_feedforward = false;
  double fall_height_m = 0.2;       // fell: base frame origin below this above the ground ...
  double fall_angle_rad = 0.8;      // ... or |roll| or |pitch| above this, at any step
  // A foot is in contact by the engine's own force with hysteresis: it touches down when the
  // ground pushes it with more than contact_on_n and lifts when that falls under contact_off_n.
  double contact_on_n = 20;
  double contact_off_n = 5;
  // ... for longer than this (the tracker's 5 ms tick; 0: a single engine step). MuJoCo's lightly
  // loaded feet drop to 0 N for single 1 ms steps while they stay on the ground
  // (docs/experiments.md, "Contact breaks that were not").
  double contact_bridge_s = 0.005;
  // Model mismatch: the engine simulates this robot, the tracker knows the nominal one.
  std::optional<ModelMismatch> mismatch;
  // The tracker sees the base, feet and contact forces this late (its joints at once).
  double latency_s = 0;
  // Set from another thread to stop a run between two ticks (simulateTrajectory throws
  // SimulationCancelled); the studio's Simulate uses it.
  const std::atomic<bool>* cancel = nullptr;
};

struct SimulationCancelled : std::runtime_error {
  SimulationCancelled() : std::runtime_error("simulation cancelled") {}
};

// The options with the robot's own tracking numbers (RobotConfig::tracking): joint PD gains of
// both modes, contact force thresholds, fall height and its stance tracker settings
// (tracking.stance_settings; an unknown key or a value out of range throws
// std::invalid_argument). The defaults above are ANYmal C's.
SimulationOptions simulationOptionsFor(const RobotConfig& config);
void applyTrackingConfig(SimulationOptions& options, const TrackingConfig& tracking);

struct SimulationRow {
  int tick = 0;
  double time_s = 0;  // the trajectory's t of this tick
  JointVector q_planned = JointVector::Zero();
  MeasuredState measured;
  Eigen::Vector4d mean_foot_normal_force_n = Eigen::Vector4d::Zero();  // over the steps since the last row
  FootPositions mean_foot_force_in_world = FootPositions::Zero();      // the same, as vectors
  std::array<bool, kLegs> contact{};                                   // the engine's, with the hysteresis
  Eigen::Vector4d slip_m = Eigen::Vector4d::Zero();                    // slid so far in the current contact phase
  std::array<bool, kLegs> plan_standing{};
  Eigen::Isometry3d plan_base_in_world = Eigen::Isometry3d::Identity();  // offset to the engine's start
  // A closed-loop run's (push trials): the force on the base (world) and the latent predictor's
  // p_stable of the observed state (-1: none). A plan's run leaves them zero and -1.
  Eigen::Vector3d push_force_in_world = Eigen::Vector3d::Zero();
  double p_stable = -1;
};

// One contact phase of one foot in the engine.
struct StancePhase {
  int leg = 0;
  int first_tick = 0, last_tick = 0;  // the first and last ticks with the foot in contact
  double slip_m = 0;  // the contact point's material slide over the ground
};

struct SimulationResult {
  std::string engine;
  std::vector<SimulationRow> rows;  // one per trajectory tick, measured at that tick's time
  double tracking_rms_rad = 0;      // over ticks and joints, measured - planned
  double min_base_height_m = 0;     // base frame origin, every step of settle and tracking
  double max_roll_rad = 0, max_pitch_rad = 0;
  double attitude_error_max_rad = 0;  // largest |roll - plan roll| or |pitch - plan pitch| at a tick
  // Where the robot was put down, before the settle: the tracker aligns the plan to it, so the
  // walk's distance, drift and heading are measured from it (a settle that creeps counts).
  Eigen::Isometry3d start_base_in_world = Eigen::Isometry3d::Identity();
  double distance_m = 0;            // base x at rest (after end_hold_seconds) - base x where it was put down
  double distance_at_last_tick_m = 0;  // base x at the last tick - base x where it was put down
  Eigen::Isometry3d rest_base_in_world = Eigen::Isometry3d::Identity();  // the base at rest (the last tick's without a hold)
  double plan_distance_m = 0;       // the same in the plan
  double heading_change_rad = 0;    // yaw change over the run (to rest) minus the plan's
  double lateral_drift_m = 0;       // base y travel (to rest) minus the plan's
  std::vector<StancePhase> stance_phases;
  double slip_median_m = 0, slip_p95_m = 0, slip_max_m = 0;  // over stance phases
  double foot_slip_m = 0;           // summed over stance phases
  int contact_breaks = 0;           // a foot lost the engine's contact while the plan had it standing
  double force_rms_error_n = 0;     // engine contact force - plan lambda (world), standing feet, per tick
  bool fell = false;
  double settle_drift_m = 0;        // base travel during the settle phase
  double simulated_seconds = 0, wall_seconds = 0;
  double realTimeFactor() const { return wall_seconds > 0 ? simulated_seconds / wall_seconds : 0; }
};


// The trajectory with its last tick held for hold_seconds more: ticks at about its last tick
// spacing (at least min_spacing_s apart; a one-tick trajectory gets one), spread evenly over the
// hold. The tracker reads a simulation's end hold so: the load ramps finish, the support shift and
// the base smoothing settle, and the reference's velocity goes to zero (the last tick's was held
// before). A plan that ends with a foot in the air keeps it there, its swing running on.
Trajectory withEndHold(const Trajectory& trajectory, double hold_seconds, double min_spacing_s = 0);

// Starts the robot on the ground at the first tick, settles standing on that pose, then tracks
// the plan (times from the trajectory's t) and holds its last pose for the end hold (the tracker
// reads it as held ticks: withEndHold). Slip, per contact phase of the engine: the integral
// of the horizontal speed of the foot sphere's material point at the contact,
// v_centre + omega_shank x (-r z), over the phase (rolling is not slip). Throws
// std::invalid_argument on non-increasing times.
SimulationResult simulateTrajectory(const RobotModel& model, const RobotConfig& config, const Trajectory& trajectory,
                                    const SimulationOptions& options);

}  // namespace lw
