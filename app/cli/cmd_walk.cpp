// `latentwalk walk`: a walk planned as whole latent trajectories, window after window
// (paper III-D, IV-D), judged by its decoded geometry; trajectory.csv and metrics.json.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "command_model.h"
#include "commands.h"
#include "interrupt.h"
#include "model_setup.h"
#include "progress_bar.h"
#include "robot_setup.h"
#include "trajectory_io.h"
#include "walk_setup.h"

namespace lw::app {
namespace {

struct WalkCliOptions {
  RobotOptions robot;
  ModelOptions model;
  std::string out = "out/walk";
  WalkOptions walk;
  WalkFromConfig given;  // --clearance and --support-weight, else the robot config's
  std::string optimiser = "normalised";
  bool plain = false;
  std::vector<double> slope_deg;  // pitch [roll], degrees
  std::vector<double> goal, velocity;  // x y yaw (m, m, rad); vx vy wz (m/s, m/s, rad/s)
  double duration_s = 0;
  CommandModelOptions command_model;  // the cache of models made for a command
  GoalTolerance tolerance;  // --replans
  CLI::Option* windows_option = nullptr;
  CLI::Option* window_ticks_option = nullptr;
  CLI::Option* duration_option = nullptr;
};

// The goal of --goal / --velocity / --duration; sets the windows.
std::optional<GroundPose> walkGoal(WalkCliOptions& o) {
  WalkTarget target;
  if (o.goal.size() == 3) target.goal = GroundPose{o.goal[0], o.goal[1], o.goal[2]};
  if (o.velocity.size() == 3) target.velocity = GroundPose{o.velocity[0], o.velocity[1], o.velocity[2]};
  if (o.duration_option->count() > 0) target.duration_s = o.duration_s;
  target.pick_cadence = o.window_ticks_option->count() == 0;
  if (o.windows_option->count() > 0 && (target.duration_s || target.goal || target.velocity))
    throw std::invalid_argument("--windows and a --duration or --goal: a goal's windows come from its --duration (or its steps)");
  if ((target.goal || target.velocity) && o.given.step_length) throw std::invalid_argument("--step-length and a --goal or --velocity: the goal sets the step");
  return resolveWalkTarget(target, o.walk);
}

// Without --model, each step is planned with the model of that step (command_model.h): the
// shipped model where it knows it, else one made once and kept in --model-cache, with a line
// and progress bars while it is made.
CommandModelOptions commandModels(WalkCliOptions& o, std::unique_ptr<ProgressBar>& bar) {
  CommandModelOptions c = o.command_model;
  c.cancel = &interruptRequested();
  c.on_make = [&bar, samples = c.samples, epochs = c.epochs](const std::string& path) {
    bar.reset();
    std::printf("The shipped model knows the straight walk on level ground; making a model of this step: %d poses, %d epochs "
                "(once; kept as %s)\n", samples, epochs, path.c_str());
    std::fflush(stdout);
  };
  c.progress = [&bar, stage = std::string()](const char* now, long done, long total) mutable {
    if (stage != now || !bar) {
      if (bar) bar->finish();
      stage = now;
      bar = std::make_unique<ProgressBar>(stage, total, stage == "train" ? "batches" : "samples");
    }
    bar->update(done);
    if (done == total && stage == "train") bar->finish();
  };
  return c;
}

void runWalk(WalkCliOptions& o) {
  LoadedRobot robot = loadRobot(o.robot);
  o.walk.optimiser = o.optimiser == "plain" ? WalkOptions::Optimiser::PlainGd : WalkOptions::Optimiser::NormalisedDecaying;
  applyRobotToWalk(o.walk, robot.config, o.plain, o.given);
  o.walk.ground = groundFromDegrees(o.slope_deg);
  if (o.given.step_length && !std::isfinite(*o.given.step_length)) throw std::invalid_argument("--step-length: not a number");
  const std::optional<GroundPose> goal = walkGoal(o);
  checkWalkOptions(o.walk);  // before a model is made for the walk
  ensureDirectory(o.out);
  std::optional<TrainedModel> given;
  if (!o.model.path.empty()) given = loadModel(o.model, robot.config);
  std::unique_ptr<ProgressBar> making;
  WalkModels models = given ? WalkModels(*given, o.model.path) : WalkModels(robot, commandModels(o, making));
  const StepCommand first_step = firstStepOfWalk(o.walk, goal);
  models.of(first_step, o.walk.ground);  // made now when it is not at hand, before the walk's bar
  making.reset();
  char iterations[120];
  if (warmStartedWindow(o.walk, o.walk.windows - 1))
    std::snprintf(iterations, sizeof iterations, "%d iterations each, from the third %d from the window a gait cycle before",
                  o.walk.iterations, o.walk.warm_iterations);
  else
    std::snprintf(iterations, sizeof iterations, "%d iterations each", o.walk.iterations);
  char knots[48] = "";
  if (o.walk.knot_ticks > 1) std::snprintf(knots, sizeof knots, ", decoded every %d ticks", o.walk.knot_ticks);
  std::printf("Planning %d windows of %d ticks (%s%s) with %s\n", o.walk.windows, o.walk.ticks_per_window, iterations, knots,
              models.pathOf(first_step, o.walk.ground).c_str());
  const GoalTolerance& tolerance = o.tolerance;
  if (goal)
    std::printf("Goal: x %.3f m, y %.3f m, yaw %.3f rad in %.0f s (re-aimed up to %d time%s if it misses by over %.0f mm or %.2f rad)\n",
                goal->x, goal->y, goal->yaw, o.walk.windows * o.walk.ticks_per_window / o.walk.tick_hz, tolerance.replans,
                tolerance.replans == 1 ? "" : "s", 1e3 * tolerance.position_m, tolerance.yaw_rad);
  std::fflush(stdout);
  const int plans = goal ? 1 + tolerance.replans : 1;
  ProgressBar bar("walk", long(plans) * iterationsBefore(o.walk, o.walk.windows), "iterations");
  const PlannedWalk walk = planRobotWalk(robot, models, o.walk,
                                         [&](int window, int it) { bar.update(walkIterationsDone(o.walk, window, it)); }, goal, tolerance);
  bar.finish();
  const WalkPlan& plan = walk.plan;
  const WalkGeometry& g = walk.geometry;
  writeWalkFiles(walk, o.out);
  std::printf("Stances visited (decoded geometry): ");
  for (int s : g.stances_visited) std::printf("%d ", s);
  std::printf("%s\n", g.stances_in_order ? "(in order)" : "(NOT in order)");
  std::printf("  walked %.3f m; stable by LP %.1f %% of ticks; max joint velocity %.2f rad/s; slip median %.1f mm (95 %% %.1f, max %.1f)\n",
              g.distance, 100 * g.stable_fraction_lp, g.max_joint_velocity, 1e3 * g.slip_median, 1e3 * g.slip_p95, 1e3 * g.slip_max);
  if (walk.goal) {
    const GoalWalk& w = *walk.goal;
    std::printf("  reached x %.3f m, y %.3f m, yaw %.3f rad: %.1f mm and %.3f rad from the goal (step per cycle %.3f m, %.3f m, %.3f rad; %d plan%s)\n",
                w.reached.x, w.reached.y, w.reached.yaw, 1e3 * w.error.position_m, w.error.yaw_rad, w.command.forward_m,
                w.command.lateral_m, w.command.yaw_rad, w.plans, w.plans == 1 ? "" : "s");
    if (w.attempts.size() > 1)
      for (std::size_t i = 0; i < w.attempts.size(); ++i) {
        const GoalAttempt& a = w.attempts[i];
        std::printf("    plan %zu: step %.3f m, %.3f m, %.3f rad per cycle%s: %.1f mm and %.3f rad from the goal\n", i + 1, a.command.forward_m,
                    a.command.lateral_m, a.command.yaw_rad, a.model_step == a.command ? "" : " (the closest plan's model)", 1e3 * a.error.position_m,
                    a.error.yaw_rad);
      }
  }
  std::printf("  planned in %.2f s; wrote %s/trajectory.csv and metrics.json\n", plan.seconds, o.out.c_str());
}

}  // namespace

void addWalkCommand(CLI::App& app) {
  auto o = std::make_shared<WalkCliOptions>();
  CLI::App* cmd = app.add_subcommand("walk", "Plan a walk as a whole trajectory in latent space (Eqs. 5-9)");
  o->model.addFlags(*cmd);
  o->windows_option =
      cmd->add_option("--windows", o->walk.windows, "Windows of --window-ticks ticks (two steps each)")->capture_default_str()->check(CLI::Range(1, 100));
  o->window_ticks_option = cmd->add_option("--window-ticks", o->walk.ticks_per_window,
                                           "Ticks per window at 200 Hz (four stance transitions, two steps): the cadence (default 400; "
                                           "a --goal or --velocity with a --duration that needs more than the robot's step limit a gait cycle at 400, "
                                           "ANYmal's 0.2 m, walks at 300)")
      ->capture_default_str()
      ->check(CLI::Range(80, 2000));
  cmd->add_option("--goal", o->goal,
                  "Walk to X Y YAW (m forward, m left, rad to the left, in the start's frame); the planner picks the step per cycle "
                  "and, without --duration, the windows. Without --model, a model of that step is made (once, about 25 s) and kept "
                  "in --model-cache (docs/experiments.md \"Walking to a goal\")")
      ->expected(3);
  cmd->add_option("--velocity", o->velocity, "Walk at VX VY WZ (m/s, m/s, rad/s) for --duration seconds")->expected(3);
  cmd->add_option("--replans", o->tolerance.replans,
                  "With a goal: plans again, the step re-aimed by the shortfall (and, without --model, with a model of the re-aimed "
                  "step), up to N times while the plan misses by over 5 cm or 0.1 rad; a re-aim that comes out no closer is retried "
                  "with the closest plan's model, else the next correction is halved; metrics.json's attempts lists every plan")
      ->capture_default_str()->check(CLI::Range(0, 5));
  o->duration_option = cmd->add_option("--duration", o->duration_s, "Seconds of walking (rounded to whole windows: 2 s, 1.5 s for a long step), instead of --windows")->check(CLI::Range(1.0, 200.0));
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--iterations", o->walk.iterations, "Optimiser iterations per window")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--warm-iterations", o->walk.warm_iterations,
                  "Iterations of a window started from the solution a gait cycle (two windows) before it, from the third window on; "
                  "0 starts every window cold with --iterations")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  cmd->add_option("--knot-ticks", o->walk.knot_ticks,
                  "Decode the latent trajectory every N ticks (and at each window's last) and interpolate between: the networks run "
                  "on 1/N of the ticks; 1 decodes every tick; at most a quarter of --window-ticks")
      ->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--optimiser", o->optimiser, "normalised (decaying step) or plain (gradient descent)")
      ->capture_default_str()->check(CLI::IsMember({"normalised", "plain"}));
  cmd->add_option("--step", o->walk.step, "Step size (normalised: the first step per tick)")->capture_default_str()->check(CLI::Range(1e-9, 10.0));
  cmd->add_option("--momentum", o->walk.momentum, "Heavy-ball momentum of the normalised optimiser (0 = none)")->capture_default_str()->check(CLI::Range(0.0, 0.99));
  // Loss-term weights, one flag per term of walkTerms() (0 switches a term off); the support
  // term's default is the robot config's.
  for (const WalkTerm& term : walkTerms(WalkOptions{})) {
    const std::string flag = "--" + term.name + "-weight";
    const bool from_config = term.weight_option == &WalkOptions::support_weight;
    CLI::Option* option = from_config ? cmd->add_option(flag, o->given.support_weight)
                                      : cmd->add_option(flag, o->walk.*term.weight_option, "Weight of the " + term.name + " term: " + term.description);
    const std::string name = term.name;
    option->check(CLI::Validator(
        [name](const std::string& text) {
          char* end = nullptr;
          const double weight = std::strtod(text.c_str(), &end);
          if (text.empty() || *end != '\0') return "the " + name + " weight must be a number, not '" + text + "'";
          return walkWeightProblem(name, weight);
        },
        "WEIGHT"));
    if (from_config)
      option->description("Weight of the support term (default: the robot config's walk_support_weight; 3e4, Go1 0): " + term.description);
    else
      option->capture_default_str();
  }
  cmd->add_option("--slip-from-touchdown", o->walk.slip_from_touchdown, "Anchor the slip term where the later foot of each pair landed")->capture_default_str();
  cmd->add_option("--support-margin", o->walk.support_margin,
                  "How far inside the standing feet's triangle the support term wants the centre of mass, m")
      ->check(CLI::Range(0.0, 0.2))
      ->capture_default_str();
  cmd->add_option("--clearance", o->given.clearance, "Swing-foot clearance target, m (default: half the robot config's highest swing height; ANYmal C 0.06)")
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--hold", o->walk.hold_fraction, "Fraction of each transition that holds the stance")->capture_default_str()->check(CLI::Range(0.0, 0.95));
  cmd->add_option("--end-hold", o->walk.end_hold_fraction, "Fraction of the last transition that holds the final stance")->capture_default_str()->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--threads", o->walk.threads, "Worker threads")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_option("--step-length", o->given.step_length,
                  "Step of each foot per gait cycle, m (default: the robot config's step_length, ANYmal C 0.14); without --model, "
                  "another step is walked with a model of that step, made once and kept in --model-cache")
      ->check(CLI::Range(0.0, 0.6));
  cmd->add_option("--slope", o->slope_deg,
                  "Walk on a ground pitched PITCH degrees (positive: uphill ahead) and rolled ROLL (positive: rising to the left). "
                  "Without --model, a model of that slope is made (once, about 25 s) and kept in --model-cache (docs/experiments.md "
                  "\"One model per slope\")")
      ->expected(1, 2)
      ->check(CLI::Range(-30.0, 30.0));
  o->command_model.addFlags(*cmd);
  cmd->add_flag("--plain", o->plain, "Only the paper's terms (no ground, slip, clearance, footprint, sway or support terms)");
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
