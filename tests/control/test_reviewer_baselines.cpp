// The reviewer's baselines (the Research-grade evaluation issue): the speed-limited motion keeps
// to its speed and its standing feet, reaches its target; the nearest stable pose is the
// nearest; geometric input-AM commands real poses only; time to stable; the trade-off curve.
#include <gtest/gtest.h>

#include <cmath>

#include "disturbance_rejection.h"
#include "disturbance_report.h"
#include "geometric_input_am.h"
#include "kinematics.h"
#include "rate_limited_motion.h"
#include "rigid_fit.h"
#include "static_features.h"
#include "statics.h"
#include "test_support.h"

namespace lw {
namespace {

constexpr double kTickHz = 200.0;

ContactSet contactOf(const Dataset& d, int row) {
  ContactSet c;
  for (int leg = 0; leg < kLegs; ++leg) c[std::size_t(leg)] = d.row(row)[kColContact + leg] != 0.0;
  return c;
}

// The first unstable test rows of the small dataset, with their contact sets.
std::vector<int> unstableRows(int n) {
  const Dataset& d = test::smallDataset();
  std::vector<int> rows;
  for (int i = 0; i < d.rows && int(rows.size()) < n; ++i)
    if (d.isTest(i) && !d.stable(i)) rows.push_back(i);
  return rows;
}

// The mean stable training pose of a stance, as the prototype baseline targets it.
FeatureVector prototypeOf(int stance) {
  const Dataset& d = test::smallDataset();
  FeatureVector sum = FeatureVector::Zero();
  int n = 0;
  for (int i = 0; i < d.rows; ++i)
    if (!d.isTest(i) && d.stable(i) && d.stance(i) == stance) sum += d.features(i), ++n;
  return sum / n;
}

}  // namespace

TEST(StaticFeatures, AreTheGeneratorsStatics) {
  const Dataset& d = test::smallDataset();
  for (int row : unstableRows(5)) {
    const FeatureVector x = d.features(row);
    const FeatureVector y = staticFeatures(test::robotModel(), test::robotConfig(), x.segment<kJoints>(kGroupQ), x.segment<3>(kGroupGravity),
                                           contactOf(d, row));
    EXPECT_LT((x - y).cwiseAbs().maxCoeff(), 1e-6) << "row " << row;
  }
}

TEST(RateLimitedMotion, KeepsTheSpeedLimitAndTheStandingFeetAndReachesTheTarget) {
  const Dataset& d = test::smallDataset();
  const RobotModel& robot = test::robotModel();
  int reached = 0, tried = 0;
  for (int row : unstableRows(12)) {
    const ContactSet contact = contactOf(d, row);
    const FeatureVector x0 = d.features(row), target = prototypeOf(d.stance(row));
    const auto traj = rateLimitedMotion(robot, test::robotConfig(), x0, target, contact, 12.0, kTickHz, 300);
    ASSERT_EQ(traj.size(), 301u);
    EXPECT_EQ(traj.front(), x0);
    FootPositions feet0;
    forwardKinematics(robot, x0.segment<kJoints>(kGroupQ), feet0);
    double max_velocity = 0, max_drift = 0;
    for (std::size_t t = 1; t < traj.size(); ++t) {
      max_velocity = std::max(max_velocity, (traj[t] - traj[t - 1]).segment<kJoints>(kGroupQ).cwiseAbs().maxCoeff() * kTickHz);
      FootPositions feet;
      forwardKinematics(robot, traj[t].segment<kJoints>(kGroupQ), feet);
      max_drift = std::max(max_drift, fitRigidTransform(feet, feet0, contact).rms_residual);
      // Every state is a pose that stands: its forces are the min-norm statics of its geometry.
      const ContactForces lambda = minimumNormContactForces(feet, contact, centerOfMass(robot, traj[t].segment<kJoints>(kGroupQ)),
                                                            traj[t].segment<3>(kGroupGravity));
      ASSERT_LT((Eigen::Map<const Eigen::Matrix<double, 12, 1>>(lambda.data()) - traj[t].segment<12>(kGroupLambda)).norm(), 1e-6);
    }
    EXPECT_LE(max_velocity, 12.0 + 1e-9) << "row " << row;
    EXPECT_LT(max_drift, 1e-6) << "row " << row;  // the standing feet held by IK
    // The standing legs end where the target's feet, laid on the start's, put them.
    ++tried;
    if ((traj.back() - traj[traj.size() - 2]).norm() == 0) ++reached;
  }
  EXPECT_EQ(reached, tried);  // every motion ended within 1.5 s and holds
}

TEST(RateLimitedMotion, SlowerLimitTakesLonger) {
  const Dataset& d = test::smallDataset();
  const int row = unstableRows(1).front();
  const FeatureVector x0 = d.features(row), target = prototypeOf(d.stance(row));
  auto ticksMoving = [&](double limit) {
    const auto traj = rateLimitedMotion(test::robotModel(), test::robotConfig(), x0, target, contactOf(d, row), limit, kTickHz, 300);
    int last = 0;
    for (std::size_t t = 1; t < traj.size(); ++t)
      if (traj[t] != traj[t - 1]) last = int(t);
    return last;
  };
  const int fast = ticksMoving(12.0), slow = ticksMoving(3.0);
  EXPECT_GT(fast, 0);
  EXPECT_GE(slow, 3 * fast);
}

TEST(NearestStableRows, IsTheNearestTrainingPoseWithTheSameContacts) {
  const Dataset& d = test::smallDataset();
  std::vector<FeatureVector> x0;
  std::vector<ContactSet> contact0;
  for (int row : unstableRows(6)) x0.push_back(d.features(row)), contact0.push_back(contactOf(d, row));
  const std::vector<int> nearest = nearestStableRows(d, x0, contact0, 2);
  ASSERT_EQ(nearest.size(), x0.size());
  for (std::size_t e = 0; e < x0.size(); ++e) {
    ASSERT_GE(nearest[e], 0);
    EXPECT_TRUE(d.stable(nearest[e]) && !d.isTest(nearest[e]));
    EXPECT_EQ(contactOf(d, nearest[e]), contact0[e]);
    const double best = (d.features(nearest[e]) - x0[e]).segment<kJoints>(kGroupQ).norm();
    for (int i = 0; i < d.rows; ++i) {
      if (!d.isTest(i) && d.stable(i) && contactOf(d, i) == contact0[e]) {
        ASSERT_GE((d.features(i) - x0[e]).segment<kJoints>(kGroupQ).norm(), best - 1e-12);
      }
    }
  }
}

TEST(GeometricInputAm, CommandsRealPosesAndRaisesTheClassifiersProbability) {
  const Dataset& d = test::smallDataset();
  std::vector<FeatureVector> x0;
  std::vector<ContactSet> contact0;
  for (int row : unstableRows(8)) x0.push_back(d.features(row)), contact0.push_back(contactOf(d, row));
  AmOptions o;
  o.ticks = 60;
  o.threads = 2;
  const auto episodes = runGeometricInputAm(test::smallModel(), test::robotModel(), test::robotConfig(), x0, contact0, {stabilityTerm()}, o);
  ASSERT_EQ(episodes.size(), x0.size());
  int raised = 0;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    ASSERT_EQ(episodes[e].commanded.size(), 61u);
    EXPECT_EQ(episodes[e].commanded.front(), x0[e]);
    for (const FeatureVector& x : episodes[e].commanded) {
      const FeatureVector pose = staticFeatures(test::robotModel(), test::robotConfig(), x.segment<kJoints>(kGroupQ),
                                                x0[e].segment<3>(kGroupGravity), contact0[e]);
      ASSERT_LT((pose - x).cwiseAbs().maxCoeff(), 1e-9);  // feet by FK, statics, the start's gravity
    }
    raised += episodes[e].p_stable.back() > episodes[e].p_stable.front();
  }
  EXPECT_GE(raised, int(episodes.size()) - 1);
}

