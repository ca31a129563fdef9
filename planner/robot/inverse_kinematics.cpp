#include "inverse_kinematics.h"

#include <cmath>
#include <numbers>

namespace lw {
namespace {
double wrapAngle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }
}  // namespace

namespace {
// HFE and KFE for a given HAA angle: a planar two-link problem about the HFE axis u, in the
// hip body frame, on the configured knee branch (RobotModel::kfe_sign).
std::optional<Eigen::Vector3d> solveForHaa(const LegIkGeometry& g, double want_sign, const Eigen::Vector3d& p_haa, double q0) {
  const Eigen::Vector3d& u = g.hfe_axis;
  const Eigen::Vector3d p_hip = Eigen::AngleAxisd(-q0, g.haa_axis) * p_haa;
  Eigen::Vector3d w = p_hip - g.hfe_origin;
  w -= w.dot(u) * u;
  const double l1 = g.thigh_in_plane.norm(), l2 = g.shank_in_plane.norm();
  const double c = (w.squaredNorm() - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (c > 1.0 + 1e-12 || c < -1.0 - 1e-12) return std::nullopt;
  const double theta0 = std::atan2(u.dot(g.thigh_in_plane.cross(g.shank_in_plane)), g.thigh_in_plane.dot(g.shank_in_plane));
  const double bend = std::acos(std::clamp(c, -1.0, 1.0));
  // phi is the shank rotation about u (KFE = phi * kfe_axis_sign). The knee branch is the side
  // of the thigh the shank folds to, the sign of (phi + theta0); choosing it by the sign of KFE
  // alone fails near full flexion, where both branches give a KFE of the same sign.
  const double phi = wrapAngle(want_sign * g.kfe_axis_sign * bend - theta0);
  const Eigen::Vector3d v = g.thigh_in_plane + Eigen::AngleAxisd(phi, u) * g.shank_in_plane;
  const double q1 = std::atan2(u.dot(v.cross(w)), v.dot(w));
  return Eigen::Vector3d(q0, q1, phi * g.kfe_axis_sign);
}

bool legWithinLimits(const RobotModel& model, int leg, const Eigen::Vector3d& q_leg) {
  const int j0 = kJointsPerLeg * leg;
  return (q_leg.array() >= model.lower_limit.segment<3>(j0).array()).all() &&
         (q_leg.array() <= model.upper_limit.segment<3>(j0).array()).all();
}
}  // namespace

std::optional<Eigen::Vector3d> inverseKinematicsLeg(const RobotModel& model, int leg, const Eigen::Vector3d& foot_in_base) {
  const LegIkGeometry& g = model.ik[leg];
  const Eigen::Vector3d& u = g.hfe_axis;
  // HAA: the foot's component along the (rotated) HFE axis is fixed by the leg's geometry,
  // which leaves two HAA angles.
  const Eigen::Vector3d p = g.base_to_haa.inverse() * foot_in_base;
  const double required = g.lateral_offset + g.hfe_origin.dot(u);
  const double a = p.dot(u), b = p.dot(g.haa_axis.cross(u));
  const double r = std::hypot(a, b);
  if (r < 1e-12 || std::abs(required) > r) return std::nullopt;
  const double psi = std::atan2(b, a), spread = std::acos(std::clamp(required / r, -1.0, 1.0));
  double haa[2] = {wrapAngle(psi + spread), wrapAngle(psi - spread)};
  if (std::abs(haa[1]) < std::abs(haa[0])) std::swap(haa[0], haa[1]);
  // Prefer a whole solution within the practical limits, then the HAA nearer zero.
  std::optional<Eigen::Vector3d> first;
  for (double q0 : haa) {
    auto q = solveForHaa(g, model.kfe_sign[std::size_t(leg)], p, q0);
    if (!q) continue;
    if (legWithinLimits(model, leg, *q)) return q;
    if (!first) first = q;
  }
  return first;
}

std::optional<JointVector> inverseKinematics(const RobotModel& model, const FootPositions& feet_in_base) {
  JointVector q;
  for (int leg = 0; leg < kLegs; ++leg) {
    auto q_leg = inverseKinematicsLeg(model, leg, feet_in_base.col(leg));
    if (!q_leg) return std::nullopt;
    q.segment<3>(kJointsPerLeg * leg) = *q_leg;
  }
  return q;
}

bool withinJointLimits(const RobotModel& model, const JointVector& q) {
  return (q.array() >= model.lower_limit.array()).all() && (q.array() <= model.upper_limit.array()).all();
}

}  // namespace lw
