// The ground a robot stands on: a plane through the world origin, inclined by a pitch (it rises
// along +x for a positive pitch: uphill ahead) and a roll (it rises along +y for a positive roll),
// gravity vertical (world -z). The flat ground is the default. The engines build it
// (physics_engine.h), the stability LP takes its normal (stability_lp.h), the sampler draws poses
// on it (sampling.h). docs/method.md "Slopes".
#pragma once
#include <Eigen/Geometry>
#include <cmath>

namespace lw {

struct GroundPlane {
  double pitch_rad = 0;
  double roll_rad = 0;

  bool flat() const { return pitch_rad == 0 && roll_rad == 0; }
  // The ground's frame in the world: its x and y axes lie in the plane (x uphill for a positive
  // pitch), its z is the plane's normal. Ry(-pitch) * Rx(roll).
  Eigen::Matrix3d rotation() const {
    return (Eigen::AngleAxisd(-pitch_rad, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX())).toRotationMatrix();
  }
  Eigen::Vector3d normal() const { return rotation().col(2); }
  // Height of the plane above (x, y), world.
  double heightAt(double x, double y) const {
    const Eigen::Vector3d n = normal();
    return -(n.x() * x + n.y() * y) / n.z();
  }
  // Signed distance of a world point above the plane, along its normal.
  double distanceAbove(const Eigen::Vector3d& p_world) const { return normal().dot(p_world); }
};

// The ground's normal in a base frame whose up (against gravity) is `up_in_base`, the base heading
// along the ground's x (no yaw): the least tilt that takes up_in_base to the world's z, undone on
// the normal. On level ground, up_in_base itself. The walk's terms and its judge read heights
// along it (docs/method.md "Slopes").
inline Eigen::Vector3d groundNormalInBase(const Eigen::Vector3d& up_in_base, const GroundPlane& g) {
  if (g.flat()) return up_in_base;
  const Eigen::Matrix3d tilt = Eigen::Quaterniond::FromTwoVectors(up_in_base, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return tilt.transpose() * g.normal();
}

// A plane whose angles are finite and below 60 degrees (steeper ground is a wall to any robot
// here); the front ends turn their degrees into this and report a bad value in one line.
inline bool isReasonableGround(const GroundPlane& g) {
  constexpr double kLimit = 60.0 * M_PI / 180.0;
  return std::isfinite(g.pitch_rad) && std::isfinite(g.roll_rad) && std::abs(g.pitch_rad) < kLimit && std::abs(g.roll_rad) < kLimit;
}

}  // namespace lw
