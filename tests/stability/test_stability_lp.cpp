// Stability LP: hand-built polygon/friction/torque cases, and agreement with the support polygon.
#include <gtest/gtest.h>

#include <cmath>

#include "dataset.h"
#include "kinematics.h"
#include "stability_lp.h"
#include "support_polygon.h"
#include "test_support.h"

namespace lw {
namespace {
constexpr double kWeight = 52.1348 * 9.81;

// Feet on a 0.7 x 0.56 m rectangle 0.5 m below the CoM, level ground, no torque limit in play.
StabilityProblem rectangle() {
  StabilityProblem p;
  p.feet_in_base << 0.35, 0.35, -0.35, -0.35, 0.28, -0.28, 0.28, -0.28, -0.5, -0.5, -0.5, -0.5;
  p.contact = {true, true, true, true};
  p.com_in_base.setZero();
  p.gravity_force_in_base << 0, 0, -kWeight;
  for (auto& j : p.jacobians_in_base) j.setZero();
  return p;
}
}  // namespace

TEST(StabilityLp, FourFeetRectangle) {
  StabilityProblem p = rectangle();
  EXPECT_TRUE(isStaticallyStable(p));
  p.com_in_base << 0.5, 0, 0;
  EXPECT_FALSE(isStaticallyStable(p));
  p.com_in_base << 0.3, -0.2, 0.1;
  EXPECT_TRUE(isStaticallyStable(p));
  p.contact = {false, false, false, false};
  EXPECT_FALSE(isStaticallyStable(p));
}

TEST(StabilityLp, ThreeFeetTriangleEdge) {
  // RH lifted: the triangle LF, RF, LH has its long edge RF-LH through the rectangle's centre.
  StabilityProblem p = rectangle();
  p.contact = {true, true, true, false};
  const Eigen::Vector3d inward = Eigen::Vector3d(1 / 0.35, 1 / 0.28, 0).normalized();  // towards LF
  p.com_in_base = 0.005 * inward;
  EXPECT_TRUE(isStaticallyStable(p));
  p.com_in_base = -0.005 * inward;
  EXPECT_FALSE(isStaticallyStable(p));
}

TEST(StabilityLp, InclinedGroundNeedsFriction) {
  for (double a : {0.2, 0.35, 0.45}) {
    StabilityProblem p = rectangle();
    p.ground_normal_in_base = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
    for (int leg = 0; leg < kLegs; ++leg)  // feet on the inclined plane through (0, 0, -0.5)
      p.feet_in_base(2, leg) = -0.5 - p.feet_in_base(0, leg) * std::tan(a);
    p.friction_coefficient = 0.9 * std::tan(a);
    EXPECT_FALSE(isStaticallyStable(p)) << "tilt " << a;
    p.friction_coefficient = 1.1 * std::tan(a);
    EXPECT_TRUE(isStaticallyStable(p)) << "tilt " << a;
  }
}

TEST(StabilityLp, TorqueLimitBinds) {
  const RobotModel& m = test::robotModel();
  SelfCollisionChecker checker(m, test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{m, test::robotConfig(), checker};
  const auto s = nominalSnapshot(ctx);
  ASSERT_TRUE(s.has_value());
  StabilityProblem p;
  forwardKinematics(m, s->q, p.feet_in_base, &p.jacobians_in_base);
  p.contact = {true, true, true, true};
  p.com_in_base = centerOfMass(m, s->q);
  p.gravity_force_in_base << 0, 0, -m.total_mass * 9.81;
  p.torque_limit_nm.setConstant(80.0);
  EXPECT_TRUE(isStaticallyStable(p));
  EXPECT_TRUE(s->stable);
  p.torque_limit_nm.setConstant(1.0);
  EXPECT_FALSE(isStaticallyStable(p));
}

TEST(StabilityLp, AgreesWithSupportPolygonOnSamples) {
  GenerationOptions options;
  options.samples = 2000;
  options.seed = 5;
  options.threads = 2;
  const Dataset data = generateDataset(test::robotModel(), test::robotConfig(), options);
  int agree = 0, unstable = 0;
  for (int i = 0; i < data.rows; ++i) {
    const Snapshot s = loadSnapshot(data.row(i));
    agree += comInSupportPolygon(s.feet_in_base, s.contact, s.com_in_base, s.gravity_force_in_base, 0.0) == s.stable;
    unstable += !s.stable;
  }
  // docs/method.md: with these ranges friction and torques never bind, so the labels coincide.
  // (An earlier LP with the wrench balance as Clp equality rows disagreed on 1 %.)
  EXPECT_GE(agree, 1996) << agree << " of 2000 agree";
  EXPECT_GE(unstable, 100);  // the comparison is not trivial
}
}  // namespace lw
