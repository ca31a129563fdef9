#include "posture_tracker.h"

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "rigid_fit.h"
#include "statics.h"
#include "tracking_controller.h"

namespace lw {

PostureTrackingGains postureTrackingGainsFor(const RobotConfig& config) {
  PostureTrackingGains gains;
  gains.swing = {config.tracking.swing_kp, config.tracking.swing_kd};
  gains.standing = {config.tracking.standing_kp, config.tracking.standing_kd};
  return gains;
}

PostureTracker::PostureTracker(const RobotModel& model, const RobotConfig& config, const PostureTrackingGains& gains)
    : model_(model), config_(config), gains_(gains) {}

void PostureTracker::setTarget(const JointVector& posture, const ContactSet& standing, const MeasuredState& m) {
  int count = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const bool now = standing[std::size_t(leg)];
    if (now && (!started_ || !standing_[std::size_t(leg)])) {
      Eigen::Vector3d at = m.feet_in_world.col(leg);
      at.z() = std::min(at.z(), model_.foot_radius);
      anchor_.col(leg) = at;
    }
    count += now ? 1 : 0;
  }
  standing_ = standing;
  if (!started_) base_reference_ = m.base_in_world;
  started_ = true;
  // The base where the posture's standing feet meet their anchors; with fewer than three feet
  // the rotation is the last reference's and only the translation is fitted.
  FootPositions posture_feet;
  forwardKinematics(model_, posture, posture_feet);
  if (count >= 3) {
    base_reference_ = fitRigidTransform(posture_feet, anchor_, standing).transform;
  } else if (count > 0) {
    Eigen::Vector3d feet_sum = Eigen::Vector3d::Zero(), anchor_sum = Eigen::Vector3d::Zero();
    for (int leg = 0; leg < kLegs; ++leg)
      if (standing[std::size_t(leg)]) feet_sum += base_reference_.linear() * posture_feet.col(leg), anchor_sum += anchor_.col(leg);
    base_reference_.translation() = (anchor_sum - feet_sum) / count;
  }
  joint_reference_ = posture;
  const Eigen::Isometry3d base_inverse = base_reference_.inverse();
  for (int leg = 0; leg < kLegs; ++leg)
    if (standing[std::size_t(leg)])
      if (const auto ik = inverseKinematicsLeg(model_, leg, base_inverse * Eigen::Vector3d(anchor_.col(leg))))
        joint_reference_.segment<3>(kJointsPerLeg * leg) = *ik;
}

JointVector PostureTracker::torques(const MeasuredState& m) const {
  JointVector pd;
  for (int leg = 0; leg < kLegs; ++leg) {
    const JointPdGains& g = standing_[std::size_t(leg)] ? gains_.standing : gains_.swing;
    const auto j = Eigen::seqN(kJointsPerLeg * leg, kJointsPerLeg);
    pd(j) = g.kp_nm_per_rad * (joint_reference_(j) - m.q(j)) - g.kd_nm_s_per_rad * m.qd(j);
  }
  const Eigen::Matrix3d& rotation = m.base_in_world.linear();
  FootPositions feet;
  LegJacobians jacobians;
  forwardKinematics(model_, m.q, feet, &jacobians);
  const Eigen::Vector3d com_in_base = centerOfMass(model_, m.q);
  const Eigen::Vector3d gravity_in_base = rotation.transpose() * Eigen::Vector3d(0, 0, -model_.total_mass * config_.gravity);
  const ContactForces nominal = minimumNormContactForces(feet, standing_, com_in_base, gravity_in_base);
  const Wrench wrench = basePoseWrench(model_, config_, gains_.base, m.base_in_world, m.base_velocity_in_world,
                                       m.base_angular_velocity_in_world, base_reference_, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d com = m.base_in_world * com_in_base;
  const double least_n = gains_.min_normal_load * model_.total_mass * config_.gravity;
  std::vector<WrenchFoot> wrench_feet;
  std::vector<int> legs;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!standing_[std::size_t(leg)]) continue;
    WrenchFoot foot;
    foot.lever_m = m.base_in_world * Eigen::Vector3d(feet.col(leg)) - com;
    foot.nominal_n = rotation * nominal.col(leg);
    foot.least_normal_n = least_n;
    if (gains_.least_load_counts_pd)
      foot.least_normal_n += jointPdNormalPull(jacobians[std::size_t(leg)], rotation, pd.segment<3>(kJointsPerLeg * leg));
    wrench_feet.push_back(foot);
    legs.push_back(leg);
  }
  const std::vector<Eigen::Vector3d> forces =
      distributeWrench(wrench, wrench_feet, {gains_.force_regularisation, gains_.friction_margin * config_.friction_coefficient});
  ContactForces forces_in_base = ContactForces::Zero();
  for (std::size_t i = 0; i < legs.size(); ++i) forces_in_base.col(legs[i]) = rotation.transpose() * forces[i];
  return contactFeedforwardTorques(model_, config_, m.q, rotation, forces_in_base) + pd;
}

}  // namespace lw
