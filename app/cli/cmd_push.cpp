// `latentwalk push`: the push-recovery experiment (the Closed loop issue): pushes on the base of
// a standing robot in Bullet and MuJoCo, caught by the feedback controllers on the observed
// state; `latentwalk merge`: shards of it joined into one result set. Wiring of
// planner/closed_loop; the outputs are written by push_report.h.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <chrono>
#include <fstream>
#include <set>
#include <sstream>

#include "atomic_file.h"
#include "commands.h"
#include "dataset.h"
#include "interrupt.h"
#include "model_setup.h"
#include "progress_bar.h"
#include "push_figures.h"
#include "push_recovery.h"
#include "push_report.h"
#include "settings_io.h"
#include "robot_setup.h"
#include "simulation_io.h"
#include "simulation_setup.h"

namespace lw::app {
namespace {

struct PushCliOptions {
  RobotOptions robot;
  ModelOptions model;
  std::string data = "out/dataset.lwds";
  std::string out = "out/push";
  int starts = 3;
  int directions = 8;
  std::vector<double> impulses{0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0};  // up to a push every controller fails
  std::string methods = [] {
    std::string joined;
    for (const std::string& m : defaultPushMethods()) joined += (joined.empty() ? "" : ",") + m;
    return joined;
  }();
  std::string engine = "both";
  int threads = 2;
  std::uint64_t seed = 1;
  int save_sims = 0;
  std::string shard;
  std::vector<double> sensor_noise;
  std::optional<std::uint64_t> randomize;
  double latency_ms = 0;
  std::optional<double> step_shift_s, step_duration_s;  // over the robot's posture tracking gains
  PushOptions push;
};

// What --randomize drew: one robot per start pose and direction (the same for every method,
// engine and impulse), from the whole sweep so that every shard records the same.
nlohmann::json randomizeJson(const std::vector<PushTrial>& all, std::uint64_t seed, const RobotConfig& config) {
  nlohmann::json draws = nlohmann::json::array();
  std::set<std::pair<int, int>> seen;
  double friction_lo = 1e9, friction_hi = -1e9, mass_lo = 1e9, mass_hi = -1e9, motor_lo = 1e9, motor_hi = -1e9;
  for (const PushTrial& t : all) {
    if (!seen.insert({t.start, t.direction}).second) continue;
    const ModelMismatch m = drawModelMismatch(mismatchSeed(seed, t));
    friction_lo = std::min(friction_lo, m.friction_coefficient), friction_hi = std::max(friction_hi, m.friction_coefficient);
    for (double s : m.mass_scale) mass_lo = std::min(mass_lo, s), mass_hi = std::max(mass_hi, s);
    motor_lo = std::min(motor_lo, m.motor_strength.minCoeff()), motor_hi = std::max(motor_hi, m.motor_strength.maxCoeff());
    nlohmann::json d = modelMismatchJson(m, config);
    d["start"] = t.start;
    d["direction"] = t.direction;
    draws.push_back(d);
  }
  return {{"seed", seed}, {"draws", draws.size()}, {"friction_range", {friction_lo, friction_hi}}, {"mass_scale_range", {mass_lo, mass_hi}},
          {"motor_strength_range", {motor_lo, motor_hi}}, {"per_draw", draws}};
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ','))
    if (!item.empty()) items.push_back(item);
  return items;
}

// "K/N" with 1 <= K <= N.
std::pair<int, int> parseShard(const std::string& text) {
  int k = 0, n = 0;
  char slash = 0, extra = 0;
  std::istringstream s(text);
  if (!(s >> k >> slash >> n) || slash != '/' || (s >> extra) || n < 1 || k < 1 || k > n)
    throw CLI::ValidationError("--shard", "'" + text + "' is not K/N with 1 <= K <= N");
  return {k, n};
}

