// `latentwalk bench`: speed of the planner's hot paths on this machine (median per call).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "commands.h"
#include "inverse_kinematics.h"
#include "kinematics.h"
#include "model_setup.h"
#include "physics_simulation.h"
#include "push_recovery.h"
#include "stability_predictor.h"
#include "robot_setup.h"
#include "sampling.h"
#include "stability_lp.h"
#include "statics.h"
#include "trajectory_io.h"
#include "walk_setup.h"

namespace lw::app {
namespace {
// TOWR's figure for its 0.6 m walk (8 swings) on this kind of 2-core machine: 0.87-0.94 s.
constexpr double kTowrSecondsPerMetre = 0.905 / 0.6;

struct BenchOptions {
  RobotOptions robot;
  ModelOptions model;
  int repeats = 200;
  std::string json;
  std::string trajectory = "out/walk/trajectory.csv";  // simulated in both engines when it exists
  int simulate_repeats = 5;
  int walk_repeats = 3;  // plans of the default walk (0: none)
  bool towr_walk = false;  // also TOWR's walk, 0.6 m in 6 s, with the model of its step
  int walk_iterations = 0;  // iterations per window of the timed walks (0: each walk's own)
  CommandModelOptions command_model;
};

struct SimulationSpeed {
  std::string engine;
  double real_time_factor_median = 0, real_time_factor_min = 0, step_us_median = 0;
};

// The walk simulated `repeats` times in one engine with simulate's defaults (stance tracking):
// real time factors, median and lowest, and the median wall time per physics step.
SimulationSpeed timeSimulation(const LoadedRobot& robot, const Trajectory& trajectory, PhysicsEngineKind engine, int repeats) {
  SimulationOptions options = simulationOptionsFor(robot.config);
  options.engine = engine;
  std::vector<double> factors, step_us;
  for (int r = 0; r < repeats; ++r) {
    const SimulationResult result = simulateTrajectory(robot.model, robot.config, trajectory, options);
    factors.push_back(result.realTimeFactor());
    step_us.push_back(1e6 * result.wall_seconds / (result.simulated_seconds / options.dt_s));
  }
  std::sort(factors.begin(), factors.end());
  std::sort(step_us.begin(), step_us.end());
  return {engineName(engine), factors[factors.size() / 2], factors.front(), step_us[step_us.size() / 2]};
}

struct Timing {
  std::string name;
  double median_us, p90_us;
  std::string target;
};

// Median over `repeats` batches of `batch` calls, as microseconds per call.
Timing timeIt(const std::string& name, int repeats, int batch, const std::function<void(int)>& call, std::string target) {
  std::vector<double> per_call;
  int counter = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int b = 0; b < batch; ++b) call(counter++);
    const auto t1 = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / batch);
  }
  std::sort(per_call.begin(), per_call.end());
  return {name, per_call[per_call.size() / 2], per_call[per_call.size() * 9 / 10], std::move(target)};
}

volatile double g_sink = 0;  // keeps the optimiser from dropping benchmarked work

// The closed loop (the Closed loop issue): one control tick of each AM controller on an observed
// state (AM always engaged: stop at p_stable 1), and push trials' physics against real time.
std::vector<Timing> closedLoopTimings(const LoadedRobot& robot, const TrainedModel& trained, const Snapshot& standing, int repeats,
                                      std::vector<std::pair<std::string, double>>& real_time_factors) {
  const ControllerContext context{robot.model, robot.config, &trained, nullptr};
  std::vector<Timing> timings;
  for (const auto& [method, steps] : {std::pair{"latent_am", 1}, {"latent_am", 5}, {"input_am", 1}}) {
    FeedbackOptions options;
    options.stop_probability = 1.0;
    options.am_steps_per_tick = steps;
    auto controller = makeFeedbackController(method, context, options);
    controller->reset(standing);
    timings.push_back(timeIt(std::string("closed loop: ") + method + " tick, " + std::to_string(steps) + " AM step(s)", repeats, 20,
                             [&](int) { g_sink = g_sink + controller->update(standing, 0.005).posture[0]; },
                             steps == 1 && std::string(method) == "latent_am" ? "<= 500 us" : ""));
  }
  for (const char* method : {"hold", "latent_am"})
    for (PhysicsEngineKind engine : {PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco}) {
      PushTrial trial;
      trial.method = method;
      trial.engine = engine;
      trial.impulse_mps = 0.5;
      PushOptions options;
      const auto t0 = std::chrono::steady_clock::now();
      runPushTrial(context, standing, trial, options);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      real_time_factors.emplace_back(std::string(method) + " (" + engineName(engine) + ")",
                                     (options.settle_s + options.duration_s + options.after_s) / wall);
    }
  return timings;
}

