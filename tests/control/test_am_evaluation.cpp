// The AM success metric on hand-built trajectories: margins, LP, velocity, limits, NaN, contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "am_evaluation.h"
#include "inverse_kinematics.h"
#include "kinematics.h"
#include "sampling.h"
#include "support_polygon.h"
#include "test_support.h"

namespace lw {
namespace {
constexpr ContactSet kAllFeet{true, true, true, true};
constexpr ContactSet kWithoutLf{false, true, true, true};

struct Fixture {
  SelfCollisionChecker collisions{test::robotModel(), test::robotConfig().self_collision_excluded_pairs};
  EvaluationContext ctx{test::robotModel(), test::robotConfig(), collisions, 200.0};
  Snapshot nominal;
  Fixture() {
    SamplingContext sampling{test::robotModel(), test::robotConfig(), collisions};
    auto s = nominalSnapshot(sampling);
    if (!s) throw std::runtime_error("no nominal snapshot");
    nominal = *s;
  }
};
Fixture& fixture() {
  static Fixture f;
  return f;
}
EvaluationContext& ctx() { return fixture().ctx; }
FeatureVector nominalFeatures() { return features(fixture().nominal); }

std::vector<FeatureVector> hold(const FeatureVector& x, int ticks) { return std::vector<FeatureVector>(std::size_t(ticks) + 1, x); }

// The nominal stance with the body moved by `shift` (base frame, metres) over fixed feet, and
// optionally foot `lift_leg` raised by `lift` m; labelled (forces, gravity) with `contact`.
Snapshot shiftedPose(const Eigen::Vector3d& shift, const ContactSet& contact, int lift_leg = -1, double lift = 0) {
  const Snapshot& n = fixture().nominal;
  FootPositions feet = n.feet_in_base;
  feet.colwise() -= shift;
  if (lift_leg >= 0) feet(2, lift_leg) += lift;
  const auto q = inverseKinematics(test::robotModel(), feet);
  if (!q) throw std::runtime_error("shifted pose out of reach");
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = n.base_position_in_world;
  base.linear() = n.base_orientation_in_world.toRotationMatrix();
  Snapshot s;
  labelSnapshot(test::robotModel(), test::robotConfig(), *q, base, contact, s);
  return s;
}

// Straight line in feature space from a to b over `ticks` ticks.
std::vector<FeatureVector> ramp(const FeatureVector& a, const FeatureVector& b, int ticks) {
  std::vector<FeatureVector> out;
  for (int t = 0; t <= ticks; ++t) out.push_back(a + (b - a) * (double(t) / ticks));
  return out;
}
}  // namespace

TEST(SuccessMargins, ShrinkGivesExactlyTheAskedArea) {
  const Polygon2d triangle{{-0.36, -0.28}, {0.36, -0.28}, {-0.36, 0.28}};
  const Polygon2d quadrilateral{{-0.41, -0.25}, {0.33, -0.31}, {0.38, 0.22}, {-0.29, 0.30}};
  for (const Polygon2d& poly : {triangle, quadrilateral}) {
    const double area = polygonArea(poly);
    ASSERT_GT(area, 0.0);  // counter-clockwise
    const Eigen::Vector2d centroid = polygonCentroid(poly);
    for (double m : kSuccessMargins) {
      const Polygon2d s = shrinkPolygon(poly, m);
      ASSERT_EQ(s.size(), poly.size());
      EXPECT_NEAR(polygonArea(s) / area, 1.0 - m, 1e-12) << "margin " << m;
      EXPECT_LT((polygonCentroid(s) - centroid).norm(), 1e-12) << "margin " << m;
    }
  }
  EXPECT_EQ(kSuccessMargins.size(), kSuccessMarginNames.size());
  EXPECT_EQ(kSuccessMargins.front(), 0.0);
  EXPECT_DOUBLE_EQ(kSuccessMargins.back(), 0.31);
}

TEST(AmEvaluation, HoldingTheNominalStanceSucceedsEverywhere) {
  const EpisodeOutcome o = evaluateTrajectory(ctx(), hold(nominalFeatures(), 10), kAllFeet, stanceContacts(0));
  for (std::size_t m = 0; m < kSuccessMargins.size(); ++m) EXPECT_TRUE(o.success_by_margin[m]) << "margin " << kSuccessMargins[m];
  EXPECT_TRUE(o.success_lp);
  EXPECT_TRUE(o.success_predicted_contacts);
  EXPECT_TRUE(o.within_joint_limits);
  EXPECT_TRUE(o.collision_free);
  EXPECT_TRUE(o.kinematically_feasible());
  EXPECT_EQ(o.max_joint_velocity, 0.0);
  EXPECT_EQ(o.max_joint_acceleration, 0.0);
  EXPECT_EQ(o.joint_change, 0.0);
  EXPECT_NEAR(o.com_shift, 0.0, 1e-12);
  EXPECT_NEAR(o.stance_foot_drift, 0.0, 1e-9);
}

TEST(AmEvaluation, ComOutsideThreeFootPolygonFailsAtMarginZero) {
  // The body moves 6 cm forward and 6 cm left over fixed feet: the CoM passes the RF-LH
  // diagonal, out of the triangle RF, LH, RH that remains when LF is lifted.
  const Snapshot shifted = shiftedPose({0.06, 0.06, 0}, kWithoutLf);
  const FootPositions& f = shifted.feet_in_base;
  const Eigen::Vector2d rf = f.col(RF).head<2>(), lh = f.col(LH).head<2>(), com = shifted.com_in_base.head<2>();
  const Eigen::Vector2d d = lh - rf, r = com - rf;
  ASSERT_LT(d.x() * r.y() - d.y() * r.x(), -1e-3);  // CoM on LF's side of the diagonal (clockwise of RF->LH)
  EXPECT_FALSE(shifted.stable);

  const auto traj = ramp(nominalFeatures(), features(shifted), 10);
  const EpisodeOutcome o = evaluateTrajectory(ctx(), traj, kWithoutLf, std::nullopt);
  for (std::size_t m = 0; m < kSuccessMargins.size(); ++m) EXPECT_FALSE(o.success_by_margin[m]) << "margin " << kSuccessMargins[m];
  EXPECT_FALSE(o.success_lp);
  EXPECT_FALSE(o.success_predicted_contacts);  // nothing predicted
  EXPECT_GT(o.com_shift, 0.05);
  EXPECT_GT(o.joint_change, 0.0);
  // The same final pose on all four feet is still inside their polygon at margin 0.
  const EpisodeOutcome four = evaluateTrajectory(ctx(), traj, kAllFeet, std::nullopt);
  EXPECT_TRUE(four.success_by_margin[0]);
}

TEST(AmEvaluation, PredictedContactFootOffTheGroundDoesNotCount) {
  // Same shifted body; LF is 12 cm up. The model "predicting" four feet must not rescue it.
  const Snapshot lifted = shiftedPose({0.06, 0.06, 0}, kWithoutLf, LF, 0.12);
  const EpisodeOutcome o = evaluateTrajectory(ctx(), hold(features(lifted), 2), kWithoutLf, kAllFeet);
  EXPECT_FALSE(o.success_by_margin[0]);
  EXPECT_FALSE(o.success_predicted_contacts);
  // With LF on the ground the four-foot prediction stands and the CoM is inside.
  const Snapshot grounded = shiftedPose({0.06, 0.06, 0}, kWithoutLf);
  const EpisodeOutcome g = evaluateTrajectory(ctx(), hold(features(grounded), 2), kWithoutLf, kAllFeet);
  EXPECT_FALSE(g.success_by_margin[0]);
  EXPECT_TRUE(g.success_predicted_contacts);
}

TEST(AmEvaluation, LiftedPredictedFootIsDroppedAndTheOtherThreeStillCount) {
  // Body 6 cm back and right: the CoM is well inside the triangle RF, LH, RH. LF is 12 cm up.
  // A four-foot prediction should lose LF only (docs/method.md: a predicted foot counts if it is
  // within 20 mm of the others' plane) and then succeed on the remaining three.
  // Regression: groundedContacts() once measured each foot against the plane through the other
  // three, lifted LF included, so RF, LH and RH were dropped too and the set came out empty.
  const Snapshot lifted = shiftedPose({-0.06, -0.06, 0}, kWithoutLf, LF, 0.12);
  const auto traj = hold(features(lifted), 2);
  const EpisodeOutcome three = evaluateTrajectory(ctx(), traj, kWithoutLf, kWithoutLf);
  ASSERT_TRUE(three.success_by_margin[0]);
  ASSERT_TRUE(three.success_predicted_contacts);
  const EpisodeOutcome four = evaluateTrajectory(ctx(), traj, kWithoutLf, kAllFeet);
  EXPECT_TRUE(four.success_predicted_contacts);
}

TEST(AmEvaluation, OneTickJumpGivesTwentyRadPerSecond) {
  const FeatureVector x = nominalFeatures();
  std::vector<FeatureVector> traj = hold(x, 10);
  for (std::size_t t = 5; t < traj.size(); ++t) traj[t][kGroupQ + 1] += 0.1;  // LF_HFE steps once at tick 5
  const EpisodeOutcome o = evaluateTrajectory(ctx(), traj, kAllFeet, std::nullopt);
  EXPECT_NEAR(o.max_joint_velocity, 0.1 * 200, 1e-9);
  EXPECT_NEAR(o.max_joint_acceleration, 0.1 * 200 * 200, 1e-6);  // 0 -> 20 -> 0 rad/s
  EXPECT_NEAR(o.joint_change, 0.1, 1e-12);
  // The velocity includes tick 0: a jump straight after x0 counts too.
  std::vector<FeatureVector> first = hold(x, 3);
  for (std::size_t t = 1; t < first.size(); ++t) first[t][kGroupQ + 1] += 0.1;
  EXPECT_NEAR(evaluateTrajectory(ctx(), first, kAllFeet, std::nullopt).max_joint_velocity, 20.0, 1e-9);
  // A slower tick rate halves it.
  EvaluationContext slow{ctx().model, ctx().config, ctx().collisions, 100.0};
  EXPECT_NEAR(evaluateTrajectory(slow, traj, kAllFeet, std::nullopt).max_joint_velocity, 10.0, 1e-9);
}

TEST(AmEvaluation, JointOutsideLimitsAtOneTick) {
  const FeatureVector x = nominalFeatures();
  std::vector<FeatureVector> traj = hold(x, 8);
  traj[4][kGroupQ + 0] = test::robotModel().upper_limit[0] + 0.05;  // LF_HAA past its limit, then back
  const EpisodeOutcome o = evaluateTrajectory(ctx(), traj, kAllFeet, std::nullopt);
  EXPECT_FALSE(o.within_joint_limits);
  EXPECT_FALSE(o.kinematically_feasible());
  EXPECT_TRUE(o.success_by_margin[0]);  // the final state is the nominal one
  std::vector<FeatureVector> low = hold(x, 8);
  low[8][kGroupQ + 3] = test::robotModel().lower_limit[3] - 0.05;  // RF_HAA below, at the final tick
  EXPECT_FALSE(evaluateTrajectory(ctx(), low, kAllFeet, std::nullopt).within_joint_limits);
}

TEST(AmEvaluation, NanJointIsInfeasibleAndDoesNotCrash) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t at : {std::size_t(0), std::size_t(3), std::size_t(6)}) {
    std::vector<FeatureVector> traj = hold(nominalFeatures(), 6);
    traj[at][kGroupQ + 2] = nan;
    EpisodeOutcome o;
    EXPECT_NO_THROW(o = evaluateTrajectory(ctx(), traj, kAllFeet, kAllFeet)) << "NaN at tick " << at;
    EXPECT_FALSE(o.kinematically_feasible()) << at;
    EXPECT_FALSE(o.max_joint_velocity <= test::robotConfig().velocity_limit_paper) << at;
    for (bool s : o.success_by_margin) EXPECT_FALSE(s) << at;
    EXPECT_FALSE(o.success_lp) << at;
    EXPECT_FALSE(o.success_predicted_contacts) << at;
  }
}