// A few runs kept whole, spread over the sweep, run again with their records (sims/trial_N/).
void saveSampleSims(const PushCliOptions& o, const ControllerContext& context, const std::vector<Snapshot>& starts,
                    const std::vector<PushTrial>& trials) {
  if (o.save_sims <= 0 || trials.empty()) return;
  PushOptions record = o.push;
  record.record = true;
  const int k = std::min<int>(o.save_sims, int(trials.size()));
  for (int i = 0; i < k; ++i) {
    // Evenly from the first trial to the last: every engine, method and impulse has its turn.
    const PushTrial& t = trials[k == 1 ? 0 : std::size_t((long(i) * long(trials.size() - 1)) / (k - 1))];
    const PushTrialResult r = runPushTrial(context, starts[std::size_t(t.start)], t, record);
    const std::string dir = o.out + "/sims/trial_" + std::to_string(t.trial);
    ensureDirectory(dir);
    SimulationResult sim;
    sim.engine = engineName(t.engine);
    sim.rows = r.rows;
    writeFileAtomically(dir + "/sim.csv", [&](std::ostream& s) { s << simulationCsv(sim); }, false);
    const nlohmann::json j = {{"trial", t.trial}, {"method", t.method}, {"engine", sim.engine}, {"impulse_mps", t.impulse_mps},
                              {"direction_rad", t.direction_rad}, {"start", t.start}, {"fell", r.fell}, {"stable", r.stable},
                              {"steps", r.steps}, {"slip_max_m", r.slip_max_m}, {"max_joint_velocity_rad_s", r.max_joint_velocity_rad_s},
                              {"robot", context.config.name}};
    writeFileAtomically(dir + "/sim.json", [&](std::ostream& s) { s << j.dump(2) << '\n'; }, false);
  }
}

