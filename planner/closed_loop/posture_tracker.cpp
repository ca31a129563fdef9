#include "posture_tracker.h"

#include <algorithm>
#include <cmath>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "rigid_fit.h"
#include "statics.h"
#include "support_polygon.h"
#include "tracking_controller.h"

namespace lw {

PostureTrackingGains postureTrackingGainsFor(const RobotConfig& config) {
  PostureTrackingGains gains;
  gains.swing = {config.tracking.swing_kp, config.tracking.swing_kd};
  gains.standing = {config.tracking.standing_kp, config.tracking.standing_kd};
  if (!config.swing_heights.empty()) gains.step_height_m = config.swing_heights[config.swing_heights.size() / 2];
  return gains;
}

PostureTracker::PostureTracker(const RobotModel& model, const RobotConfig& config, const PostureTrackingGains& gains)
    : model_(model), config_(config), gains_(gains) {}

void PostureTracker::setTarget(const JointVector& posture, const ContactSet& measured_standing, const MeasuredState& m, double time_s) {
  bool swing_ended = false;
  const ContactSet standing = updateSwings(measured_standing, time_s, swing_ended);
  // Only a step's lift-off and touch-down are blended (a push's lost contacts keep the fit).
  const bool changed = started_ && standing != standing_ && (swing_ended || anySwinging());
  const Eigen::Vector3d previous_reference = base_reference_.translation();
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
  for (int leg = 0; leg < kLegs; ++leg)
    if (swing_[std::size_t(leg)].active) shiftBaseOverSupport(leg, posture, standing, time_s);
  if (changed) {
    blend_offset_ = previous_reference - base_reference_.translation();
    blend_start_s_ = time_s;
  }
  if (gains_.step_shift_s > 0)
    base_reference_.translation() += std::max(0.0, 1 - (time_s - blend_start_s_) / gains_.step_shift_s) * blend_offset_;
  joint_reference_ = posture;
  const Eigen::Isometry3d base_inverse = base_reference_.inverse();
  for (int leg = 0; leg < kLegs; ++leg)
    if (standing[std::size_t(leg)])
      if (const auto ik = inverseKinematicsLeg(model_, leg, base_inverse * Eigen::Vector3d(anchor_.col(leg))))
        joint_reference_.segment<3>(kJointsPerLeg * leg) = *ik;
  // A swinging foot follows its swing in the world from the measured base, whatever the base's
  // error, and lands where the posture puts it on the base reference.
  const Eigen::Isometry3d measured_inverse = m.base_in_world.inverse();
  for (int leg = 0; leg < kLegs; ++leg) {
    Swing& sw = swing_[std::size_t(leg)];
    if (!sw.active) continue;
    if (time_s < sw.lift_s) continue;  // still shedding its load: standing
    if (!sw.fixed_landing && time_s - sw.lift_s < 0.75 * gains_.step_duration_s) {
      sw.landing = base_reference_ * Eigen::Vector3d(posture_feet.col(leg));
      sw.landing.z() = sw.lift_off.z();
    }
    if (const auto ik = inverseKinematicsLeg(model_, leg, measured_inverse * swingPoint(sw, time_s)))
      joint_reference_.segment<3>(kJointsPerLeg * leg) = *ik;
  }
}

ContactSet PostureTracker::updateSwings(const ContactSet& standing, double time_s, bool& ended) {
  ContactSet out = standing;
  for (int leg = 0; leg < kLegs; ++leg) {
    Swing& sw = swing_[std::size_t(leg)];
    if (!sw.active) continue;
    if (time_s < sw.lift_s) continue;
    const double s = (time_s - sw.lift_s) / gains_.step_duration_s;
    if ((s >= 0.5 && standing[std::size_t(leg)]) || s > gains_.step_timeout_swings) {
      sw.active = false;  // touched down (anchored where it is below) or gave up
      ended = true;
      continue;
    }
    out[std::size_t(leg)] = false;
  }
  return out;
}

void PostureTracker::shiftBaseOverSupport(int swing_leg, const JointVector& posture, const ContactSet& standing, double time_s) {
  Polygon2d support;
  for (int leg = 0; leg < kLegs; ++leg)
    if (leg != swing_leg && standing[std::size_t(leg)]) support.emplace_back(anchor_.col(leg).head<2>());
  if (support.size() < 3) return;
  support = convexHull(support);
  const Eigen::Vector2d com = (base_reference_ * centerOfMass(model_, posture)).head<2>();
  const double ramp = gains_.step_shift_s > 0 ? std::clamp((time_s - swing_[std::size_t(swing_leg)].start_s) / gains_.step_shift_s, 0.0, 1.0) : 1.0;
  base_reference_.translation().head<2>() += ramp * (pullInsidePolygon(support, com, gains_.step_com_margin_m) - com);
}

Eigen::Vector3d PostureTracker::swingPoint(const Swing& sw, double time_s) const {
  const double s = std::max(0.0, (time_s - sw.lift_s) / gains_.step_duration_s);
  if (s >= 1) return sw.landing - Eigen::Vector3d(0, 0, gains_.touchdown_depth_m);
  const double u = s * s * (3 - 2 * s);
  Eigen::Vector3d p = sw.lift_off + u * (sw.landing - sw.lift_off);
  p.z() += gains_.step_height_m * std::sin(M_PI * s);
  return p;
}

bool PostureTracker::anySwinging() const {
  return std::any_of(swing_.begin(), swing_.end(), [](const Swing& s) { return s.active; });
}

bool PostureTracker::startSwing(int leg, double time_s, const std::optional<Eigen::Vector3d>& landing_in_world) {
  if (!started_ || leg < 0 || leg >= kLegs || anySwinging()) return false;
  if (std::count(standing_.begin(), standing_.end(), true) < kLegs) return false;
  Swing& sw = swing_[std::size_t(leg)];
  sw.active = true;
  sw.fixed_landing = landing_in_world.has_value();
  sw.start_s = time_s;
  sw.lift_s = time_s + gains_.step_shift_s;
  sw.lift_off = anchor_.col(leg);
  sw.landing = landing_in_world ? *landing_in_world : sw.lift_off;
  sw.landing.z() = sw.lift_off.z();  // on the ground the foot stands on
  return true;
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
      distributeWrench(wrench, wrench_feet, {gains_.force_regularisation, gains_.friction_margin * config_.friction_coefficient, GroundPlane{}});
  ContactForces forces_in_base = ContactForces::Zero();
  for (std::size_t i = 0; i < legs.size(); ++i) forces_in_base.col(legs[i]) = rotation.transpose() * forces[i];
  return contactFeedforwardTorques(model_, config_, m.q, rotation, forces_in_base) + pd;
}

}  // namespace lw
