// The stability LP on inclined ground: the friction limit of a slope in any direction, the tilted
// LP against the flat LP with gravity rotated (one physical problem written in two frames must
// get one verdict), and the robot's own problem on a slope.
#include <gtest/gtest.h>

#include <cmath>

#include "ground_plane.h"
#include "random.h"
#include "sampling.h"
#include "stability_lp.h"
#include "test_support.h"

namespace lw {
namespace {
constexpr double kSlopeTestWeight = 52.1348 * 9.81;
constexpr double kSlopeTestDeg = M_PI / 180.0;

// Feet on a 0.7 x 0.56 m rectangle on the ground, the CoM 0.5 m above its centre, written in the
// ground's frame (its normal +z), gravity as the slope turns it, no torque limit in play.
StabilityProblem rectangleOn(const GroundPlane& ground) {
  StabilityProblem p;
  p.feet_in_base << 0.35, 0.35, -0.35, -0.35, 0.28, -0.28, 0.28, -0.28, 0, 0, 0, 0;
  p.contact = {true, true, true, true};
  p.com_in_base << 0, 0, 0.5;
  p.gravity_force_in_base = ground.rotation().transpose() * Eigen::Vector3d(0, 0, -kSlopeTestWeight);
  p.ground_normal_in_base = Eigen::Vector3d::UnitZ();
  p.friction_coefficient = 0.5;
  for (auto& j : p.jacobians_in_base) j.setZero();
  return p;
}

// A slope of `angle` rising along `heading` (0: uphill along +x; its downhill is the opposite way).
GroundPlane slopeToward(double angle, double heading) {
  // The normal tilted away from the heading, then pitch and roll read back from it.
  const Eigen::Vector3d n(-std::sin(angle) * std::cos(heading), -std::sin(angle) * std::sin(heading), std::cos(angle));
  GroundPlane g;
  g.roll_rad = std::asin(-n.y());
  g.pitch_rad = std::atan2(-n.x(), n.z());
  return g;
}

StabilityProblem rotated(const StabilityProblem& p, const Eigen::Matrix3d& r) {
  StabilityProblem q = p;
  q.feet_in_base = r * p.feet_in_base;
  q.com_in_base = r * p.com_in_base;
  q.gravity_force_in_base = r * p.gravity_force_in_base;
  q.ground_normal_in_base = r * p.ground_normal_in_base;
  for (int leg = 0; leg < kLegs; ++leg) q.jacobians_in_base[std::size_t(leg)] = r * p.jacobians_in_base[std::size_t(leg)];
  return q;
}
}  // namespace

TEST(StabilitySlope, GroundPlaneGeometry) {
  GroundPlane g;
  g.pitch_rad = 10 * kSlopeTestDeg;
  EXPECT_NEAR(g.heightAt(1.0, 0.0), std::tan(10 * kSlopeTestDeg), 1e-12);  // uphill ahead
  EXPECT_NEAR(g.heightAt(0.0, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(g.normal().dot(Eigen::Vector3d(1.0, 0.0, g.heightAt(1.0, 0.0))), 0.0, 1e-12);
  g.roll_rad = -5 * kSlopeTestDeg;
  EXPECT_LT(g.heightAt(0.0, 1.0), 0.0);  // falls to the left for a negative roll
  EXPECT_NEAR(g.distanceAbove(Eigen::Vector3d(0.3, -0.2, g.heightAt(0.3, -0.2) + 0.1)), 0.1 * g.normal().z(), 1e-12);
  const GroundPlane diagonal = slopeToward(20 * kSlopeTestDeg, 0.7);
  EXPECT_NEAR(std::acos(diagonal.normal().z()), 20 * kSlopeTestDeg, 1e-12);
  EXPECT_TRUE(isReasonableGround(diagonal));
  EXPECT_FALSE(isReasonableGround(GroundPlane{70 * kSlopeTestDeg, 0}));
  EXPECT_FALSE(isReasonableGround(GroundPlane{std::nan(""), 0}));
}

TEST(StabilitySlope, StandsUpToTheFrictionAngleInEveryDirection) {
  // atan(0.5) = 26.57 degrees, whichever way the slope falls: the pyramid's face points downhill.
  // (A pyramid fixed in the frame would let the diagonals stand up to atan(sqrt(2) 0.5) = 35.3.)
  for (double heading : {0.0, 0.4, M_PI / 4, 2.0, -2.5}) {
    EXPECT_TRUE(isStaticallyStable(rectangleOn(slopeToward(25.5 * kSlopeTestDeg, heading)))) << heading;
    EXPECT_FALSE(isStaticallyStable(rectangleOn(slopeToward(27.5 * kSlopeTestDeg, heading)))) << heading;
  }
  StabilityProblem grippy = rectangleOn(slopeToward(30 * kSlopeTestDeg, M_PI / 4));
  grippy.friction_coefficient = 0.6;  // tan(30) = 0.577
  EXPECT_TRUE(isStaticallyStable(grippy));
}

TEST(StabilitySlope, TheCentreOfMassMovesDownhillOverTheFeet) {
  // On a 20 degree slope, with friction to spare, the CoM's vertical line meets the ground
  // 0.5 tan(20) = 0.18 m downhill of the point below it: a CoM whose line lands 2 cm inside
  // the rear (downhill) edge stands, one whose line lands 2 cm outside it falls.
  StabilityProblem p = rectangleOn(slopeToward(20 * kSlopeTestDeg, 0.0));
  p.friction_coefficient = 1.0;
  const double shift = 0.5 * std::tan(20 * kSlopeTestDeg);
  p.com_in_base.x() = -0.35 + shift + 0.02;
  EXPECT_TRUE(isStaticallyStable(p));
  p.com_in_base.x() = -0.35 + shift - 0.02;
  EXPECT_FALSE(isStaticallyStable(p));
}

TEST(StabilitySlope, TiltedGroundAgreesWithFlatGroundUnderRotatedGravity) {
  // One physical problem, written in the ground's frame (flat ground, gravity rotated) and in a
  // frame turned by a random rotation (tilted ground, tilted gravity): the same verdict, over
  // random slopes, CoMs, contact sets, friction and torque limits near their boundaries.
  Rng rng(7);
  int stable = 0, unstable = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const GroundPlane ground = slopeToward(rng.uniform(0.0, 32 * kSlopeTestDeg), rng.uniform(-M_PI, M_PI));
    StabilityProblem flat = rectangleOn(ground);
    flat.com_in_base << rng.uniform(-0.45, 0.45), rng.uniform(-0.35, 0.35), rng.uniform(0.3, 0.6);
    flat.friction_coefficient = rng.uniform(0.3, 0.8);
    for (int leg = 0; leg < kLegs; ++leg) {
      flat.contact[std::size_t(leg)] = rng.uniform(0.0, 1.0) > 0.15;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) flat.jacobians_in_base[std::size_t(leg)](i, j) = rng.uniform(-0.4, 0.4);
    }
    flat.torque_limit_nm = Eigen::Vector3d::Constant(rng.uniform(40.0, 160.0));
    const Eigen::Matrix3d turn = (Eigen::AngleAxisd(rng.uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(rng.uniform(-1.0, 1.0), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(rng.uniform(-1.0, 1.0), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
    const bool verdict = isStaticallyStable(flat);
    EXPECT_EQ(isStaticallyStable(rotated(flat, turn)), verdict) << trial;
    (verdict ? stable : unstable) += 1;
  }
  // Both verdicts occur often enough for the agreement to mean something.
  EXPECT_GT(stable, 100);
  EXPECT_GT(unstable, 100);
}

TEST(StabilitySlope, TheRobotOnASlope) {
  // ANYmal C's nominal stance, its base parallel to the ground: level and 2 degrees below the
  // config's friction angle it stands; 2 degrees past it, it slides. Gravity in the base and the
  // ground's normal as the slope turns them.
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  const auto s = nominalSnapshot(ctx);
  ASSERT_TRUE(s);
  const double mu = test::robotConfig().friction_coefficient;
  const auto problemOn = [&](double angle) {
    const GroundPlane g = slopeToward(angle, 0.0);
    const Eigen::Vector3d gravity_in_base = g.rotation().transpose() * Eigen::Vector3d(0, 0, -1);
    return stabilityProblemOf(test::robotModel(), test::robotConfig(), s->q, gravity_in_base, Eigen::Vector3d::UnitZ(), s->contact);
  };
  EXPECT_TRUE(isStaticallyStable(problemOn(0.0)));
  EXPECT_TRUE(isStaticallyStable(problemOn(std::atan(mu) - 2 * kSlopeTestDeg)));
  EXPECT_FALSE(isStaticallyStable(problemOn(std::atan(mu) + 2 * kSlopeTestDeg)));
  // The form without a normal is the level case: the normal against gravity, whichever way the
  // base leans.
  const Eigen::Vector3d leaning = Eigen::Vector3d(0.2, -0.1, -1.0).normalized();
  const StabilityProblem level = stabilityProblemOf(test::robotModel(), test::robotConfig(), s->q, leaning, s->contact);
  EXPECT_LT((level.ground_normal_in_base + leaning).norm(), 1e-12);
  const StabilityProblem tilted = stabilityProblemOf(test::robotModel(), test::robotConfig(), s->q, leaning, Eigen::Vector3d::UnitZ(), s->contact);
  EXPECT_LT((tilted.ground_normal_in_base - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

}  // namespace lw
