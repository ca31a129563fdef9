// The walk planner: the stance ramp, the locomotion loss gradient against finite differences,
// determinism, and the geometry judge on a hand-built trajectory.
#include <gtest/gtest.h>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "sampling.h"
#include "test_support.h"
#include "walk_evaluation.h"
#include "walk_planner.h"

namespace lw {
namespace {
FeatureVector nominalFeatures() {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  return features(*nominalSnapshot(ctx));
}
}  // namespace

TEST(Walk, StanceTargetHoldsThenRampsToTheNextStance) {
  // 100 ticks per transition, hold 40 %: ticks 0-40 hold stance 0, then a linear ramp to 1.
  const auto at0 = stanceTarget(0, 0, 100, 0.4), at40 = stanceTarget(0, 40, 100, 0.4), at70 = stanceTarget(0, 70, 100, 0.4);
  EXPECT_EQ(at0, (std::array<double, 4>{1, 0, 0, 0}));
  EXPECT_EQ(at40, (std::array<double, 4>{1, 0, 0, 0}));
  EXPECT_NEAR(at70[1], 0.5, 1e-12);  // halfway to stance 1 = e0 + e1
  EXPECT_NEAR(at70[0], 1.0, 1e-12);
  const auto at100 = stanceTarget(0, 100, 100, 0.4);  // stance 1 reached
  EXPECT_EQ(at100, (std::array<double, 4>{1, 1, 0, 0}));
  const auto wrap = stanceTarget(6, 199, 100, 0.0);  // 7 -> 0 wraps around
  EXPECT_NEAR(wrap[0], 1.0, 1e-12);
  EXPECT_NEAR(wrap[3], 0.01, 1e-12);
}

TEST(Walk, LocomotionLossGradientMatchesFiniteDifferences) {
  const TrainedModel& model = test::smallModel();
  // The paper's terms (Eq. 8). The foot terms treat the decoded gravity direction and the
  // slip anchors as constants (a deliberate stop-gradient), so they are left out here.
  WalkOptions o;
  o.ticks_per_window = 16;
  o.threads = 1;
  o.ground_weight = o.slip_weight = o.clearance_weight = 0;
  Rng rng(3);
  const FeatureVector start = nominalFeatures();
  nn::Matrix<float> z = encodeMean(model.latent, nn::Matrix<float>(model.standardizer.apply(start).cast<float>())).replicate(1, 16);
  for (int c = 0; c < z.cols(); ++c)
    for (int r = 0; r < z.rows(); ++r) z(r, c) += float(0.1 * rng.normal());
  const JointVector q = start.head<kJoints>();
  nn::Matrix<float> grad;
  walkWindowLoss(model, test::robotModel(), z, q, q, 0, o, &grad);
  ASSERT_TRUE(grad.allFinite());
  for (int trial = 0; trial < 5; ++trial) {
    nn::Matrix<float> d(z.rows(), z.cols());
    for (int c = 0; c < d.cols(); ++c)
      for (int r = 0; r < d.rows(); ++r) d(r, c) = float(rng.normal());
    const float h = 1e-3f;
    const double up = walkWindowLoss(model, test::robotModel(), z + h * d, q, q, 0, o, nullptr);
    const double down = walkWindowLoss(model, test::robotModel(), z - h * d, q, q, 0, o, nullptr);
    const double numeric = (up - down) / (2 * h), analytic = (grad.array() * d.array()).cast<double>().sum();
    EXPECT_NEAR(analytic, numeric, 0.03 * std::abs(numeric) + 1e-3) << "trial " << trial;
  }
}

TEST(Walk, SamePlanTwice) {
  WalkOptions o;
  o.windows = 1;
  o.ticks_per_window = 40;
  o.iterations = 5;
  const FeatureVector start = nominalFeatures();
  const WalkPlan a = planWalk(test::smallModel(), test::robotModel(), start, o);
  const WalkPlan b = planWalk(test::smallModel(), test::robotModel(), start, o);
  ASSERT_EQ(a.ticks.size(), 40u);
  for (std::size_t t = 0; t < a.ticks.size(); ++t) EXPECT_EQ(a.ticks[t].x, b.ticks[t].x);
  o.windows = 0;
  EXPECT_THROW(planWalk(test::smallModel(), test::robotModel(), start, o), std::invalid_argument);
}

TEST(Walk, JudgeSeesALiftedFootAndKeepsTheBaseStill) {
  // The nominal pose, then LF lifted by 60 mm (IK), then put down again: stances 0 3 4.
  const RobotModel& m = test::robotModel();
  FeatureVector x = nominalFeatures();
  std::vector<FeatureVector> states(30, x);
  for (int t = 10; t < 20; ++t) {
    FootPositions feet;
    forwardKinematics(m, x.head<kJoints>(), feet);
    feet(2, LF) += 0.06;
    states[std::size_t(t)].head<kJoints>() = *inverseKinematics(m, feet);
  }
  const WalkGeometry g = judgeWalk(m, test::robotConfig(), states, 200.0);
  EXPECT_EQ(g.stances_visited, (std::vector<int>{0, 3, 4}));
  EXPECT_FALSE(g.contact[15][LF]);
  EXPECT_TRUE(g.contact[25][LF]);
  EXPECT_NEAR(g.distance, 0.0, 1e-9);
  EXPECT_LT(g.slip_max, 1e-9);
  EXPECT_NEAR(g.swing_clearance.at(0), 0.06, 1e-6);
}

}  // namespace lw
