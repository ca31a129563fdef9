// The reproduced walk (issue "Walking", paper IV-D): the default walk with the shipped model,
// judged by its decoded geometry and tracked in Bullet, meets the targets. Behaviour
// only (the 2 s planning budget is measured by `latentwalk walk`, not here).
#include <gtest/gtest.h>

#include "model_file.h"
#include "physics_simulation.h"
#include "sampling.h"
#include "self_collision.h"
#include "test_support.h"
#include "walk_evaluation.h"
#include "walk_planner.h"

namespace lw {

TEST(WalkTargets, DefaultWalkMeetsThePlanAndPhysicsTargets) {
  const RobotModel& robot = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const TrainedModel model = readModel(std::string(LATENTWALK_SOURCE_DIR) + "/assets/models/default.lwmodel", config.hash);
  SelfCollisionChecker collisions(robot, config.self_collision_excluded_pairs);
  SamplingContext ctx{robot, config, collisions};
  const auto start = stanceSnapshot(ctx, 0);
  ASSERT_TRUE(start);
  WalkOptions o;
  o.step_length = config.step_length;
  o.nominal_foot_x = config.nominal_foot_x;
  const WalkPlan plan = planWalk(model, robot, features(*start), o);
  ASSERT_EQ(plan.ticks.size(), 1200u);
  std::vector<FeatureVector> states;
  for (const auto& t : plan.ticks) states.push_back(t.x);
  const WalkGeometry g = judgeWalk(robot, config, states, o.tick_hz);

  // Six steps: lifts and touch-downs of LH LF RH RF LH LF, in order.
  EXPECT_TRUE(g.stances_in_order);
  EXPECT_EQ(g.stances_visited.size(), 13u);
  EXPECT_EQ(g.step_lengths.size(), 6u);
  for (double step : g.step_lengths) EXPECT_GT(step, 0.05) << "every step goes forward (the stance geometry: 0.14 m)";
  EXPECT_GE(g.stable_fraction_lp, 0.95);
  EXPECT_LE(g.max_joint_velocity, 12.0);
  EXPECT_LE(g.slip_median, 0.005);
  EXPECT_GE(g.distance, 0.15);

  const SimulationResult sim = simulateTrajectory(robot, config, walkTrajectory(robot, config, plan, g, o.tick_hz), SimulationOptions{});
  EXPECT_FALSE(sim.fell);
  EXPECT_LE(sim.tracking_rms_rad, 0.05);
  EXPECT_NEAR(sim.distance_m, g.distance, 0.25 * g.distance) << "Bullet walked " << sim.distance_m << " m, the plan " << g.distance << " m";
}

}  // namespace lw
