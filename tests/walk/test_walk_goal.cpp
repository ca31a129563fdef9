// A walk pointed at a goal (walk_goal.h): the step that reaches a goal, the windows it takes, the
// pose a judged walk reached, and the commanded footprints against the command.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "asset_paths.h"
#include "robot_config.h"
#include "sampling.h"
#include "test_support.h"
#include "walk_goal.h"
#include "walk_setup.h"
#include "walk_window.h"

namespace lw {
namespace {

void expectPoseNear(const GroundPose& a, const GroundPose& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.yaw, b.yaw, tol);
}

TEST(WalkGoal, StepTowardsAGoalReachesItInTheGivenCycles) {
  for (const GroundPose goal : {GroundPose{0.6, 0, 0}, GroundPose{0, 0.3, 0}, GroundPose{0, 0, M_PI / 2}, GroundPose{0.707, 0.707, M_PI / 4},
                                GroundPose{-0.2, 0.1, -1.0}}) {
    for (double cycles : {1.0, 1.5, 4.0}) {
      const StepCommand step = stepTowards(goal, cycles);
      expectPoseNear(poseAfterSteps(step, cycles), goal, 1e-12);
      // Half the cycles reach a pose that, repeated, is the goal: the twist is constant.
      const GroundPose half = poseAfterSteps(step, cycles / 2);
      const double c = std::cos(half.yaw), s = std::sin(half.yaw);
      expectPoseNear(GroundPose{half.x + c * half.x - s * half.y, half.y + s * half.x + c * half.y, 2 * half.yaw}, goal, 1e-12);
    }
  }
  // Straight ahead: the step is the distance over the cycles; on the spot: no translation.
  const StepCommand straight = stepTowards({0.6, 0, 0}, 1.5);
  EXPECT_NEAR(straight.forward_m, 0.4, 1e-15);
  EXPECT_TRUE(straight.straight());
  const StepCommand spin = stepTowards({0, 0, M_PI / 2}, 2);
  EXPECT_NEAR(spin.forward_m, 0, 1e-15);
  EXPECT_NEAR(spin.lateral_m, 0, 1e-15);
  EXPECT_NEAR(spin.yaw_rad, M_PI / 4, 1e-15);
  // A constant-curvature arc to a point 1 m away at 45 degrees ends turned 90 degrees: forward
  // with a constant turn, no sideways step.
  const StepCommand arc = stepTowards({std::cos(M_PI / 4), std::sin(M_PI / 4), M_PI / 2}, 2);
  EXPECT_NEAR(arc.lateral_m, 0, 1e-15);
  EXPECT_NEAR(arc.forward_m, M_PI / 4 / std::sqrt(2.0), 1e-12);  // the arc's length over 2 cycles
  EXPECT_THROW(stepTowards({1, 0, 0}, 0), std::invalid_argument);
}

TEST(WalkGoal, WindowsForAGoalKeepTheStepWithinItsLimits) {
  const StepLimits limits;  // 0.20 m, 0.10 m, 30 degrees per cycle; a window is half a cycle
  EXPECT_EQ(windowsForGoal({0.6, 0, 0}, limits), 6);
  EXPECT_EQ(windowsForGoal({0.61, 0, 0}, limits), 7);
  EXPECT_EQ(windowsForGoal({0, 0.3, 0}, limits), 6);
  EXPECT_EQ(windowsForGoal({0, 0, M_PI / 2}, limits), 6);
  EXPECT_EQ(windowsForGoal({0.01, 0, 0}, limits), 1);
  EXPECT_EQ(windowsForGoal({100, 0, 0}, limits), 100);
  for (const GroundPose goal : {GroundPose{0.9, 0.2, 0.4}, GroundPose{-0.3, 0.5, -2.0}}) {
    const int windows = windowsForGoal(goal, limits);
    const StepCommand step = stepTowards(goal, windows * kCyclesPerWindow);
    EXPECT_LE(std::abs(step.forward_m), limits.forward_m + 1e-12);
    EXPECT_LE(std::abs(step.lateral_m), limits.lateral_m + 1e-12);
    EXPECT_LE(std::abs(step.yaw_rad), limits.yaw_rad + 1e-12);
    const StepCommand tighter = stepTowards(goal, (windows - 1) * kCyclesPerWindow);  // one window fewer breaks a limit
    EXPECT_TRUE(std::abs(tighter.forward_m) > limits.forward_m || std::abs(tighter.lateral_m) > limits.lateral_m ||
                std::abs(tighter.yaw_rad) > limits.yaw_rad);
  }
}

TEST(WalkGoal, ReachedPoseIsTheLastBaseInTheFirstBasesFrameOnTheGround) {
  WalkGeometry g;
  Eigen::Isometry3d first = Eigen::Isometry3d::Identity(), last = Eigen::Isometry3d::Identity();
  first.translate(Eigen::Vector3d(1.0, 2.0, 0.5)).rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  // 0.3 m along the first heading (world +y), 0.1 m to its left (world -x), turned 0.2 rad more,
  // and tilted in roll and lifted: on the ground neither counts.
  last.translate(Eigen::Vector3d(1.0 - 0.1, 2.0 + 0.3, 0.55))
      .rotate(Eigen::AngleAxisd(M_PI / 2 + 0.2, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()));
  g.base_in_world = {first, last};
  expectPoseNear(reachedPose(g), GroundPose{0.3, 0.1, 0.2}, 1e-12);
  // On a slope the same motion in the slope's plane reads the same.
  GroundPlane slope;
  slope.pitch_rad = 0.2;
  slope.roll_rad = -0.1;
  const Eigen::Matrix3d r = slope.rotation();
  WalkGeometry on_slope;
  for (const Eigen::Isometry3d& pose : g.base_in_world) {
    Eigen::Isometry3d tilted = Eigen::Isometry3d::Identity();
    tilted.linear() = r * pose.linear();
    tilted.translation() = r * pose.translation();
    on_slope.base_in_world.push_back(tilted);
  }
  expectPoseNear(reachedPose(on_slope, slope), GroundPose{0.3, 0.1, 0.2}, 1e-12);
  EXPECT_NE(reachedPose(on_slope).x, 0.3);  // read as level ground, it is off
  // The judge's base stands upright to gravity on a slope (not tilted with it): the same.
  WalkGeometry upright;
  for (const Eigen::Isometry3d& pose : on_slope.base_in_world) {
    Eigen::Isometry3d b = pose;
    const Eigen::Vector3d heading = pose.linear().col(0);
    b.linear() = Eigen::AngleAxisd(std::atan2(heading.y(), heading.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    upright.base_in_world.push_back(b);
  }
  // (Its heading, the x axis laid onto the plane, differs from the tilted frame's by up to the
  // slope's roll-pitch coupling: here 0.02 rad, 6 mm over the 0.32 m.)
  EXPECT_NEAR(reachedPose(upright, slope).yaw, 0.2, 0.02);
  EXPECT_LT(std::hypot(reachedPose(upright, slope).x - 0.3, reachedPose(upright, slope).y - 0.1), 0.01);
  // A walk that turns past half a turn says so: 4 rad in 40 ticks.
  WalkGeometry spin;
  for (int t = 0; t <= 40; ++t) {
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    b.rotate(Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d::UnitZ()));
    spin.base_in_world.push_back(b);
  }
  EXPECT_NEAR(reachedPose(spin).yaw, 4.0, 1e-12);
  // The goal placed in the world from the first base is where the last base stands, on the plane.
  const GoalInWorld placed = goalInWorld(on_slope.base_in_world.front(), GroundPose{0.3, 0.1, 0.2}, slope);
  EXPECT_NEAR(slope.distanceAbove(placed.position), 0, 1e-12);
  const Eigen::Vector3d last_on_plane =
      on_slope.base_in_world.back().translation() - slope.distanceAbove(on_slope.base_in_world.back().translation()) * slope.normal();
  EXPECT_LT((placed.position - last_on_plane).norm(), 1e-12);
  EXPECT_NEAR(placed.heading.dot(slope.normal()), 0, 1e-12);
  const GoalError e = goalError({0.3, 0.1, 0.2}, {0.33, 0.14, 0.2 - 2 * M_PI + 0.05});
  EXPECT_NEAR(e.position_m, 0.05, 1e-12);
  EXPECT_NEAR(e.yaw_rad, 0.05, 1e-12);
}

TEST(WalkGoal, CommandedFootprintsMoveAsTheCommandedTwist) {
  const double nx = 0.36, ny = 0.28;
  // Straight: the paper's footprint.
  const StepCommand paper{0.14};
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector2d p = commandedFootPosition(leg, 3.0 / 8, nx, ny, paper);
    EXPECT_DOUBLE_EQ(p.x(), (isFrontLeg(leg) ? nx : -nx) + 3.0 / 8 * 0.14);
    EXPECT_DOUBLE_EQ(p.y(), isLeftLeg(leg) ? ny : -ny);
  }
  // Between stance 0 and stance 2 (LH swings) the three standing feet hold still in the world,
  // so in the base frame they move by the inverse of a quarter cycle's twist: fitted rigidly,
  // turned by -yaw / 4 and shifted back by a quarter of the step.
  WalkOptions o;
  o.hold_fraction = 0.4;
  o.nominal_foot_x = nx;
  o.nominal_foot_y = ny;
  for (const StepCommand command : {StepCommand{0.0, 0.0, 0.4}, StepCommand{0.0, 0.12, 0.0}, StepCommand{0.15, 0.05, -0.3}}) {
    o.command = command;
    const auto a = footprintTarget(0, 0, 100, o), b = footprintTarget(0, 200, 100, o);
    Eigen::Vector2d ca = Eigen::Vector2d::Zero(), cb = Eigen::Vector2d::Zero();
    for (int leg : {LF, RH, RF}) ca += a[std::size_t(leg)] / 3, cb += b[std::size_t(leg)] / 3;
    double cross = 0, dot = 0;
    for (int leg : {LF, RH, RF}) {
      const Eigen::Vector2d pa = a[std::size_t(leg)] - ca, pb = b[std::size_t(leg)] - cb;
      cross += pa.x() * pb.y() - pa.y() * pb.x();
      dot += pa.dot(pb);
    }
    EXPECT_NEAR(std::atan2(cross, dot), -command.yaw_rad / 4, 0.01 + 0.05 * std::abs(command.yaw_rad));
    // The whole footprint stays centred on the feet's centroid.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : b) mean += p / kLegs;
    EXPECT_LT(mean.norm(), 1e-12);
    // The swinging foot lands ahead in the commanded direction: LH moves by about one step.
    const Eigen::Vector2d lh = (b[LH] - cb) - (a[LH] - ca);
    const Eigen::Vector2d step(command.forward_m, command.lateral_m);
    if (step.norm() > 0) {
      EXPECT_GT(lh.dot(step), 0.8 * step.squaredNorm());
    }
  }
}

TEST(WalkGoal, SampledCommandsSpreadTheStancesFeet) {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext level{test::robotModel(), test::robotConfig(), collisions};
  SamplingContext turning = level;
  turning.ranges.yaw_min_rad = -0.5, turning.ranges.yaw_max_rad = 0.5;
  turning.ranges.lateral_min = -0.1, turning.ranges.lateral_max = 0.1;
  Rng rng_level(3), rng_turning(3);
  // The lateral spread of the stance feet around their nominal places grows with the commands.
  double spread_level = 0, spread_turning = 0;
  int n_level = 0, n_turning = 0;
  for (int i = 0; i < 200; ++i) {
    const int stance = 2 * (i % 4);
    if (const auto s = drawSnapshot(level, stance, rng_level, nullptr))
      for (int leg = 0; leg < kLegs; ++leg, ++n_level)
        spread_level += std::pow(s->feet_in_base(1, leg) - s->feet_in_base.row(1).mean() - (isLeftLeg(leg) ? 0.28 : -0.28), 2);
    if (const auto s = drawSnapshot(turning, stance, rng_turning, nullptr))
      for (int leg = 0; leg < kLegs; ++leg, ++n_turning)
        spread_turning += std::pow(s->feet_in_base(1, leg) - s->feet_in_base.row(1).mean() - (isLeftLeg(leg) ? 0.28 : -0.28), 2);
  }
  ASSERT_GT(n_level, 200);
  ASSERT_GT(n_turning, 200);
  EXPECT_GT(spread_turning / n_turning, 2.0 * spread_level / n_level);
}

TEST(WalkGoal, FrontEndsTurnATargetIntoWindowsAndAGoal) {
  WalkOptions o;  // windows of 2 s
  EXPECT_FALSE(app::resolveWalkTarget({}, o));
  EXPECT_EQ(o.windows, 3);
  app::WalkTarget t;
  t.duration_s = 10.0;
  EXPECT_FALSE(app::resolveWalkTarget(t, o));  // a straight walk of 10 s
  EXPECT_EQ(o.windows, 5);
  t.velocity = GroundPose{0.05, 0.0, 0.1};
  t.duration_s = 4.0;
  const auto goal = app::resolveWalkTarget(t, o);
  ASSERT_TRUE(goal);
  EXPECT_EQ(o.windows, 2);
  expectPoseNear(*goal, poseAfterSteps({0.2, 0.0, 0.4}, 1.0), 1e-12);  // 4 s is one cycle: 0.2 m and 0.4 rad
  app::WalkTarget g;
  g.goal = GroundPose{0.6, 0.0, 0.0};
  expectPoseNear(*app::resolveWalkTarget(g, o), *g.goal, 0);
  EXPECT_EQ(o.windows, 6);  // 0.2 m per cycle
  app::WalkTarget both = g;
  both.velocity = GroundPose{0.1, 0, 0};
  both.duration_s = 4.0;
  EXPECT_THROW(app::resolveWalkTarget(both, o), std::invalid_argument);
  app::WalkTarget no_duration;
  no_duration.velocity = GroundPose{0.1, 0, 0};
  EXPECT_THROW(app::resolveWalkTarget(no_duration, o), std::invalid_argument);
  app::WalkTarget too_short = g, too_far, nan_goal;
  too_short.duration_s = 0.2;
  too_far.goal = GroundPose{100.0, 0.0, 0.0};
  nan_goal.goal = GroundPose{0.1, std::nan(""), 0.0};
  for (const app::WalkTarget& bad : {too_short, too_far, nan_goal}) EXPECT_THROW(app::resolveWalkTarget(bad, o), std::invalid_argument);
  // Past half a turn: four windows of 40 degrees... the goal keeps its full yaw.
  app::WalkTarget spin;
  spin.goal = GroundPose{0.0, 0.0, 4.0};
  expectPoseNear(*app::resolveWalkTarget(spin, o), GroundPose{0.0, 0.0, 4.0}, 0);
  EXPECT_EQ(o.windows, 16);
}

TEST(WalkGoal, AGoalThatNeedsALongStepPicksTheFasterCadence) {
  // TOWR's walk, 0.6 m in 6 s: at 2 s windows 0.4 m a cycle (past StepLimits' 0.2 m), so the
  // front ends that pick the cadence walk it at 1.5 s windows (four of them, 0.3 m a cycle).
  app::WalkTarget towr;
  towr.goal = GroundPose{0.6, 0.0, 0.0};
  towr.duration_s = 6.0;
  WalkOptions kept;
  app::resolveWalkTarget(towr, kept);
  EXPECT_EQ(kept.ticks_per_window, 400);  // a window length the user gave (or a front end fixed)
  EXPECT_EQ(kept.windows, 3);
  towr.pick_cadence = true;
  WalkOptions picked;
  app::resolveWalkTarget(towr, picked);
  EXPECT_EQ(picked.ticks_per_window, app::kLongStepWindowTicks);
  EXPECT_EQ(picked.windows, 4);
  EXPECT_NEAR(stepTowards(*towr.goal, picked.windows * kCyclesPerWindow).forward_m, 0.3, 1e-12);
  // 0.2 m a cycle is within the limit: the 2 s windows stay; so does a user's own cadence.
  app::WalkTarget near = towr;
  near.goal = GroundPose{0.3, 0.0, 0.0};
  WalkOptions slow;
  app::resolveWalkTarget(near, slow);
  EXPECT_EQ(slow.ticks_per_window, 400);
  WalkOptions own;
  own.ticks_per_window = 350;
  app::resolveWalkTarget(towr, own);
  EXPECT_EQ(own.ticks_per_window, 350);
  // A velocity held for the duration the same way: 0.1 m/s is 0.4 m per 4 s cycle.
  app::WalkTarget velocity;
  velocity.velocity = GroundPose{0.1, 0.0, 0.0};
  velocity.duration_s = 6.0;
  velocity.pick_cadence = true;
  WalkOptions v;
  app::resolveWalkTarget(velocity, v);
  EXPECT_EQ(v.ticks_per_window, app::kLongStepWindowTicks);
  // Over 5 s: three 1.5 s windows, so the velocity leads 0.45 m (not the 2 s windows' 0.6 m).
  velocity.duration_s = 5.0;
  WalkOptions five;
  const auto five_goal = app::resolveWalkTarget(velocity, five);
  ASSERT_TRUE(five_goal);
  EXPECT_EQ(five.windows, 3);
  EXPECT_NEAR(five_goal->x, 0.45, 1e-12);
  // Past 100 of the faster windows (150 s) the walk keeps its 2 s windows and its whole duration.
  velocity.velocity = GroundPose{0.09, 0.0, 0.0};
  velocity.duration_s = 160.0;
  WalkOptions long_walk;
  EXPECT_NEAR(app::resolveWalkTarget(velocity, long_walk)->x, 14.4, 1e-9);
  EXPECT_EQ(long_walk.ticks_per_window, 400);
  EXPECT_EQ(long_walk.windows, 80);
}

TEST(WalkGoal, Go1sStepLimitTakesItsArcOverTwiceTheWindows) {
  // Go1's config halves ANYmal's 0.20 m a cycle (walk_step_limit_forward_m), so its 1 m arc to
  // 45 degrees (1.11 m along the arc) takes 23 windows, not 12; ANYmal C keeps 0.20 m.
  const RobotConfig go1 = loadRobotConfig(robotConfigPath(app::assetsDirectory(), "go1"));
  const RobotConfig anymal = loadRobotConfig(robotConfigPath(app::assetsDirectory(), "anymal_c"));
  EXPECT_DOUBLE_EQ(go1.walk_step_limit_forward_m, 0.10);
  EXPECT_DOUBLE_EQ(anymal.walk_step_limit_forward_m, 0.20);
  app::WalkTarget arc;
  arc.goal = GroundPose{0.707, 0.707, M_PI / 2};
  WalkOptions small, big;
  app::applyRobotToWalk(small, go1);
  app::applyRobotToWalk(big, anymal);
  app::resolveWalkTarget(arc, small);
  app::resolveWalkTarget(arc, big);
  EXPECT_EQ(small.windows, 23);
  EXPECT_EQ(big.windows, 12);
  EXPECT_LE(stepTowards(*arc.goal, small.windows * kCyclesPerWindow).forward_m, 0.10);
  std::ifstream in(robotConfigPath(app::assetsDirectory(), "go1"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = R"("walk_step_limit_forward_m": {"value": 0.10)";
  ASSERT_NE(text.find(key), std::string::npos);
  EXPECT_NO_THROW(parseRobotConfig(text, "go1.json"));
  text.replace(text.find(key), key.size(), R"("walk_step_limit_forward_m": {"value": 0)");
  EXPECT_THROW(parseRobotConfig(text, "go1.json"), RobotConfigError);
}

TEST(WalkGoal, PlanningToAGoalReaimsOnceAndKeepsTheCloserPlan) {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  const auto stand = stanceSnapshot(ctx, 0);
  ASSERT_TRUE(stand);
  WalkOptions o;
  o.windows = 1;
  o.ticks_per_window = 80;
  o.iterations = 4;
  o.threads = 1;
  const GroundPose goal{0.1, 0.02, 0.2};
  GoalTolerance once{1e9, 1e9, 1};  // met at once: one plan
  const GoalWalk first = planWalkToGoal(test::smallModel(), test::robotModel(), test::robotConfig(), features(*stand), o, goal, once);
  EXPECT_EQ(first.plans, 1);
  const StepCommand wanted = stepTowards(goal, 0.5);
  EXPECT_EQ(first.command.forward_m, wanted.forward_m);
  EXPECT_EQ(first.command.yaw_rad, wanted.yaw_rad);
  expectPoseNear(first.reached, reachedPose(first.geometry), 0);
  EXPECT_EQ(first.error.position_m, goalError(goal, first.reached).position_m);
  GoalTolerance strict{0, 0, 1};  // never met: a second plan, re-aimed by the first's shortfall
  const GoalWalk second = planWalkToGoal(test::smallModel(), test::robotModel(), test::robotConfig(), features(*stand), o, goal, strict);
  EXPECT_EQ(second.plans, 2);
  EXPECT_LE(second.error.position_m + second.error.yaw_rad, first.error.position_m + first.error.yaw_rad);
  EXPECT_GT(second.plan.seconds, 0);
  // Every plan is kept in order (metrics.json's attempts): the first is the one-plan walk, the
  // returned one is among them, and their seconds add up to the walk's.
  ASSERT_EQ(first.attempts.size(), 1u);
  ASSERT_EQ(second.attempts.size(), 2u);
  EXPECT_EQ(second.attempts[0].error.position_m, first.error.position_m);
  EXPECT_EQ(second.attempts[0].command.yaw_rad, first.command.yaw_rad);
  EXPECT_EQ(second.attempts[1].command.yaw_rad == second.command.yaw_rad ? second.attempts[1].error.yaw_rad : second.attempts[0].error.yaw_rad,
            second.error.yaw_rad);
  EXPECT_NEAR(second.attempts[0].seconds + second.attempts[1].seconds, second.plan.seconds, 1e-12);
  if (second.command.forward_m != first.command.forward_m) {
    // The second plan won: its step is the first's plus the shortfall per cycle.
    const StepCommand realised = stepTowards(first.reached, 0.5);
    const StepLimits twice;
    EXPECT_NEAR(second.command.forward_m, std::clamp(2 * wanted.forward_m - realised.forward_m, -2 * twice.forward_m, 2 * twice.forward_m), 1e-12);
    EXPECT_NEAR(second.command.yaw_rad, std::clamp(2 * wanted.yaw_rad - realised.yaw_rad, -2 * twice.yaw_rad, 2 * twice.yaw_rad), 1e-12);
  }
  // A model per step (a family, app/common/command_model.h): the re-aimed plan asks for the model
  // of the re-aimed step, the first's shortfall added; with one model the plans are the same.
  std::vector<StepCommand> asked;
  const GoalWalk family = planWalkToGoal(
      [&asked](const StepCommand& step) -> const TrainedModel& {
        asked.push_back(step);
        return test::smallModel();
      },
      test::robotModel(), test::robotConfig(), features(*stand), o, goal, strict);
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[0].forward_m, wanted.forward_m);
  EXPECT_EQ(asked[0].yaw_rad, wanted.yaw_rad);
  const StepCommand realised = stepTowards(first.reached, 0.5);
  const StepLimits limits;  // a re-aimed step stays within twice the limits
  const auto within = [](double v, double limit) { return std::clamp(v, -2 * limit, 2 * limit); };
  EXPECT_NEAR(asked[1].forward_m, within(2 * wanted.forward_m - realised.forward_m, limits.forward_m), 1e-12);
  EXPECT_NEAR(asked[1].lateral_m, within(2 * wanted.lateral_m - realised.lateral_m, limits.lateral_m), 1e-12);
  EXPECT_NEAR(asked[1].yaw_rad, within(2 * wanted.yaw_rad - realised.yaw_rad, limits.yaw_rad), 1e-12);
  EXPECT_EQ(family.plan.ticks.size(), second.plan.ticks.size());
  EXPECT_EQ(family.error.position_m, second.error.position_m);
  // A re-aim that plans no closer with a model of its own step is planned again, the same step,
  // with the best plan's model. The re-aimed step's model here has a zero last decoder layer:
  // every code decodes to the mean pose, so its plan stands still and loses.
  TrainedModel frozen = test::smallModel();
  frozen.latent.decoder.layers.back().weight.setZero();
  std::vector<StepCommand> steps;
  GoalTolerance twice_more{0, 0, 2};
  const GoalWalk third = planWalkToGoal(
      [&](const StepCommand& step) -> const TrainedModel& {
        steps.push_back(step);
        return steps.size() == 1 ? test::smallModel() : frozen;
      },
      test::robotModel(), test::robotConfig(), features(*stand), o, goal, twice_more);
  ASSERT_EQ(third.attempts.size(), 3u);
  EXPECT_EQ(steps.size(), 2u);  // the third plan asked for no model: it took the first's
  const GoalAttempt &a1 = third.attempts[0], &a2 = third.attempts[1], &a3 = third.attempts[2];
  ASSERT_LT(a1.error.position_m + a1.error.yaw_rad, a2.error.position_m + a2.error.yaw_rad);  // the standing plan lost
  EXPECT_NEAR(a2.command.yaw_rad, within(2 * wanted.yaw_rad - realised.yaw_rad, limits.yaw_rad), 1e-12);
  EXPECT_EQ(a2.model_step.yaw_rad, a2.command.yaw_rad);
  EXPECT_EQ(a3.command.yaw_rad, a2.command.yaw_rad);
  EXPECT_EQ(a3.command.forward_m, a2.command.forward_m);
  EXPECT_EQ(a3.model_step.yaw_rad, a1.model_step.yaw_rad);
  EXPECT_EQ(a3.model_step.yaw_rad, wanted.yaw_rad);
  // The retry is the small model's plan of the second step: the one-model walk's second plan.
  EXPECT_EQ(a3.error.position_m, second.attempts[1].error.position_m);
  EXPECT_EQ(a3.error.yaw_rad, second.attempts[1].error.yaw_rad);
  EXPECT_EQ(third.plans, 3);
  EXPECT_EQ(third.model_step.yaw_rad, wanted.yaw_rad);  // the first's or the retry's model: the first step's
  EXPECT_NEAR(third.plan.seconds, a1.seconds + a2.seconds + a3.seconds, 1e-12);
  // With one model a losing re-aim halves the next correction (never the losing step again):
  // every plan of the frozen model stands still, so none is closer than the first.
  const GoalWalk still = planWalkToGoal(frozen, test::robotModel(), test::robotConfig(), features(*stand), o, goal, twice_more);
  ASSERT_EQ(still.attempts.size(), 3u);
  const StepCommand stood = stepTowards(still.attempts[0].reached, 0.5);
  const GoalAttempt &s2 = still.attempts[1], &s3 = still.attempts[2];
  EXPECT_NEAR(s2.command.yaw_rad, within(2 * wanted.yaw_rad - stood.yaw_rad, limits.yaw_rad), 1e-12);
  EXPECT_NEAR(s3.command.forward_m, within(wanted.forward_m + 0.5 * (wanted.forward_m - stood.forward_m), limits.forward_m), 1e-12);
  EXPECT_NEAR(s3.command.yaw_rad, within(wanted.yaw_rad + 0.5 * (wanted.yaw_rad - stood.yaw_rad), limits.yaw_rad), 1e-12);
  EXPECT_NE(s3.command.yaw_rad, s2.command.yaw_rad);
}

TEST(WalkGoal, RenderReadsTheGoalBesideTheTrajectory) {
  const auto dir = std::filesystem::temp_directory_path() / ("latentwalk-goal-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string csv = (dir / "trajectory.csv").string();
  EXPECT_FALSE(app::goalOfWalk(csv));  // no metrics.json: no goal
  std::ofstream(dir / "metrics.json") << R"({"distance_m": 0.1})";
  EXPECT_FALSE(app::goalOfWalk(csv));
  std::ofstream(dir / "metrics.json") << R"({"goal": {"x_m": 0.5, "y_m": -0.25, "yaw_rad": 1.5}})";
  const auto goal = app::goalOfWalk(csv);
  ASSERT_TRUE(goal);
  expectPoseNear(*goal, GroundPose{0.5, -0.25, 1.5}, 0);
  std::ofstream(dir / "metrics.json") << R"({"goal": {"x_m": "far", "y_m": 0, "yaw_rad": 0}})";
  EXPECT_THROW(app::goalOfWalk(csv), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lw