// The paper's timing claim (IV-C): the learned predictor on one sample and on batches of 1,000
// (one thread, two), the last three rows of the table.
std::vector<Timing> predictorTimings(const TrainedModel& trained, const std::vector<Snapshot>& snapshots, int repeats) {
  const StabilityPredictor predictor(trained);
  const auto pick = [&](int i) -> const Snapshot& { return snapshots[std::size_t(i) % snapshots.size()]; };
  Eigen::MatrixXd batch(kFeatureDim, 1000);
  for (int c = 0; c < 1000; ++c) batch.col(c) = features(pick(c));
  std::vector<Timing> timings;
  timings.push_back(timeIt("predictor: encode + stability, 1 sample", repeats, 1000,
                           [&](int i) { g_sink = g_sink + predictor.probability(features(pick(i))); }, "<= 10 us"));
  timings.push_back(timeIt("predictor: batch of 1000, 1 thread", std::max(20, repeats / 4), 1,
                           [&](int) { g_sink = g_sink + predictor.probabilities(batch, 1)[0]; }, ""));
  WorkerPool pool(2);
  timings.push_back(timeIt("predictor: batch of 1000, 2 threads", std::max(20, repeats / 4), 1,
                           [&](int) { g_sink = g_sink + predictor.probabilities(batch, pool)[0]; }, "<= 2000 us"));
  return timings;
}

// The table of timings, printed, and as JSON rows.
nlohmann::json reportTimings(const std::vector<Timing>& timings) {
  std::printf("%-40s %12s %12s   %s\n", "benchmark (one thread unless stated)", "median us", "p90 us", "target");
  nlohmann::json out = nlohmann::json::array();
  for (const Timing& t : timings) {
    std::printf("%-40s %12.3f %12.3f   %s\n", t.name.c_str(), t.median_us, t.p90_us, t.target.c_str());
    out.push_back({{"name", t.name}, {"median_us", t.median_us}, {"p90_us", t.p90_us}, {"target", t.target}});
  }
  return out;
}

// The problems Clp has to solve (the minimum-norm forces break a constraint).
std::vector<StabilityProblem> solverCases(const std::vector<StabilityProblem>& problems) {
  std::vector<StabilityProblem> hard;
  for (const StabilityProblem& p : problems) {
    StabilityLpPath path;
    isStaticallyStable(p, &path);
    if (path == StabilityLpPath::Solver) hard.push_back(p);
  }
  return hard;
}