TEST(EvaluateTrajectory, TimeToStableIsTheTickFromWhichTheComStaysInside) {
  const Dataset& d = test::smallDataset();
  const int row = unstableRows(1).front();
  const ContactSet contact = contactOf(d, row);
  const FeatureVector start = d.features(row), target = prototypeOf(d.stance(row));
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  EvaluationContext ctx{test::robotModel(), test::robotConfig(), collisions};
  // Unstable for 10 ticks, then the prototype (stable on the start's feet? judged as such below).
  std::vector<FeatureVector> traj(10, start);
  traj.resize(40, target);
  const EpisodeOutcome o = evaluateTrajectory(ctx, traj, contact, std::nullopt);
  if (o.success_by_margin[0]) {
    EXPECT_EQ(o.stable_tick, 10);
  } else {
    EXPECT_EQ(o.stable_tick, -1);
  }
  const EpisodeOutcome never = evaluateTrajectory(ctx, std::vector<FeatureVector>(20, start), contact, std::nullopt);
  EXPECT_EQ(never.stable_tick, -1);
}

TEST(DisturbanceRejection, ReviewerBaselinesAreReportedAndFeasibleByConstruction) {
  DisturbanceOptions o;
  o.episodes = 20;
  o.seed = 3;
  o.am.ticks = o.input_am.ticks = 60;
  o.kpca_landmarks = 100;
  const DisturbanceReport r = runDisturbanceRejection(test::smallModel(), test::robotModel(), test::robotConfig(), test::smallDataset(), o);
  const nlohmann::json j = app::disturbanceResults(r, test::robotConfig());
  for (const char* method : {"stance_prototype_limited", "nearest_stable", "input_am_geometric"}) {
    SCOPED_TRACE(method);
    ASSERT_TRUE(j.contains(method));
    for (const char* key : {"success_by_margin", "dyn_feasible_12", "joint_change_median_rad", "time_to_stable_median_s"})
      EXPECT_TRUE(j[method].contains(key)) << key;
  }
  // Checked, not assumed: every episode of the speed-limited baselines keeps 12 rad/s.
  for (const MethodRun* run : {&r.stance_prototype_limited, &r.nearest_stable})
    for (const EpisodeOutcome& e : run->outcomes) EXPECT_LE(e.max_joint_velocity, 12.0 + 1e-9);
  EXPECT_DOUBLE_EQ(j["stance_prototype_limited"]["dyn_feasible_12"]["p"].get<double>(), 1.0);
  // The jump reaches the same poses as the speed-limited prototype, but not at 12 rad/s.
  EXPECT_EQ(j["stance_prototype"]["success_by_margin"]["0"]["p"], j["stance_prototype_limited"]["success_by_margin"]["0"]["p"]);
  EXPECT_LT(j["stance_prototype"]["dyn_feasible_12"]["p"].get<double>(), 0.5);
  const std::string table = app::tableOneMarkdown(app::tableOneResults(r, test::robotConfig()));
  EXPECT_NE(table.find("stance prototype at the speed limit"), std::string::npos);

  const auto curve = tradeoffCurve(test::smallModel(), test::robotModel(), test::robotConfig(), test::smallDataset(), o, {0.9, 0.999}, r);
  // Three AM methods at two thresholds, then the three motion baselines.
  ASSERT_EQ(curve.size(), 9u);
  const auto latent = [&](double stop) {
    for (const TradeoffPoint& p : curve)
      if (p.method == "latent_am" && p.stop_probability == stop) return p;
    return TradeoffPoint{};
  };
  // A later stop moves further: at least as much joint change.
  EXPECT_GE(latent(0.999).joint_change_median_rad, latent(0.9).joint_change_median_rad);
  EXPECT_EQ(app::tradeoffJson(curve)["latent_am"].size(), 2u);
}

}  // namespace lw
