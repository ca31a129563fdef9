// The reproduced walk (issue "Walking", paper IV-D): the default walk with the shipped model,
// judged by its decoded geometry and tracked in Bullet, meets the targets. Behaviour
// only (the 2 s planning budget is measured by `latentwalk walk`, not here).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "hashing.h"
#include "trajectory_io.h"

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
  const TrainedModel model = readModel(std::string(LATENTWALK_SOURCE_DIR) + "/assets/models/anymal_c.lwmodel", config.hash);
  SelfCollisionChecker collisions(robot, config.self_collision_excluded_pairs);
  SamplingContext ctx{robot, config, collisions};
  const auto start = stanceSnapshot(ctx, 0);
  ASSERT_TRUE(start);
  WalkOptions o;
  o.command.forward_m = config.step_length;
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

  // The plan itself, byte for byte: trajectory.csv as `latentwalk walk` writes it, against the
  // digest of the last intended change (Walk issue: the overspeed term in the loss). Only the
  // Release build (-O3 -march=x86-64-v3) rounds like the reference; other builds skip this part.
  const std::string csv = (std::filesystem::temp_directory_path() / ("latentwalk-walk-digest-" + std::to_string(getpid()) + ".csv")).string();
  writeTrajectoryCsv(csv, walkTrajectory(robot, config, plan, g, o.tick_hz));
  std::ifstream in(csv, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(csv);
  ASSERT_GT(bytes.size(), 100000u);
#ifdef LATENTWALK_REFERENCE_BUILD
  EXPECT_EQ(fnv1a64(bytes), 0x81700c70d0c79d13ull) << "the default walk's trajectory.csv changed: if intended, move the digest "
                                                      "and say why in docs/experiments.md";
  // The loss per window of that plan.
  const double loss_before[] = {13827.076042097178, 13334.468367440501, 12597.10941230252};
  ASSERT_EQ(plan.loss_per_window.size(), 3u);
  for (int w = 0; w < 3; ++w) EXPECT_NEAR(plan.loss_per_window[std::size_t(w)], loss_before[w], 1e-12 * loss_before[w]) << "window " << w;
#endif
  // The breakdown sums to the window loss, and every default term contributes (overspeed adds
  // nothing to a plan under the speed limit).
  ASSERT_EQ(plan.loss_terms_per_window.size(), 3u);
  for (std::size_t w = 0; w < 3; ++w) {
    double sum = 0;
    for (const auto& term : plan.loss_terms_per_window[w]) {
      if (term.name == "overspeed") {
        EXPECT_EQ(term.value, 0.0) << "window " << w;
        continue;
      }
      EXPECT_GT(term.value, 0.0) << term.name << " in window " << w;
      sum += term.value;
    }
    EXPECT_NEAR(sum, plan.loss_per_window[w], 1e-9 * sum);
  }

  // Physics (the Physics issue): the stance-aware controller in both engines. The issue's
  // targets: no fall, slip per stance phase (median <= 3 mm, max <= 15 mm), distance within 10 %,
  // heading and sideways drift, the attitude within 0.02 rad of the plan's (0.016 in both
  // engines), and no contact break (in the Release build, which rounds like the reference). The
  // engines track trajectory.csv as written, as `latentwalk simulate` and Python's simulate do:
  // MuJoCo's count of breaks turns on 1e-9 of the plan (docs/experiments.md, "The overspeed term").
  const Trajectory trajectory = parseTrajectoryCsv(bytes, "the default walk's trajectory.csv");
  std::size_t plan_phases = 0;  // the plan's own contact phases: each foot's first, then every touch-down
  for (int leg = 0; leg < kLegs; ++leg)
    for (std::size_t t = 0; t < g.contact.size(); ++t)
      plan_phases += g.contact[t][leg] && (t == 0 || !g.contact[t - 1][leg]);
  ASSERT_EQ(plan_phases, 10u);
  int breaks_before = 0, breaks_now = 0;
  for (PhysicsEngineKind engine : {PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco}) {
    SimulationOptions options;
    options.engine = engine;
    const SimulationResult sim = simulateTrajectory(robot, config, trajectory, options);
    const char* name = engineName(engine);
    EXPECT_FALSE(sim.fell) << name;
    EXPECT_LE(sim.slip_median_m, 0.003) << name;
    EXPECT_LE(sim.slip_max_m, 0.015) << name;
    EXPECT_NEAR(sim.distance_m, g.distance, 0.10 * g.distance) << name << ": walked " << sim.distance_m << " m, the plan " << g.distance;
    EXPECT_NEAR(sim.plan_distance_m, g.distance, 1e-9) << name;
    // Measured at rest (after the 0.5 s hold), nearer the plan's end than at the still-moving last tick.
    EXPECT_LT(std::abs(sim.distance_m - g.distance), std::abs(sim.distance_at_last_tick_m - g.distance)) << name;
    EXPECT_LE(std::abs(sim.heading_change_rad), 0.05) << name;
    EXPECT_LE(std::abs(sim.lateral_drift_m), 0.05) << name;
    EXPECT_LE(sim.attitude_error_max_rad, 0.02) << name;
#ifdef LATENTWALK_REFERENCE_BUILD
    EXPECT_EQ(sim.contact_breaks, 0) << name;
#else
    EXPECT_LE(sim.contact_breaks, 2) << name;
#endif
    EXPECT_GE(sim.stance_phases.size(), plan_phases) << name << ": every contact phase of the plan stands in the engine";
    // The earlier joint-only tracking on the same plan, for the difference.
    options.tracking = TrackingMode::JointPd;
    const SimulationResult joint = simulateTrajectory(robot, config, trajectory, options);
    EXPECT_FALSE(joint.fell) << name;
    EXPECT_LE(joint.tracking_rms_rad, 0.05) << name;
    EXPECT_LT(sim.attitude_error_max_rad, 0.5 * joint.attitude_error_max_rad) << name;
    EXPECT_LT(sim.contact_breaks, joint.contact_breaks) << name;
    // Without the support shift, the PD's share of the least load, foot placement, the soft
    // touch-down and the stiff landing (and with the earlier least load), breaks come back (with
    // the 5 ms contact rule too; docs/experiments.md, "The last break").
    SimulationOptions earlier;
    earlier.engine = engine;
    earlier.stance.support_margin_m = 0;
    earlier.stance.least_load_counts_pd = false;
    earlier.stance.foot_placement_gain = 0;
    earlier.stance.touchdown_speed_mps = 0;
    earlier.stance.landing_height_m = 0;
    earlier.stance.min_normal_load = 0.03;
    earlier.stance.pd_in_distribution = false;
    earlier.stance.friction_active_set = false;
    earlier.stance.touchdown_search_ticks = 0;
    earlier.stance.lift_contact_load = 0;
    earlier.stance.standing_height_m = 0.002;
    const SimulationResult before = simulateTrajectory(robot, config, trajectory, earlier);
    EXPECT_FALSE(before.fell) << name;
    breaks_before += before.contact_breaks;
    breaks_now += sim.contact_breaks;
    std::cout << name << ": contact breaks " << sim.contact_breaks << ", the earlier tracker's " << before.contact_breaks << "\n";
  }
#ifdef LATENTWALK_REFERENCE_BUILD
  // Over both engines (MuJoCo's earlier tracker keeps its contacts since the tracker reads the end
  // hold as held ticks: docs/experiments.md, "Where the reference starts and ends").
  EXPECT_GT(breaks_before, breaks_now);
#endif
  // Bullet's sliding under joint-only tracking (116 mm in one stance phase before) is gone.
  SimulationOptions joint_bullet;
  joint_bullet.tracking = TrackingMode::JointPd;
  const SimulationResult joint = simulateTrajectory(robot, config, trajectory, joint_bullet);
  const SimulationResult stance = simulateTrajectory(robot, config, trajectory, SimulationOptions{});
  EXPECT_GT(joint.slip_max_m, 0.05);
  EXPECT_LT(stance.slip_max_m, 0.2 * joint.slip_max_m);
}

}  // namespace lw
