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
FeatureVector walkNominalFeatures() {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  return features(*nominalSnapshot(ctx));
}

// The analytic gradient of one 16-tick window's loss (small model, z near the nominal pose)
// against central differences along random directions.
void expectWindowGradientMatches(const WalkOptions& o, std::uint64_t seed) {
  const TrainedModel& model = test::smallModel();
  Rng rng(seed);
  const FeatureVector start = walkNominalFeatures();
  nn::Matrix<float> z = encodeMean(model.latent, nn::Matrix<float>(model.standardizer.apply(start).cast<float>())).replicate(1, o.ticks_per_window);
  for (int c = 0; c < z.cols(); ++c)
    for (int r = 0; r < z.rows(); ++r) z(r, c) += float(0.1 * rng.normal());
  const JointVector q = start.head<kJoints>();
  nn::Matrix<float> grad;
  const double loss = walkWindowLoss(model, test::robotModel(), z, q, q, 0, o, &grad);
  ASSERT_GT(loss, 0.0);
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

// One window of 40 ticks, `iterations` steps.
WalkOptions oneShortWindow(int iterations) {
  WalkOptions o;
  o.windows = 1;
  o.ticks_per_window = 40;
  o.iterations = iterations;
  return o;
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
  // The paper's terms (Eq. 8). The foot terms treat the decoded gravity direction and the
  // slip anchors as constants (a deliberate stop-gradient), so they are left out here.
  WalkOptions o;
  o.ticks_per_window = 16;
  o.threads = 1;
  o.ground_weight = o.slip_weight = o.clearance_weight = o.footprint_weight = o.sway_weight = 0;
  expectWindowGradientMatches(o, 3);
}

TEST(Walk, KnotDecodedLossGradientMatchesFiniteDifferencesAndSkipsTheTicksBetween) {
  // Decoded at ticks 0, 3, ..., 15 (and interpolated between): the gradient still matches, it
  // is 0 on the columns between knots, and moving such a column leaves the loss as it was.
  WalkOptions o;
  o.ticks_per_window = 17;  // knots 0, 3, 6, 9, 12, 15 and the last, 16
  o.knot_ticks = 3;
  o.threads = 1;
  o.ground_weight = o.slip_weight = o.clearance_weight = o.footprint_weight = o.sway_weight = 0;
  expectWindowGradientMatches(o, 5);

  const TrainedModel& model = test::smallModel();
  const FeatureVector start = walkNominalFeatures();
  nn::Matrix<float> z = encodeMean(model.latent, nn::Matrix<float>(model.standardizer.apply(start).cast<float>())).replicate(1, 17);
  Rng rng(6);
  for (int c = 0; c < z.cols(); ++c)
    for (int r = 0; r < z.rows(); ++r) z(r, c) += float(0.1 * rng.normal());
  const JointVector q = start.head<kJoints>();
  nn::Matrix<float> grad;
  const double loss = walkWindowLoss(model, test::robotModel(), z, q, q, 0, o, &grad);
  for (int c = 0; c < z.cols(); ++c) {
    const bool knot = c % 3 == 0 || c == 16;
    EXPECT_EQ(grad.col(c).isZero(0), !knot) << "column " << c;
  }
  nn::Matrix<float> moved = z;
  moved.col(4).array() += 1.0f;
  EXPECT_EQ(walkWindowLoss(model, test::robotModel(), moved, q, q, 0, o, nullptr), loss);
  moved.col(3).array() += 1.0f;
  EXPECT_NE(walkWindowLoss(model, test::robotModel(), moved, q, q, 0, o, nullptr), loss);
}

TEST(Walk, AKnotPlanIsLinearBetweenItsKnots) {
  // Knots every 4 ticks of a 40-tick window: each tick between two knots is their linear blend
  // (the start's offset ramps out linearly too), while a plan decoded at every tick is not.
  WalkOptions o = oneShortWindow(8);
  const FeatureVector start = walkNominalFeatures();
  // Knots 0, 4, ..., 36 and the last tick, 39 (a shorter last segment).
  const auto largestBend = [&](const WalkPlan& plan) {
    double bend = 0;
    for (int a = 0; a < 39; a += 4) {
      const int b = std::min(a + 4, 39);
      for (int t = a + 1; t < b; ++t) {
        const double w = double(t - a) / (b - a);
        const FeatureVector blend = (1 - w) * plan.ticks[std::size_t(a)].x + w * plan.ticks[std::size_t(b)].x;
        bend = std::max(bend, (plan.ticks[std::size_t(t)].x - blend).head<kJoints>().cwiseAbs().maxCoeff());
      }
    }
    return bend;
  };
  const WalkPlan every_tick = planWalk(test::smallModel(), test::robotModel(), start, o);
  o.knot_ticks = 4;
  const WalkPlan knots = planWalk(test::smallModel(), test::robotModel(), start, o);
  ASSERT_EQ(knots.ticks.size(), 40u);
  EXPECT_LT(largestBend(knots), 1e-5);
  EXPECT_GT(largestBend(every_tick), 1e-4);
  o.knot_ticks = 11;  // more than a quarter of the window
  EXPECT_THROW(planWalk(test::smallModel(), test::robotModel(), start, o), std::invalid_argument);
}

TEST(Walk, WindowLossIsTheSameOnOneAndTwoThreadsAndWithAReusedWorkspace) {
  // The ticks are split into column blocks over the threads; every tick's numbers must not
  // depend on the split, nor on buffers a workspace kept from an earlier call.
  WalkOptions o;
  o.ticks_per_window = 80;
  const FeatureVector start = walkNominalFeatures();
  const TrainedModel& model = test::smallModel();
  Rng rng(11);
  nn::Matrix<float> z = encodeMean(model.latent, nn::Matrix<float>(model.standardizer.apply(start).cast<float>())).replicate(1, 80);
  for (int c = 0; c < z.cols(); ++c)
    for (int r = 0; r < z.rows(); ++r) z(r, c) += float(0.1 * rng.normal());
  const JointVector q = start.head<kJoints>();
  nn::Matrix<float> one, two, reused, other;
  o.threads = 1;
  const double loss_one = walkWindowLoss(model, test::robotModel(), z, q, q, 0, o, &one);
  o.threads = 2;
  WalkWorkspace workspace(2);
  // A different window first, so the workspace holds stale numbers of the same shape.
  walkWindowLoss(model, test::robotModel(), nn::Matrix<float>(z * 0.5f), q, q, 2, o, &other, false, &workspace);
  const double loss_two = walkWindowLoss(model, test::robotModel(), z, q, q, 0, o, &two);
  const double loss_reused = walkWindowLoss(model, test::robotModel(), z, q, q, 0, o, &reused, false, &workspace);
  EXPECT_EQ(loss_one, loss_two);
  EXPECT_EQ(loss_two, loss_reused);
  EXPECT_EQ((one - two).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ((two - reused).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_GT((other - two).cwiseAbs().maxCoeff(), 0.0f);
}

TEST(Walk, SamePlanTwice) {
  WalkOptions o = oneShortWindow(5);
  const FeatureVector start = walkNominalFeatures();
  const WalkPlan a = planWalk(test::smallModel(), test::robotModel(), start, o);
  const WalkPlan b = planWalk(test::smallModel(), test::robotModel(), start, o);
  ASSERT_EQ(a.ticks.size(), 40u);
  for (std::size_t t = 0; t < a.ticks.size(); ++t) EXPECT_EQ(a.ticks[t].x, b.ticks[t].x);
  o.windows = 0;
  EXPECT_THROW(planWalk(test::smallModel(), test::robotModel(), start, o), std::invalid_argument);
}

TEST(Walk, AWindowAGaitCycleLaterStartsFromTheWindowBeforeIt) {
  // Four 40-tick windows: windows 0 and 2 (and 1 and 3) start in the same stance. With a warm
  // start, windows 2 and 3 begin from the solutions of 0 and 1 and take warm_iterations.
  WalkOptions o;
  o.windows = 4;
  o.ticks_per_window = 40;
  o.iterations = 20;
  o.warm_iterations = 1;
  o.warm_step_fraction = 1e-6;  // one all but empty step: window 2 is window 0's solution, moved
  o.start_ramp_ticks = 0;        // window 0 as decoded, without the offset to the real start
  const FeatureVector start = walkNominalFeatures();
  const WalkPlan warm = planWalk(test::smallModel(), test::robotModel(), start, o);
  EXPECT_EQ(warm.iterations_per_window, (std::vector<int>{20, 20, 1, 1}));
  EXPECT_FALSE(warmStartedWindow(o, 1));
  EXPECT_TRUE(warmStartedWindow(o, 2));
  EXPECT_EQ(iterationsBefore(o, 4), 42);
  EXPECT_EQ(walkIterationsDone(o, 2, 1), 41);
  EXPECT_EQ(walkIterationsDone(o, 4 + 1, 7), 42 + 20 + 7) << "a goal's second plan counts on from the first";
  // After the first transition (where the offset to the last window's end fades out) window 2
  // decodes what window 0 did, and its first tick follows window 1's last as any tick follows
  // the one before.
  const auto q = [&](int t) -> JointVector { return warm.ticks[std::size_t(t)].x.head<kJoints>(); };
  double replay = 0, joint_step = 0, start_step = (q(80) - q(79)).cwiseAbs().maxCoeff();
  for (int t = 10; t < 40; ++t) replay = std::max(replay, (q(80 + t) - q(t)).cwiseAbs().maxCoeff());
  for (int t = 1; t < 160; ++t)
    if (t != 80) joint_step = std::max(joint_step, (q(t) - q(t - 1)).cwiseAbs().maxCoeff());
  EXPECT_LT(replay, 1e-4);
  EXPECT_LT(start_step, 2 * joint_step + 1e-3);
  // Without the warm start every window takes `iterations` and window 2 is optimised anew.
  o.warm_iterations = 0;
  const WalkPlan cold = planWalk(test::smallModel(), test::robotModel(), start, o);
  EXPECT_EQ(cold.iterations_per_window, (std::vector<int>{20, 20, 20, 20}));
  EXPECT_EQ(iterationsBefore(o, 4), 80);
  for (int t = 0; t < 80; ++t) EXPECT_EQ(cold.ticks[std::size_t(t)].x, warm.ticks[std::size_t(t)].x) << "the first cycle is the same";
  o.warm_iterations = -1;
  EXPECT_THROW(planWalk(test::smallModel(), test::robotModel(), start, o), std::invalid_argument);
}

TEST(Walk, JudgeSeesALiftedFootAndKeepsTheBaseStill) {
  // The nominal pose, then LF lifted by 60 mm (IK), then put down again: stances 0 3 4.
  const RobotModel& m = test::robotModel();
  FeatureVector x = walkNominalFeatures();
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
  ASSERT_EQ(g.step_lengths.size(), 1u);
  EXPECT_NEAR(g.step_lengths[0], 0.0, 1e-9);
}

TEST(Walk, JudgeMeasuresAStepForward) {
  // LF lifted by 60 mm, moved 50 mm forward in the air and put down: a 50 mm step, no travel yet
  // (three feet still hold the base where it was).
  const RobotModel& m = test::robotModel();
  const FeatureVector x = walkNominalFeatures();
  std::vector<FeatureVector> states(30, x);
  FootPositions feet;
  forwardKinematics(m, x.head<kJoints>(), feet);
  for (int t = 10; t < 30; ++t) {
    FootPositions moved = feet;
    moved(0, LF) += t < 15 ? 0.0 : 0.05;  // straight up, then forward in the air, then down
    moved(2, LF) += t < 20 ? 0.06 : 0.0;
    states[std::size_t(t)].head<kJoints>() = *inverseKinematics(m, moved);
  }
  const WalkGeometry g = judgeWalk(m, test::robotConfig(), states, 200.0);
  ASSERT_EQ(g.step_lengths.size(), 1u);
  EXPECT_NEAR(g.step_lengths[0], 0.05, 1e-6);
  EXPECT_NEAR(g.distance, 0.0, 1e-6);
}

TEST(Walk, JudgeOnASlopeTakesHeightsAlongItsNormal) {
  // The stance-0 pose stood on 10 degrees of pitch, LF stepped 5 cm forward along the ground in
  // the air: judged on that ground, all four feet stand at the start and the end, the step runs
  // along the ground, the feet sit on its plane and the LP passes every tick. Judged as level
  // ground, the front feet would read 12 cm above the hind ones and never stand.
  const RobotModel& m = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  SelfCollisionChecker collisions(m, config.self_collision_excluded_pairs);
  SamplingContext ctx{m, config, collisions};
  const GroundPlane slope{10 * M_PI / 180, 0};
  const auto s = stanceSnapshot(ctx, 0, slope);
  ASSERT_TRUE(s);
  const FeatureVector x = features(*s);
  std::vector<FeatureVector> states(40, x);
  FootPositions feet;
  forwardKinematics(m, x.head<kJoints>(), feet);
  for (int t = 10; t < 40; ++t) {
    FootPositions moved = feet;  // the base is parallel to the ground: its x runs along the slope
    moved(0, LF) += t < 15 ? 0.0 : 0.05;
    moved(2, LF) += t < 20 ? 0.06 : 0.0;
    states[std::size_t(t)].head<kJoints>() = *inverseKinematics(m, moved);
  }
  const WalkGeometry g = judgeWalk(m, config, states, 200.0, {}, slope);
  for (int t : {0, 5, 39}) EXPECT_EQ(g.contact[std::size_t(t)], (ContactSet{true, true, true, true})) << t;
  EXPECT_FALSE(g.contact[15][LF]);
  ASSERT_EQ(g.step_lengths.size(), 1u);
  EXPECT_NEAR(g.step_lengths[0], 0.05, 1e-3);
  EXPECT_TRUE(g.stable_lp[0] && g.stable_lp[5] && g.stable_lp[39]);  // four feet down (on three the CoM may leave the triangle)
  FootPositions last;
  forwardKinematics(m, states[39].head<kJoints>(), last);
  for (int leg = 0; leg < kLegs; ++leg)
    EXPECT_NEAR(slope.distanceAbove(g.base_in_world[39] * Eigen::Vector3d(last.col(leg))), config.foot_radius, 2e-3) << kLegNames[leg];
  const WalkGeometry level = judgeWalk(m, config, states, 200.0);
  EXPECT_FALSE(level.contact[0][LF] && level.contact[0][RF] && level.contact[39][LF]);
}

TEST(Walk, JudgeStandsTheWalkOnFlatGround) {
  // LF lifted by 60 mm and put down 4 mm higher (in the base frame) than it started, under the
  // 5 mm touch-down height: on flat ground the base must tilt so that all four feet stand at
  // z = foot radius. (Anchoring the touch-down where the plan's world had the foot kept the base
  // level and the ground stepped up 4 mm; over a long walk such steps tilted the plan's world.)
  const RobotModel& m = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const FeatureVector x = walkNominalFeatures();
  std::vector<FeatureVector> states(40, x);
  FootPositions feet;
  forwardKinematics(m, x.head<kJoints>(), feet);
  for (int t = 10; t < 40; ++t) {
    FootPositions moved = feet;
    moved(2, LF) += t < 20 ? 0.06 : 0.004;
    states[std::size_t(t)].head<kJoints>() = *inverseKinematics(m, moved);
  }
  const WalkGeometry g = judgeWalk(m, config, states, 200.0);
  ASSERT_TRUE(g.contact[39][LF]);
  const Eigen::Isometry3d& base = g.base_in_world[39];
  FootPositions last;
  forwardKinematics(m, states[39].head<kJoints>(), last);
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_NEAR((base * Eigen::Vector3d(last.col(leg))).z(), config.foot_radius, 0.0025) << leg;
  const double tilt = std::acos(std::clamp(base.linear()(2, 2), -1.0, 1.0));
  EXPECT_GT(tilt, 1e-3);
  const double tilt_before = std::acos(std::clamp(g.base_in_world[5].linear()(2, 2), -1.0, 1.0));
  EXPECT_LT(tilt_before, 1e-6);
}

TEST(Walk, FootprintTargetFollowsTheStances) {
  WalkOptions o;
  o.hold_fraction = 0.4;
  const double nx = o.nominal_foot_x, step = o.command.forward_m;
  // Stance 0 held: RF stepped last (+3/8 of a step), LH is next (-3/8).
  const auto at0 = footprintTarget(0, 0, 100, o);
  EXPECT_NEAR(at0[RF].x(), nx + 3.0 / 8 * step, 1e-12);
  EXPECT_NEAR(at0[RH].x(), -nx + 1.0 / 8 * step, 1e-12);
  EXPECT_NEAR(at0[LF].x(), nx - 1.0 / 8 * step, 1e-12);
  EXPECT_NEAR(at0[LH].x(), -nx - 3.0 / 8 * step, 1e-12);
  // Stance 2 reached (after two transitions): LH has stepped a whole step relative to the
  // other three, which keep their spacing.
  const auto at2 = footprintTarget(0, 200, 100, o);
  EXPECT_NEAR(at2[LH].x(), -nx + 3.0 / 8 * step, 1e-12);
  EXPECT_NEAR((at2[LH].x() - at2[RH].x()) - (at0[LH].x() - at0[RH].x()), step, 1e-12);
  EXPECT_NEAR(at2[LF].x() - at2[RF].x(), at0[LF].x() - at0[RF].x(), 1e-12);
  // The window's last transition (3 -> 4) with an end hold of 0.2 arrives 20 ticks early.
  const auto early = footprintTarget(0, 380, 100, o, 0.2), late = footprintTarget(0, 380, 100, o, 0.0);
  const auto at4 = footprintTarget(4, 0, 100, o);
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_NEAR(early[std::size_t(leg)].x(), at4[std::size_t(leg)].x(), 1e-12);
  EXPECT_GT(std::abs(late[LF].x() - at4[LF].x()), 1e-3);
}

TEST(Walk, FootprintAndSwayGradientsMatchFiniteDifferences) {
  WalkOptions o;
  o.ticks_per_window = 16;
  o.threads = 1;
  o.velocity_weight = o.acceleration_weight = o.stability_weight = o.stance_weight = 0;
  o.ground_weight = o.slip_weight = o.clearance_weight = 0;
  o.footprint_weight = 1e4;
  o.sway_weight = 1e7;
  expectWindowGradientMatches(o, 5);
}

TEST(Walk, StanceSnapshotPutsTheFeetWhereTheStanceDoes) {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  const auto s0 = stanceSnapshot(ctx, 0), s2 = stanceSnapshot(ctx, 2);
  ASSERT_TRUE(s0 && s2);
  const double step = test::robotConfig().step_length;
  // Stance 0: LH is 3/8 + 1/8 of a step behind RH; in stance 2 it is 3/8 + 1/8 ahead.
  EXPECT_NEAR(s0->feet_in_base(0, LH) - s0->feet_in_base(0, RH), -0.5 * step, 1e-3);
  EXPECT_NEAR(s2->feet_in_base(0, LH) - s2->feet_in_base(0, RH), 0.5 * step, 1e-3);
  EXPECT_TRUE(s0->stable);
  EXPECT_THROW(stanceSnapshot(ctx, 1), std::invalid_argument);
}

}  // namespace lw