TEST(AmEvaluation, EvaluateTrajectoriesMatchesOneByOne) {
  std::vector<FeatureVector> jump = hold(nominalFeatures(), 4);
  jump[2][kGroupQ + 7] += 0.05;
  const std::vector<FeatureVector> still = hold(nominalFeatures(), 4);
  const std::vector<const std::vector<FeatureVector>*> trajs{&still, &jump, &still};
  const auto out = evaluateTrajectories(test::robotModel(), test::robotConfig(), trajs, {kAllFeet, kAllFeet, kWithoutLf},
                                        {std::nullopt, kAllFeet, std::nullopt}, 2);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].max_joint_velocity, 0.0);
  EXPECT_NEAR(out[1].max_joint_velocity, 10.0, 1e-9);
  EXPECT_TRUE(out[1].success_predicted_contacts);
  const EpisodeOutcome single = evaluateTrajectory(ctx(), still, kWithoutLf, std::nullopt);
  EXPECT_EQ(out[2].success_by_margin, single.success_by_margin);
  EXPECT_EQ(out[2].success_lp, single.success_lp);
}

TEST(PredictedContacts, StanceBitsMapToTheirContactSets) {
  for (int s = 0; s < kStances; ++s) {
    const StanceBits bits = stanceBits(s);
    std::array<double, kStanceOutputs> p{}, hard{};
    for (int k = 0; k < kStanceOutputs; ++k) {
      p[k] = bits[k] > 0.5 ? 0.99 : 0.01;
      hard[k] = bits[k];  // exactly 0 and 1: the log-likelihood must not blow up
    }
    EXPECT_EQ(predictedContacts(p), stanceContacts(s)) << "stance " << s;
    EXPECT_EQ(predictedContacts(hard), stanceContacts(s)) << "stance " << s;
  }
  // Odd stances lift a foot: 1 LH, 3 LF, 5 RH, 7 RF.
  EXPECT_EQ(predictedContacts({0.99, 0.99, 0.01, 0.01}), (ContactSet{true, true, false, true}));
  EXPECT_EQ(predictedContacts({0.01, 0.99, 0.99, 0.01}), kWithoutLf);
}

}  // namespace lw