// The default walk planned o.walk_repeats times with `latentwalk walk`'s defaults: median plan
// seconds, the distance it walks and seconds per metre, beside TOWR's figure for its 0.6 m walk
// (the Walk issue: 0.87-0.94 s on this kind of 2-core machine, one thread). Empty JSON for 0.
nlohmann::json timeWalkPlanning(const LoadedRobot& robot, const TrainedModel& trained, const BenchOptions& o) {
  if (o.walk_repeats < 1) return nlohmann::json::object();
  WalkOptions options;
  applyRobotToWalk(options, robot.config);
  if (o.walk_iterations > 0) options.iterations = o.walk_iterations;
  std::vector<double> seconds;
  double distance = 0;
  for (int r = 0; r < o.walk_repeats; ++r) {
    const PlannedWalk walk = planRobotWalk(robot, trained, options, "");
    seconds.push_back(walk.plan.seconds);
    distance = walk.geometry.distance;
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2], per_metre = distance > 1e-6 ? median / distance : 0.0;
  std::printf("walk plan, %d windows of %d iterations on %d threads: %.2f s for %.3f m = %.2f s per metre walked (TOWR: %.2f s/m, "
              "0.6 m in 0.87-0.94 s)\n",
              options.windows, options.iterations, options.threads, median, distance, per_metre, kTowrSecondsPerMetre);
  return {{"plan_seconds_median", median}, {"distance_m", distance}, {"seconds_per_metre", per_metre},
          {"towr_seconds_per_metre", kTowrSecondsPerMetre}, {"windows", options.windows}, {"threads", options.threads}};
}

// TOWR's walk straight at 1.5 s a window (docs/experiments.md, "TOWR's walk planned in half a
// second", "Decoding at knots"): the 0.40 m step's model, 4 windows of 300 ticks, 100 iterations
// at step 0.03, the last two warm-started with 40, decoded every third tick, as `walk
// --step-length 0.40 --windows 4 --window-ticks 300 --iterations 100 --step 0.03
// --warm-iterations 40 --knot-ticks 3`; planned o.walk_repeats times.
nlohmann::json timeTowrCadenceWalk(const LoadedRobot& robot, WalkModels& models, const BenchOptions& o) {
  WalkOptions options;
  applyRobotToWalk(options, robot.config);
  options.command.forward_m = 0.40;
  options.windows = 4;
  options.ticks_per_window = 300;
  options.iterations = o.walk_iterations > 0 ? o.walk_iterations : 100;
  options.step = 0.03;
  options.warm_iterations = std::min(40, options.iterations);
  options.knot_ticks = 3;
  models.of(options.command, options.ground);
  std::vector<double> seconds;
  PlannedWalk walk;
  for (int r = 0; r < o.walk_repeats; ++r) {
    walk = planRobotWalk(robot, models, options, {}, std::nullopt);
    seconds.push_back(walk.plan.seconds);
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2], distance = walk.geometry.distance;
  const double per_metre = distance > 1e-6 ? median / distance : 0.0;
  std::printf("TOWR's walk at 1.5 s a window (`walk --step-length 0.40 --windows 4 --window-ticks 300 --iterations %d --step 0.03 "
              "--warm-iterations %d --knot-ticks %d`), %d plans: %.2f s (lowest %.2f) for %.3f m = %.2f s per metre walked, %.1f %% LP-stable "
              "(TOWR: %.2f s/m, 0.6 m in 0.87-0.94 s)\n",
              options.iterations, options.warm_iterations, options.knot_ticks, o.walk_repeats, median, seconds.front(), distance, per_metre,
              100 * walk.geometry.stable_fraction_lp, kTowrSecondsPerMetre);
  return {{"plan_seconds_median", median}, {"plan_seconds_lowest", seconds.front()}, {"distance_m", distance},
          {"seconds_per_metre", per_metre}, {"stable_fraction_lp", walk.geometry.stable_fraction_lp},
          {"stances_in_order", walk.geometry.stances_in_order}, {"model", walk.metrics.value("model", "")},
          {"window_ticks", options.ticks_per_window}, {"knot_ticks", options.knot_ticks}, {"iterations", options.iterations}};
}

