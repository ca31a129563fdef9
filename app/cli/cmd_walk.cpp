// `latentwalk walk`: a walk planned as whole latent trajectories, window after window
// (paper III-D, IV-D), judged by its decoded geometry; trajectory.csv and metrics.json.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "commands.h"
#include "model_setup.h"
#include "progress_bar.h"
#include "robot_setup.h"
#include "sampling.h"
#include "trajectory_io.h"
#include "walk_evaluation.h"
#include "walk_planner.h"

namespace lw::app {
namespace {

struct WalkCliOptions {
  RobotOptions robot;
  ModelOptions model;
  std::string out = "out/walk";
  WalkOptions walk;
  std::string optimiser = "normalised";
  bool plain = false;
};

void runWalk(WalkCliOptions& o) {
  LoadedRobot robot = loadRobot(o.robot);
  const TrainedModel model = loadModel(o.model, robot.config);
  o.walk.optimiser = o.optimiser == "plain" ? WalkOptions::Optimiser::PlainGd : WalkOptions::Optimiser::NormalisedDecaying;
  if (o.plain) o.walk.ground_weight = o.walk.slip_weight = o.walk.clearance_weight = o.walk.footprint_weight = o.walk.sway_weight = 0;
  o.walk.step_length = robot.config.step_length;
  if (o.walk.clearance < 0)
    o.walk.clearance = 0.5 * *std::max_element(robot.config.swing_heights.begin(), robot.config.swing_heights.end());
  o.walk.nominal_foot_x = robot.config.nominal_foot_x;
  ensureDirectory(o.out);
  SelfCollisionChecker collisions(robot.model, robot.config.self_collision_excluded_pairs);
  SamplingContext ctx{robot.model, robot.config, collisions};
  const auto nominal = stanceSnapshot(ctx, 0);
  if (!nominal) throw std::runtime_error("the standing pose of stance 0 is not reachable with this robot config");
  std::printf("Planning %d windows of %d ticks (%d iterations each) with %s\n", o.walk.windows, o.walk.ticks_per_window,
              o.walk.iterations, o.model.resolved(robot.config).c_str());
  std::fflush(stdout);
  ProgressBar bar("walk", long(o.walk.windows) * o.walk.iterations, "iterations");
  const WalkPlan plan = planWalk(model, robot.model, features(*nominal), o.walk,
                                 [&](int window, int it) { bar.update(long(window) * o.walk.iterations + it); });
  bar.finish();
  std::vector<FeatureVector> states;
  for (const auto& t : plan.ticks) states.push_back(t.x);
  const WalkGeometry g = judgeWalk(robot.model, robot.config, states, o.walk.tick_hz);

  const Trajectory traj = walkTrajectory(robot.model, robot.config, plan, g, o.walk.tick_hz);
  writeTrajectoryCsv(o.out + "/trajectory.csv", traj);
  nlohmann::json m;
  m["stances_visited"] = g.stances_visited;
  m["stances_in_order"] = g.stances_in_order;
  m["stable_fraction_lp"] = g.stable_fraction_lp;
  m["max_joint_velocity"] = g.max_joint_velocity;
  m["max_joint_acceleration"] = g.max_joint_acceleration;
  m["distance_m"] = g.distance;
  m["slip_median_m"] = g.slip_median;
  m["slip_p95_m"] = g.slip_p95;
  m["slip_max_m"] = g.slip_max;
  m["swing_clearance_m"] = g.swing_clearance;
  m["step_lengths_m"] = g.step_lengths;
  m["contact_spread_median_m"] = [&] {
    std::vector<double> v = g.contact_spread;
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  }();
  m["plan_seconds"] = plan.seconds;
  m["iterations"] = plan.iterations_per_window;
  m["loss_per_window"] = plan.loss_per_window;
  m["loss_terms"] = nlohmann::json::parse(lossTermsJson(plan));
  m["windows"] = o.walk.windows;
  m["ticks"] = plan.ticks.size();
  m["model"] = o.model.resolved(robot.config);
  m["robot"] = robot.config.name;
  writeFileAtomically(o.out + "/metrics.json", [&](std::ostream& s) { s << m.dump(2) << '\n'; }, false);
  std::printf("Stances visited (decoded geometry): ");
  for (int s : g.stances_visited) std::printf("%d ", s);
  std::printf("%s\n", g.stances_in_order ? "(in order)" : "(NOT in order)");
  std::printf("  walked %.3f m; stable by LP %.1f %% of ticks; max joint velocity %.2f rad/s; slip median %.1f mm (95 %% %.1f, max %.1f)\n",
              g.distance, 100 * g.stable_fraction_lp, g.max_joint_velocity, 1e3 * g.slip_median, 1e3 * g.slip_p95, 1e3 * g.slip_max);
  std::printf("  planned in %.2f s; wrote %s/trajectory.csv and metrics.json\n", plan.seconds, o.out.c_str());
}

}  // namespace

void addWalkCommand(CLI::App& app) {
  auto o = std::make_shared<WalkCliOptions>();
  CLI::App* cmd = app.add_subcommand("walk", "Plan a walk as a whole trajectory in latent space (Eqs. 5-9)");
  o->model.addFlags(*cmd);
  cmd->add_option("--windows", o->walk.windows, "Windows of 400 ticks (two steps each)")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--iterations", o->walk.iterations, "Optimiser iterations per window")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--optimiser", o->optimiser, "normalised (decaying step) or plain (gradient descent)")
      ->capture_default_str()->check(CLI::IsMember({"normalised", "plain"}));
  cmd->add_option("--step", o->walk.step, "Step size (normalised: the first step per tick)")->capture_default_str()->check(CLI::Range(1e-9, 10.0));
  cmd->add_option("--momentum", o->walk.momentum, "Heavy-ball momentum of the normalised optimiser (0 = none)")->capture_default_str()->check(CLI::Range(0.0, 0.99));
  // Loss-term weights: non-negative, 0 switches a term off.
  auto addWeight = [cmd](const char* flag, double& weight, const char* help) {
    cmd->add_option(flag, weight, help)->capture_default_str()->check(CLI::Range(0.0, 1e9));
  };
  addWeight("--velocity-weight", o->walk.velocity_weight, "Weight on per-tick joint differences");
  addWeight("--acceleration-weight", o->walk.acceleration_weight, "Weight on per-tick second differences");
  addWeight("--stability-weight", o->walk.stability_weight, "lambda0, stability BCE");
  addWeight("--stance-weight", o->walk.stance_weight, "lambda1, stance BCE");
  addWeight("--ground-weight", o->walk.ground_weight, "Contact feet on one plane");
  addWeight("--slip-weight", o->walk.slip_weight, "Anchored slip of the contact feet");
  addWeight("--clearance-weight", o->walk.clearance_weight, "Swing-foot clearance");
  cmd->add_option("--slip-from-touchdown", o->walk.slip_from_touchdown, "Anchor the slip term where the later foot of each pair landed")->capture_default_str();
  addWeight("--sway-weight", o->walk.sway_weight, "Weight on the base's acceleration over the ground");
  addWeight("--footprint-weight", o->walk.footprint_weight, "Feet where each stance puts them relative to their centroid");
  o->walk.clearance = -1;  // from the robot config unless given
  cmd->add_option("--clearance", o->walk.clearance, "Swing-foot clearance target, m (default: half the robot config's highest swing height; ANYmal C 0.06)")
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--hold", o->walk.hold_fraction, "Fraction of each transition that holds the stance")->capture_default_str()->check(CLI::Range(0.0, 0.95));
  cmd->add_option("--end-hold", o->walk.end_hold_fraction, "Fraction of the last transition that holds the final stance")->capture_default_str()->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--threads", o->walk.threads, "Worker threads")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_flag("--plain", o->plain, "Only the paper's terms (no ground, slip, clearance, footprint or sway terms)");
  o->robot.addFlags(*cmd);
  std::string terms = "\nLoss terms of a window (summed; each --<term>-weight, 0 switches a term off; metrics.json\n"
                      "loss_terms has each term's value per window):\n";
  for (const WalkTerm& term : walkTerms(WalkOptions{})) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-13s %-9g %s\n", term.name.c_str(), term.weight, term.description.c_str());
    terms += line;
  }
  cmd->footer(terms);
  cmd->callback([o] { runWalk(*o); });
}

}  // namespace lw::app
