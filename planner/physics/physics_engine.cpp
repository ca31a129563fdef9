#include "physics_engine.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bullet_engine.h"
#include "mujoco_engine.h"

namespace lw {

const char* engineName(PhysicsEngineKind kind) { return kind == PhysicsEngineKind::Bullet ? "bullet" : "mujoco"; }

std::optional<PhysicsEngineKind> engineFromName(const std::string& name) {
  if (name == "bullet") return PhysicsEngineKind::Bullet;
  if (name == "mujoco") return PhysicsEngineKind::Mujoco;
  return std::nullopt;
}

void PhysicsEngine::stepTorques(const JointVector& torque_nm) {
  if (!torque_nm.allFinite()) throw std::runtime_error("a joint torque is not finite: the controller diverged");
  for (int j = 0; j < kJoints; ++j) applied_[j] = std::clamp(torque_nm[j], -torque_limit_nm_[j], torque_limit_nm_[j]);
  if (strength_set_) advance(applied_.cwiseProduct(motor_strength_));
  else advance(applied_);
}

void PhysicsEngine::step(const JointVector& q_target, const JointVector& qd_target, const JointVector& feedforward_nm,
                         const JointPdGains& gains) {
  JointVector q, qd;
  joints(q, qd);
  stepTorques(gains.kp_nm_per_rad * (q_target - q) + gains.kd_nm_s_per_rad * (qd_target - qd) + feedforward_nm);
}

std::unique_ptr<PhysicsEngine> makePhysicsEngine(PhysicsEngineKind kind, const RobotModel& model, const RobotConfig& config,
                                                 double dt_s, const GroundPlane& ground) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) throw std::invalid_argument("physics time step must be positive");
  if (!isReasonableGround(ground)) throw std::invalid_argument("the ground's pitch and roll must be finite and below 60 degrees");
  return kind == PhysicsEngineKind::Bullet ? makeBulletEngine(model, config, dt_s, ground) : makeMujocoEngine(model, config, dt_s, ground);
}

}  // namespace lw
