// A physics engine as the tracking code sees it: the robot as a floating-base multibody on a
// ground plane (flat, or inclined: ground_plane.h), stepped with joint torques, and measured (joints, base pose and velocity, foot
// spheres, shank orientations, the ground's force on each foot). Two engines implement it,
// Bullet (bullet_engine.h) and MuJoCo (mujoco_engine.h), built from the same RobotModel, so
// that one controller and one set of figures run on both. Engine types stay behind this header.
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "ground_plane.h"
#include "robot_config.h"
#include "robot_model.h"

namespace lw {

enum class PhysicsEngineKind { Bullet, Mujoco };
const char* engineName(PhysicsEngineKind kind);
std::optional<PhysicsEngineKind> engineFromName(const std::string& name);

struct JointPdGains {
  double kp_nm_per_rad = 2000;  // docs/method.md, "Engines": at 1000 front feet still dragged in swing
  double kd_nm_s_per_rad = 20;  // keep kd * dt well below the shank's ~0.01 kg m^2
};

// The measured state after a step. The base pose is the URDF base frame (not the base CoM);
// feet are the <leg>_FOOT origins (foot sphere centres) in the world.
struct MeasuredState {
  double time_s = 0;
  JointVector q = JointVector::Zero();
  JointVector qd = JointVector::Zero();
  Eigen::Isometry3d base_in_world = Eigen::Isometry3d::Identity();
  Eigen::Vector3d base_velocity_in_world = Eigen::Vector3d::Zero();          // of the base frame origin
  Eigen::Vector3d base_angular_velocity_in_world = Eigen::Vector3d::Zero();
  FootPositions feet_in_world = FootPositions::Zero();
  std::array<Eigen::Matrix3d, kLegs> shank_rotation_in_world{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
                                                             Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()};  // the shank body's frame
  FootPositions foot_force_in_world = FootPositions::Zero();                  // ground on each foot sphere, last step
  Eigen::Vector4d foot_normal_force_n = Eigen::Vector4d::Zero();              // its part along the ground's normal
};

class PhysicsEngine {
 public:
  virtual ~PhysicsEngine() = default;
  PhysicsEngine(const PhysicsEngine&) = delete;
  PhysicsEngine& operator=(const PhysicsEngine&) = delete;

  virtual PhysicsEngineKind kind() const = 0;
  virtual double dt() const = 0;
  // Sum of the engine's body masses (the model's total mass if built right).
  virtual double totalMass() const = 0;
  // Teleports the robot: URDF base frame pose, joint angles, all velocities zero.
  virtual void setState(const JointVector& q, const Eigen::Isometry3d& base_in_world) = 0;
  virtual MeasuredState state() const = 0;
  // A force on the base at its centre of mass (world, N) and a torque about it (world, N m: a
  // force elsewhere on the base, the studio's pull), applied at every step from the next on until
  // set again (a push); setState clears them.
  virtual void setBaseForce(const Eigen::Vector3d& force_in_world, const Eigen::Vector3d& torque_in_world = Eigen::Vector3d::Zero()) = 0;

  // One step with these joint torques, clamped to the config's torque limit.
  void stepTorques(const JointVector& torque_nm);
  // One step of joint PD: tau = kp (q_target - q) + kd (qd_target - qd) + feedforward, clamped.
  void step(const JointVector& q_target, const JointVector& qd_target, const JointVector& feedforward_nm, const JointPdGains& gains);
  // The torques applied in the last step (after clamping), as commanded.
  const JointVector& appliedTorques() const { return applied_; }
  // Each motor delivers this share of the torque commanded (model_mismatch.h; 1: exact). The
  // applied torques above stay the commanded ones: a controller does not see its motors' strength.
  void setMotorStrength(const JointVector& strength) { motor_strength_ = strength, strength_set_ = (strength.array() != 1.0).any(); }
  // The ground plane the engine was built with.
  const GroundPlane& ground() const { return ground_; }

 protected:
  PhysicsEngine(const RobotConfig& config, const GroundPlane& ground) : ground_(ground) {
    for (int j = 0; j < kJoints; ++j) torque_limit_nm_[j] = config.torqueLimit(j);
  }
  virtual void advance(const JointVector& torque_nm) = 0;
  // Joint angles and speeds only: what the PD step needs, cheaper than state().
  virtual void joints(JointVector& q, JointVector& qd) const = 0;
  void clearApplied() { applied_.setZero(); }
  // Each foot's force along the ground's normal.
  Eigen::Vector4d normalForces(const FootPositions& foot_force_in_world) const {
    return (ground_.normal().transpose() * foot_force_in_world).transpose();
  }

 private:
  JointVector torque_limit_nm_;
  JointVector applied_ = JointVector::Zero();
  JointVector motor_strength_ = JointVector::Ones();
  bool strength_set_ = false;
  GroundPlane ground_;
};

// One robot on `ground` (a plane through the world origin) with config.friction_coefficient,
// gravity config.gravity along world -z, no
// joint damping, torques clamped to config.torque_limits_nm. Only the foot spheres (radius
// model.foot_radius at <leg>_FOOT) touch the ground; self-collision is off (plans are checked
// for it beforehand).
std::unique_ptr<PhysicsEngine> makePhysicsEngine(PhysicsEngineKind kind, const RobotModel& model, const RobotConfig& config,
                                                 double dt_s = 1e-3, const GroundPlane& ground = {});

}  // namespace lw
