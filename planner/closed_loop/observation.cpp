#include "observation.h"

#include "kinematics.h"
#include "stability_lp.h"

namespace lw {
namespace {
template <class Block>
void addNoise(Block&& values, double sd, Rng* rng) {
  if (!(sd > 0) || !rng) return;
  for (Eigen::Index i = 0; i < values.size(); ++i) values(i) += sd * rng->normal();
}
}  // namespace

Snapshot observeState(const RobotModel& model, const RobotConfig& config, const MeasuredState& measured,
                      const JointVector& applied_torque_nm, const ContactSet& contact, const SensorNoise& noise, Rng* rng) {
  Snapshot s;
  const Eigen::Matrix3d world_to_base = measured.base_in_world.linear().transpose();
  s.q = measured.q;
  forwardKinematics(model, s.q, s.feet_in_base);
  s.tau = applied_torque_nm;
  for (int leg = 0; leg < kLegs; ++leg) s.lambda_in_base.col(leg) = world_to_base * Eigen::Vector3d(measured.foot_force_in_world.col(leg));
  s.gravity_force_in_base = world_to_base * Eigen::Vector3d(0, 0, -model.total_mass * config.gravity);
  s.contact = contact;
  s.com_in_base = centerOfMass(model, s.q);
  s.base_position_in_world = measured.base_in_world.translation();
  s.base_orientation_in_world = Eigen::Quaterniond(measured.base_in_world.linear());
  if (noise.any()) {
    addNoise(s.q.array(), noise.q_rad, rng);
    addNoise(s.feet_in_base.reshaped(), noise.feet_m, rng);
    addNoise(s.tau.array(), noise.tau_nm, rng);
    addNoise(s.lambda_in_base.reshaped(), noise.lambda_n, rng);
    addNoise(s.gravity_force_in_base.array(), noise.gravity_n, rng);
  }
  return s;
}

bool observedStaticallyStable(const RobotModel& model, const RobotConfig& config, const Snapshot& observed) {
  return isStaticallyStable(stabilityProblemOf(model, config, observed.q, observed.gravity_force_in_base, observed.contact));
}

}  // namespace lw