void runPush(PushCliOptions& o) {
  const LoadedRobot robot = loadRobot(o.robot);
  std::vector<std::string> methods = splitList(o.methods);
  if (methods.empty()) throw CLI::ValidationError("--methods", "names no controller");
  bool needs_model = false, needs_data = o.starts > 1;
  for (const std::string& m : methods) {
    const FeedbackControllerEntry* entry = findFeedbackController(m);
    if (!entry) {
      std::string known;
      for (const auto& e : feedbackControllers()) known += (known.empty() ? "" : ", ") + e.name;
      throw CLI::ValidationError("--methods", "unknown method '" + m + "' (known: " + known + ")");
    }
    needs_model = needs_model || entry->needs_model;
    needs_data = needs_data || entry->needs_dataset;
  }
  std::vector<PhysicsEngineKind> engines;
  if (o.engine == "both") engines = {PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco};
  else engines = {*engineFromName(o.engine)};
  for (double impulse : o.impulses)
    if (!(impulse >= 0)) throw CLI::ValidationError("--impulses", "an impulse must be >= 0 m/s");
  if (!o.sensor_noise.empty()) {
    if (o.sensor_noise.size() != 5) throw CLI::ValidationError("--sensor-noise", "takes five deviations: q rad, feet m, tau N m, lambda N, gravity N");
    for (double v : o.sensor_noise)
      if (!(v >= 0)) throw CLI::ValidationError("--sensor-noise", "deviations must be >= 0");
    o.push.noise = {o.sensor_noise[0], o.sensor_noise[1], o.sensor_noise[2], o.sensor_noise[3], o.sensor_noise[4]};
  }
  try {
    validatePushOptions(o.push);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("push", e.what());
  }
  o.push.gains = postureTrackingGainsFor(robot.config);
  if (o.step_shift_s) o.push.gains->step_shift_s = *o.step_shift_s;
  if (o.step_duration_s) o.push.gains->step_duration_s = *o.step_duration_s;
  o.push.randomize_seed = o.randomize;
  o.push.latency_s = 1e-3 * o.latency_ms;
  std::pair<int, int> shard{1, 1};
  if (!o.shard.empty()) shard = parseShard(o.shard);

  TrainedModel trained;
  if (needs_model || o.push.calibration_every_ticks > 0) trained = loadModel(o.model, robot.config);
  Dataset data;
  if (needs_data) {
    if (!std::filesystem::exists(o.data))
      throw std::runtime_error("'" + o.data + "' is missing (starts beyond the nominal stance and nearest_stable need it): run `latentwalk generate`");
    data = loadDatasetFor(o.data, robot.config);
  }
  const std::vector<Snapshot> starts = pushStartPoses(robot.model, robot.config, needs_data ? &data : nullptr, o.starts, o.seed);
  const std::vector<PushTrial> all = pushTrials(int(starts.size()), o.directions, o.impulses, methods, engines);
  std::vector<PushTrial> trials;
  for (const PushTrial& t : all)
    if (t.trial % shard.second == shard.first - 1) trials.push_back(t);
  const ControllerContext context{robot.model, robot.config, &trained, needs_data ? &data : nullptr};

  std::printf("Pushing %s: %zu start poses x %d directions x %zu impulses x %zu methods x %zu engines = %zu trials", robot.config.display_name.c_str(),
              starts.size(), o.directions, o.impulses.size(), methods.size(), engines.size(), all.size());
  if (shard.second > 1) std::printf(", shard %d/%d runs %zu", shard.first, shard.second, trials.size());
  std::printf("\n  push %.3g s at the base CoM, then %.3g s; control %.4g Hz, physics %.4g Hz\n", o.push.duration_s, o.push.after_s,
              o.push.control_hz, 1 / o.push.dt_s);
  std::fflush(stdout);
  ProgressBar bar("push", long(trials.size()), "trials");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<PushTrialResult> results =
      runPushTrials(context, starts, trials, o.push, o.threads, [&](int done, int) { bar.update(done); }, &interruptRequested());
  if (results.size() != trials.size()) throw std::runtime_error("interrupted: nothing written");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish();

  saveSampleSims(o, context, starts, trials);
  nlohmann::json run = {{"starts", starts.size()}, {"directions", o.directions}, {"impulses_mps", o.impulses}, {"duration_s", o.push.duration_s},
                        {"after_s", o.push.after_s}, {"control_hz", o.push.control_hz}, {"dt_s", o.push.dt_s}, {"seed", o.seed},
                        {"shard", std::to_string(shard.first) + "/" + std::to_string(shard.second)},
                        {"sensor_noise", o.sensor_noise}, {"latency_ms", o.latency_ms},
                        {"randomize", o.randomize ? randomizeJson(all, *o.randomize, robot.config) : nlohmann::json(nullptr)}, {"seconds", seconds}};
  addSettingsJson(run, feedbackSettings(), o.push.feedback);  // am_steps_per_tick, am_step, stop_probability, ...
  writePushOutputs(results, robot.config, run, o.out);
  const nlohmann::json j = pushResults(results, robot.config, run);
  std::printf("%s", pushMarkdown(j).c_str());
  std::printf("%zu trials in %.1f s (%.2f s per trial per thread); wrote %s/results.json, trials.csv, push.md, fig8_push_recovery.png\n",
              results.size(), seconds, seconds * o.threads / std::max<std::size_t>(1, results.size()), o.out.c_str());
}

struct MergeCliOptions {
  RobotOptions robot;
  std::vector<std::string> dirs;
  std::string out = "out/push";
};

void runMerge(const MergeCliOptions& o) {
  const LoadedRobot robot = loadRobot(o.robot);
  std::vector<PushTrialResult> all;
  std::set<int> seen;
  nlohmann::json run;
  for (const std::string& dir : o.dirs) {
    for (PushTrialResult& r : readPushTrials(dir + "/trials.csv")) {
      if (!seen.insert(r.trial.trial).second) throw std::runtime_error(dir + ": trial " + std::to_string(r.trial.trial) + " is in two shards");
      all.push_back(std::move(r));
    }
    std::ifstream results(dir + "/results.json");
    if (results && run.is_null()) {
      const nlohmann::json shard = nlohmann::json::parse(results, nullptr, false);  // a broken one is only the run's record
      if (shard.is_object()) run = shard.value("run", nlohmann::json());
    }
  }
  if (run.is_object()) run["shard"] = "merged from " + std::to_string(o.dirs.size());
  writePushOutputs(all, robot.config, run, o.out);
  std::printf("%s", pushMarkdown(pushResults(all, robot.config, run)).c_str());
  std::printf("merged %zu trials from %zu directories into %s\n", all.size(), o.dirs.size(), o.out.c_str());
}

}  // namespace