// TOWR's walk (0.6 m in 6 s) planned o.walk_repeats times as `walk --goal 0.6 0 0 --duration 6`
// plans it: with the model of its step (made first when the cache lacks it) and its re-aims; every
// plan's seconds count. Empty JSON unless --towr-walk.
nlohmann::json timeTowrWalk(const LoadedRobot& robot, const BenchOptions& o) {
  if (!o.towr_walk || o.walk_repeats < 1) return nlohmann::json::object();
  WalkOptions options;
  applyRobotToWalk(options, robot.config);
  if (o.walk_iterations > 0) options.iterations = o.walk_iterations;
  WalkTarget target;
  target.goal = GroundPose{0.6, 0.0, 0.0};
  target.duration_s = 6.0;
  target.pick_cadence = true;
  const std::optional<GroundPose> goal = resolveWalkTarget(target, options);
  CommandModelOptions c = o.command_model;
  c.on_make = [](const std::string& path) {
    std::printf("Making the model of TOWR's walk's step (once; %s) ...\n", path.c_str());
    std::fflush(stdout);
  };
  WalkModels models(robot, c);
  models.of(firstStepOfWalk(options, goal), options.ground);
  std::vector<double> seconds;
  PlannedWalk walk;
  for (int r = 0; r < o.walk_repeats; ++r) {
    walk = planRobotWalk(robot, models, options, {}, goal);
    seconds.push_back(walk.plan.seconds);
  }
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2], distance = walk.geometry.distance;
  const double per_metre = distance > 1e-6 ? median / distance : 0.0;
  std::printf("TOWR's walk (0.6 m in 6 s), %d windows, %d plans: %.2f s for %.3f m = %.2f s per metre walked, %.0f mm from the goal "
              "(TOWR: %.2f s/m)\n", options.windows, walk.goal->plans, median, distance, per_metre, 1e3 * walk.goal->error.position_m,
              kTowrSecondsPerMetre);
  return {{"plan_seconds_median", median}, {"distance_m", distance}, {"seconds_per_metre", per_metre}, {"plans", walk.goal->plans},
          {"goal_error_m", walk.goal->error.position_m}, {"model", walk.metrics.value("model", "")}, {"windows", options.windows},
          {"window_ticks", options.ticks_per_window},
          {"at_faster_cadence", timeTowrCadenceWalk(robot, models, o)}};
}

// The walk in o.trajectory simulated in both engines, printed and as JSON rows (the Physics
// issue's target: Bullet at 20 x real time or more); nothing when the walk is missing.
nlohmann::json timeWalkPhysics(const LoadedRobot& robot, const BenchOptions& o) {
  nlohmann::json simulation = nlohmann::json::array();
  if (!o.trajectory.empty() && std::ifstream(o.trajectory).good()) {
    const Trajectory trajectory = readTrajectoryCsv(o.trajectory);
    std::printf("\nSimulating %s (%zu ticks), %d runs per engine, stance tracking:\n", o.trajectory.c_str(), trajectory.ticks.size(),
                o.simulate_repeats);
    std::printf("%-10s %22s %22s %16s   %s\n", "engine", "x real time (median)", "x real time (lowest)", "us per step", "target");
    for (PhysicsEngineKind engine : {PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco}) {
      const SimulationSpeed speed = timeSimulation(robot, trajectory, engine, o.simulate_repeats);
      const char* target = engine == PhysicsEngineKind::Bullet ? ">= 20 x" : "";
      std::printf("%-10s %22.1f %22.1f %16.1f   %s\n", speed.engine.c_str(), speed.real_time_factor_median, speed.real_time_factor_min,
                  speed.step_us_median, target);
      simulation.push_back({{"engine", speed.engine}, {"real_time_factor_median", speed.real_time_factor_median},
                            {"real_time_factor_min", speed.real_time_factor_min}, {"step_us_median", speed.step_us_median},
                            {"target", target}});
    }
  } else if (!o.trajectory.empty()) {
    std::printf("\nNo walk at %s: run `latentwalk walk` to time the physics too.\n", o.trajectory.c_str());
  }
  return simulation;
}

// The push trials' real time factors, printed on one line and as JSON.
nlohmann::json reportPushRealTime(const std::vector<std::pair<std::string, double>>& factors) {
  std::printf("\nPush trials (settle, push and 3 s after, with the controller), x real time:");
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, factor] : factors) {
    std::printf("  %s %.1f", name.c_str(), factor);
    j[name] = factor;
  }
  std::printf("   (target >= 10 x)\n");
  return j;
}

