#include "base_drag.h"

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "sampling.h"

namespace lw {
namespace {
constexpr int kClampBisections = 24;  // resolves the reachable fraction to 1e-7 of the offset

std::optional<JointVector> jointsAt(const RobotModel& model, const Snapshot& start, const FootPositions& feet_world,
                                    const FootPositions& feet_base0, const Eigen::Isometry3d& base) {
  FootPositions feet = feet_base0;
  const Eigen::Matrix3d r_t = base.linear().transpose();
  for (int leg = 0; leg < kLegs; ++leg)
    if (start.contact[leg]) feet.col(leg) = r_t * (feet_world.col(leg) - base.translation());
  auto q = inverseKinematics(model, feet);
  if (!q || !q->allFinite() || !withinJointLimits(model, *q)) return std::nullopt;
  return q;
}
}  // namespace

FootPositions feetInWorld(const RobotModel& model, const Snapshot& start) {
  FootPositions feet_base;
  forwardKinematics(model, start.q, feet_base);
  const Eigen::Matrix3d r = start.base_orientation_in_world.toRotationMatrix();
  FootPositions out;
  for (int leg = 0; leg < kLegs; ++leg) out.col(leg) = r * feet_base.col(leg) + start.base_position_in_world;
  return out;
}

BaseDragResult dragBase(const RobotModel& model, const RobotConfig& config, const Snapshot& start,
                        const Eigen::Vector2d& offset_xy) {
  FootPositions feet_base0;
  forwardKinematics(model, start.q, feet_base0);
  const FootPositions feet_world = feetInWorld(model, start);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = start.base_orientation_in_world.toRotationMatrix();
  auto baseAt = [&](double fraction) {
    Eigen::Isometry3d b = base;
    b.translation() = start.base_position_in_world + fraction * Eigen::Vector3d(offset_xy.x(), offset_xy.y(), 0.0);
    return b;
  };
  BaseDragResult result;
  double fraction = 1.0;
  std::optional<JointVector> q = offset_xy.allFinite() ? jointsAt(model, start, feet_world, feet_base0, baseAt(1.0)) : std::nullopt;
  if (!q) {
    result.clamped = true;
    double lo = 0.0, hi = 1.0;
    std::optional<JointVector> best;
    for (int i = 0; i < kClampBisections && offset_xy.allFinite(); ++i) {
      const double mid = 0.5 * (lo + hi);
      if (auto qm = jointsAt(model, start, feet_world, feet_base0, baseAt(mid))) {
        lo = mid;
        best = qm;
      } else {
        hi = mid;
      }
    }
    fraction = best ? lo : 0.0;
    q = best ? *best : start.q;
  }
  Snapshot s;
  s.stance = start.stance;
  labelSnapshot(model, config, *q, baseAt(fraction), start.contact, s);
  s.stance = start.stance;
  result.snapshot = s;
  result.applied_offset = fraction * (offset_xy.allFinite() ? offset_xy : Eigen::Vector2d::Zero());
  return result;
}

}  // namespace lw