void addPushCommand(CLI::App& app) {
  auto o = std::make_shared<PushCliOptions>();
  CLI::App* cmd = app.add_subcommand("push", "Push recovery in physics: feedback controllers on the observed state against pushes on the base");
  std::string methods_help = "Comma-separated controllers:";
  for (const auto& e : feedbackControllers()) methods_help += " " + e.name + " (" + e.description + ");";
  cmd->add_option("--methods", o->methods, methods_help)->capture_default_str();
  cmd->add_option("--engine", o->engine, "bullet, mujoco or both")->capture_default_str()->check(CLI::IsMember({"bullet", "mujoco", "both"}));
  cmd->add_option("--starts", o->starts, "Start poses: the nominal stance, then stable four-foot test poses of --data")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--directions", o->directions, "Push directions, evenly spaced from the robot's front")->capture_default_str()->check(CLI::Range(1, 360));
  cmd->add_option("--impulses", o->impulses, "Push sizes: force x duration / robot mass, m/s")->capture_default_str()->delimiter(',');
  cmd->add_option("--duration", o->push.duration_s, "Push duration, s")->capture_default_str();
  cmd->add_option("--after", o->push.after_s, "Physics after the push, s")->capture_default_str()->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--control-hz", o->push.control_hz, "Controller rate, Hz (at most the physics rate)")->capture_default_str();
  cmd->add_option("--dt", o->push.dt_s, "Physics step, s")->capture_default_str()->check(CLI::Range(1e-5, 0.01));
  addSettingFlags(*cmd, feedbackSettings(), o->push.feedback);
  cmd->add_option("--step-shift", o->step_shift_s,
                  "A step first moves the CoM over the other feet for this long, s (default " + std::to_string(PostureTrackingGains{}.step_shift_s) + ")")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--step-duration", o->step_duration_s, "A step's swing, s (default " + std::to_string(PostureTrackingGains{}.step_duration_s) + ")")
      ->check(CLI::Range(0.05, 2.0));
  cmd->add_option("--sensor-noise", o->sensor_noise, "Observation noise, five deviations: q rad, feet m, tau N m, lambda N, gravity N")
      ->delimiter(',')->expected(5);
  cmd->add_option("--randomize", o->randomize,
                  "Model mismatch from this seed, one robot per start and direction: masses +-15 %, CoMs +-1 cm, friction in [0.4, 1], motors +-10 % (controllers keep the nominal robot)");
  cmd->add_option("--latency-ms", o->latency_ms, "The controller observes the state this late, ms")->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--data", o->data, "Dataset (start poses, nearest_stable)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the start poses' draw and the noise")->capture_default_str();
  cmd->add_option("--threads", o->threads, "Worker threads")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_option("--save-sims", o->save_sims, "Keep sims/trial_<n>/sim.csv and sim.json for this many trials spread over the sweep")
      ->capture_default_str()->check(CLI::Range(0, 10000));
  cmd->add_option("--shard", o->shard, "Run every N-th trial from the K-th (K/N); join shards with `latentwalk merge`");
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  o->robot.addFlags(*cmd);
  o->model.addFlags(*cmd);
  cmd->callback([o] {
    o->push.noise_seed = o->seed;
    runPush(*o);
  });

  auto m = std::make_shared<MergeCliOptions>();
  CLI::App* merge = app.add_subcommand("merge", "Join the output directories of `push --shard` runs into one result set");
  merge->add_option("dirs", m->dirs, "Shard output directories")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", m->out, "Output directory")->capture_default_str();
  m->robot.addFlags(*merge);
  merge->callback([m] { runMerge(*m); });
}

}  // namespace lw::app