void runBench(const BenchOptions& o) {
  LoadedRobot robot = loadRobot(o.robot);
  const RobotModel& model = robot.model;
  SelfCollisionChecker collisions(model, robot.config.self_collision_excluded_pairs);
  SamplingContext ctx{model, robot.config, collisions};
  std::vector<Snapshot> snapshots;
  Rng rng(7);
  for (int draw = 0; snapshots.size() < 256; ++draw) {
    if (draw == 256 * 2000) throw std::runtime_error("256 valid poses not found in 512,000 draws (run `latentwalk generate` for the reasons)");
    if (auto s = drawSnapshot(ctx, rng.index(kStances), rng)) snapshots.push_back(*s);
  }
  const auto pick = [&](int i) -> const Snapshot& { return snapshots[std::size_t(i) % snapshots.size()]; };

  // The LP of a snapshot, as the dataset labels it (the FK is part of the timed work).
  const auto problemOf = [&](const Snapshot& s) {
    StabilityProblem p;
    forwardKinematics(model, s.q, p.feet_in_base, &p.jacobians_in_base);
    p.contact = s.contact;
    p.com_in_base = s.com_in_base;
    p.gravity_force_in_base = s.gravity_force_in_base;
    p.ground_normal_in_base = -s.gravity_force_in_base.normalized();
    p.friction_coefficient = robot.config.friction_coefficient;
    p.torque_limit_nm = torqueLimits(robot.config);
    return p;
  };
  std::vector<Timing> timings;
  timings.push_back(timeIt("FK + Jacobians, 4 legs", o.repeats, 1000, [&](int i) {
    FootPositions feet;
    LegJacobians jac;
    forwardKinematics(model, pick(i).q, feet, &jac);
    g_sink = g_sink + feet(0, 0) + jac[3](2, 2);
  }, "<= 2 us"));
  timings.push_back(timeIt("IK, 4 legs", o.repeats, 1000, [&](int i) {
    auto q = inverseKinematics(model, pick(i).feet_in_base);
    g_sink = g_sink + (*q)[0];
  }, ""));
  timings.push_back(timeIt("whole-body CoM", o.repeats, 1000, [&](int i) { g_sink = g_sink + centerOfMass(model, pick(i).q).x(); }, ""));
  timings.push_back(timeIt("min-norm contact forces + torques", o.repeats, 1000, [&](int i) {
    const Snapshot& s = pick(i);
    LegJacobians jac;
    FootPositions feet;
    forwardKinematics(model, s.q, feet, &jac);
    ContactForces f = minimumNormContactForces(feet, s.contact, s.com_in_base, s.gravity_force_in_base);
    g_sink = g_sink + staticJointTorques(jac, f)[0];
  }, ""));
  timings.push_back(timeIt("stability LP (Clp)", o.repeats, 50, [&](int i) {
    g_sink = g_sink + isStaticallyStable(problemOf(pick(i)));
  }, "<= 50 us"));
  {
    // The same check on the configurations that need the solver (the min-norm forces break a
    // constraint): mostly the unstable ones.
    std::vector<StabilityProblem> hard;
    for (const Snapshot& s : snapshots) hard.push_back(problemOf(s));
    hard = solverCases(hard);
    if (!hard.empty())
      timings.push_back(timeIt("stability LP, Clp-solved cases (" + std::to_string(hard.size()) + "/256)", o.repeats, 50,
                               [&](int i) { g_sink = g_sink + isStaticallyStable(hard[std::size_t(i) % hard.size()]); }, ""));
  }
  timings.push_back(timeIt("self-collision (Bullet)", o.repeats, 50, [&](int i) {
    BodyPoses poses;
    bodyPoses(model, pick(i).q, poses);
    g_sink = g_sink + collisions.inCollision(poses);
  }, ""));
  timings.push_back(timeIt("one dataset sample (with rejections)", std::max(20, o.repeats / 4), 20, [&](int i) {
    Rng r(std::uint64_t(i) + 99);
    const int stance = r.index(kStances);
    for (int draw = 0; draw < 2000; ++draw)  // bounded as in generate: a robot config that rejects everything must not hang
      if (auto s = drawSnapshot(ctx, stance, r)) {
        g_sink = g_sink + s->q[0];
        return;
      }
    throw std::runtime_error("stance " + std::to_string(stance) + ": no valid pose in 2000 draws (run `latentwalk generate` for the reasons)");
  }, "88,000 in <= 60 s on 2 threads"));

  // The paper's timing claim (IV-C): the learned predictor against the analytical check.
  const TrainedModel trained = loadModel(o.model, robot.config);
  for (Timing& t : predictorTimings(trained, snapshots, o.repeats)) timings.push_back(std::move(t));
  const double lp_us = timings[4].median_us, predictor_us = timings[timings.size() - 3].median_us;
  const double batch_us = timings.back().median_us;
  std::vector<std::pair<std::string, double>> push_real_time;
  for (Timing& t : closedLoopTimings(robot, trained, *nominalSnapshot(ctx), std::max(20, o.repeats / 4), push_real_time))
    timings.push_back(std::move(t));

  const nlohmann::json out = reportTimings(timings);
  std::printf("\nStability check, one configuration: predictor %.2f us vs LP %.2f us, ratio %.1fx "
              "(paper: 0.72 ms network on a laptop GPU vs 6.56 ms feasible region, 9.1x)\n",
              predictor_us, lp_us, lp_us / predictor_us);
  std::printf("Batch of 1000: %.0f us (%.2f us per configuration)\n", batch_us, batch_us / 1000);
  const nlohmann::json push_json = reportPushRealTime(push_real_time);
  const nlohmann::json simulation = timeWalkPhysics(robot, o);
  const nlohmann::json walk_planning = timeWalkPlanning(robot, trained, o);
  const nlohmann::json towr_walk = timeTowrWalk(robot, o);
  if (!o.json.empty()) {
    nlohmann::json j{{"predictor_us", predictor_us}, {"predictor_batch1000_us", batch_us}, {"lp_us", lp_us},
                     {"ratio", lp_us / predictor_us}, {"benchmarks", out}, {"simulation", simulation},
                     {"push_real_time_factor", push_json}, {"walk_planning", walk_planning}, {"towr_walk", towr_walk}};
    writeFileAtomically(o.json, [&](std::ostream& s) { s << j.dump(2) << '\n'; }, false);
  }
}

}  // namespace

