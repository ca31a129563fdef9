// Bullet physics check of a planned motion (METHOD.md "Locomotion", Validation): ANYmal C as a
// btMultiBody built from the RobotModel (not Bullet's URDF importer) on a flat ground plane,
// its joints driven by PD control towards a planned joint trajectory. Reports what the robot
// really did: joint tracking, base pose, feet and their contact forces. Not a planner and not
// a renderer; Bullet stays behind this header (PhysicsSimulation hides it in its Impl).
#pragma once
#include <memory>
#include <vector>

#include "robot_config.h"
#include "robot_model.h"
#include "trajectory_io.h"

namespace lw {

struct JointPdGains {
  double kp_nm_per_rad = 2000;  // PHYSICS_NOTES.md: at 1000 front feet still dragged in swing
  double kd_nm_s_per_rad = 20;  // keep kd * dt well below the shank's ~0.01 kg m^2
};

// The measured state after a physics step. The base pose is the URDF base frame, not Bullet's
// base-CoM frame; feet are the <leg>_FOOT origins (foot sphere centres) in the world.
struct MeasuredState {
  double time_s = 0;
  JointVector q = JointVector::Zero();
  JointVector qd = JointVector::Zero();
  Eigen::Isometry3d base_in_world = Eigen::Isometry3d::Identity();
  FootPositions feet_in_world = FootPositions::Zero();
  Eigen::Vector4d foot_normal_force_n = Eigen::Vector4d::Zero();  // ground on each foot sphere, last step
};

// One ANYmal C on a ground plane with friction config.friction_coefficient (robot friction 1,
// Bullet multiplies the two), gravity config.gravity, no damping, torques clamped to
// config.torque_limit_nm. Self-collision is off (plans are checked for it beforehand).
class PhysicsSimulation {
 public:
  PhysicsSimulation(const RobotModel& model, const RobotConfig& config, double dt_s = 1e-3);
  ~PhysicsSimulation();
  PhysicsSimulation(const PhysicsSimulation&) = delete;
  PhysicsSimulation& operator=(const PhysicsSimulation&) = delete;

  // Sum of the multibody's base and link masses (the model's total mass if built right).
  double multibodyMass() const;
  double dt() const;

  // Teleports the robot: URDF base frame pose, joint angles, all velocities zero.
  void setState(const JointVector& q, const Eigen::Isometry3d& base_in_world);
  // One physics step: tau = kp (q_target - q) + kd (qd_target - qd) + feedforward, clamped.
  void step(const JointVector& q_target, const JointVector& qd_target, const JointVector& feedforward_nm,
            const JointPdGains& gains);
  MeasuredState state() const;
  // The torques applied in the last step (after clamping).
  const JointVector& appliedTorques() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Joint torques that hold pose q still with the base at orientation `base_in_world` on the
// feet in `contact`: minimum-norm contact forces (statics.h) plus the legs' own weight.
JointVector gravityFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Quaterniond& base_in_world, const ContactSet& contact);

// Where the base must be for the lowest foot sphere in `contact` (all feet if none) to touch
// z = 0, keeping the state's base x, y and orientation.
Eigen::Isometry3d baseOnGround(const RobotModel& model, const Snapshot& state);

struct SimulationOptions {
  double dt_s = 1e-3;  // PHYSICS_NOTES.md: kd 20 was clean at 1 ms, chattered at 1/400 s
  JointPdGains gains;
  double settle_seconds = 0.5;      // standing on the first pose before tracking starts
  // Add gravityFeedforwardTorques of the planned pose. Exact for a statically stable plan; off
  // by default because on statically unstable poses (evaluate's episode starts) its min-norm
  // forces pull on the ground and it tracked no better than PD alone.
  bool gravity_feedforward = false;
  double plan_velocity_feedforward = 1.0;  // 1: kd acts on (planned - measured) velocity; 0: on -qd
  double fall_height_m = 0.2;       // fell: base frame origin below this ...
  double fall_angle_rad = 0.8;      // ... or |roll| or |pitch| above this, at any step
};

struct SimulationRow {
  int tick = 0;
  double time_s = 0;  // the trajectory's t of this tick
  JointVector q_planned = JointVector::Zero();
  MeasuredState measured;
  Eigen::Vector4d mean_foot_normal_force_n = Eigen::Vector4d::Zero();  // over the steps since the last row
};

struct SimulationResult {
  std::vector<SimulationRow> rows;  // one per trajectory tick, measured at that tick's time
  double tracking_rms_rad = 0;      // over ticks and joints, measured - planned
  double min_base_height_m = 0;     // base frame origin, every step of settle and tracking
  double max_roll_rad = 0, max_pitch_rad = 0;
  double distance_m = 0;            // base x at the last tick - base x at the first tick
  double foot_slip_m = 0;           // sum over stance phases (contact_<leg> runs) ...
  double foot_slip_max_m = 0;       // ... and the largest one
  int stance_phases = 0;
  bool fell = false;
  double settle_drift_m = 0;        // base travel during the settle phase
};

// Starts the robot on the ground at the first tick, settles standing on that pose, then tracks
// the joint angles linearly interpolated between ticks (times from the trajectory's t).
// A foot's slip in one stance phase is the largest horizontal distance it gets from where it
// was at the phase's first tick. Throws std::invalid_argument on non-increasing times.
SimulationResult simulateTrajectory(const RobotModel& model, const RobotConfig& config, const Trajectory& trajectory,
                                    const SimulationOptions& options);

}  // namespace lw