void addBenchCommand(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure the speed of kinematics, statics, the stability LP, sampling and the physics");
  cmd->add_option("--repeats", options->repeats, "Timed batches per benchmark")->capture_default_str()->check(CLI::Range(5, 100000));
  cmd->add_option("--json", options->json,
                  "Also write the figures as JSON (predictor_us, predictor_batch1000_us, lp_us, ratio, simulation)");
  cmd->add_option("--trajectory", options->trajectory,
                  "Walk to simulate in Bullet and MuJoCo for the physics speed (skipped when the file is missing; '' skips it)")
      ->capture_default_str();
  cmd->add_option("--simulate-repeats", options->simulate_repeats, "Simulations per engine")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--walk-repeats", options->walk_repeats, "Plans of the default walk timed (seconds per metre walked; 0 skips them)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  cmd->add_option("--walk-iterations", options->walk_iterations,
                  "Iterations per window of the timed walk plans (0: each walk's own: 200, TOWR's walk at 1.5 s a window 100)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_flag("--towr-walk", options->towr_walk,
               "Also plan TOWR's walk, 0.6 m in 6 s (`walk --goal 0.6 0 0 --duration 6`), and straight at 1.5 s a window with the 0.40 m "
               "step's model and warm starts, --walk-repeats times each, with the models of their steps from --model-cache (made first "
               "when absent, about 26 s each)");
  options->command_model.addFlags(*cmd);
  options->robot.addFlags(*cmd);
  options->model.addFlags(*cmd);
  cmd->callback([options] { runBench(*options); });
}

}  // namespace lw::app
