// `latentwalk reproduce`: the paper's experiments over several training seeds in one command
// (the Research-grade evaluation issue): one dataset, N models (seeds 1..N), each evaluated
// (Table I with the reviewer baselines), walking and tracked in Bullet and MuJoCo; the stop-threshold
// sweep on seed 1; report.md (every table with mean, sd and per-seed values, the figures) and
// results_seeds.json. Wiring of the same functions the other commands run.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atomic_file.h"
#include "commands.h"
#include "disturbance_figures.h"
#include "disturbance_report.h"
#include "disturbance_rejection.h"
#include "interrupt.h"
#include "model_file.h"
#include "progress_bar.h"
#include "robot_setup.h"
#include "simulation_setup.h"
#include "walk_setup.h"

namespace lw::app {
namespace {

struct ReproduceOptions {
  RobotOptions robot;
  std::string out = "out/report";
  int seeds = 3;
  int samples = 88000;
  int episodes = 1000;
  int epochs = 25;
  int walk_windows = 3;
  int walk_iterations = WalkOptions{}.iterations;
  int threads = 2;
  bool tradeoff = true;
};

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct MeanSd {
  double mean = 0, sd = 0;
};
// Over the finite values (a seed whose figure is undefined, NaN, is left out).
MeanSd meanSd(const std::vector<double>& all) {
  std::vector<double> v;
  for (double x : all)
    if (std::isfinite(x)) v.push_back(x);
  MeanSd m;
  if (v.empty()) return {std::nan(""), std::nan("")};
  for (double x : v) m.mean += x / double(v.size());
  if (v.size() > 1) {
    double ss = 0;
    for (double x : v) ss += (x - m.mean) * (x - m.mean);
    m.sd = std::sqrt(ss / double(v.size() - 1));  // sample standard deviation
  }
  return m;
}

// A figure of results.json; null (no episode ended stable, say) is NaN.
double number(const nlohmann::json& j) { return j.is_null() ? std::nan("") : j.get<double>(); }

nlohmann::json summary(const std::vector<double>& v) {
  const MeanSd m = meanSd(v);
  return {{"mean", m.mean}, {"sd", m.sd}, {"per_seed", v}};
}

// "97.3 +- 1.2 (96.0, 98.1, ...)" in percent, or in the unit given; a figure a seed does not
// have (no episode ended stable, say) reads "n/a", and is left out of the mean and sd.
std::string cell(const std::vector<double>& v, double scale, const char* format = "%.1f") {
  const auto text = [&](double x) {
    if (!std::isfinite(x)) return std::string("n/a");
    char buf[64];
    std::snprintf(buf, sizeof buf, format, scale * x);
    return std::string(buf);
  };
  const MeanSd m = meanSd(v);
  std::string s = text(m.mean) + " ± " + text(m.sd) + " (";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + text(v[i]);
  return s + ")";
}

// The experiment's methods in the tables' order (disturbance_rejection.h's one list).
const std::vector<std::pair<std::string, std::string>> kMethods = [] {
  std::vector<std::pair<std::string, std::string>> methods;
  for (const DisturbanceMethod& m : disturbanceMethods()) methods.emplace_back(m.name, m.title);
  return methods;
}();

// 1. The dataset (seed 1, as `latentwalk generate`), written to <out>/dataset.lwds.
void writeReproduceDataset(const ReproduceOptions& o, const LoadedRobot& robot) {
  GenerationOptions g;
  g.samples = o.samples;
  g.threads = o.threads;
  g.cancel = &interruptRequested();
  ProgressBar bar("dataset", o.samples, "samples");
  g.progress = [&](int done, int) { bar.update(done); };
  const Dataset data = generateDataset(robot.model, robot.config, g);
  bar.finish();
  writeDataset(o.out + "/dataset.lwds", data);
}

// 2. One seed's model, with an epoch's progress bar.
TrainedModel trainSeed(const ReproduceOptions& o, const LoadedRobot& robot, const Dataset& data, int seed) {
  TrainOptions train;
  train.seed = std::uint64_t(seed);
  train.epochs = o.epochs;
  train.threads = o.threads;
  train.cancel = &interruptRequested();
  std::unique_ptr<ProgressBar> bar;
  int epoch = 1;
  train.on_batch = [&](int done, int batches, const LatentLoss& loss) {
    if (!bar) bar = std::make_unique<ProgressBar>("seed " + std::to_string(seed) + " epoch " + std::to_string(epoch) + "/" + std::to_string(o.epochs), batches, "batches");
    char status[64];
    std::snprintf(status, sizeof status, "loss %.4f", loss.total);
    bar->update(done, status);
  };
  return trainModels(data, robot.config.hash, train, [&](const EpochReport&) {
    if (bar) bar->finish();
    bar.reset();
    ++epoch;
  });
}

// 3. Table I with the reviewer baselines (the same episodes for every model); on seed 1 also the
// figures and the stop-threshold sweep. Writes the seed's results.json and table1.md.
nlohmann::json evaluateSeed(const ReproduceOptions& o, const LoadedRobot& robot, const Dataset& data, const TrainedModel& model, int seed,
                            const std::string& dir, std::vector<std::string>& figures, std::vector<TradeoffPoint>& tradeoff) {
  DisturbanceOptions d;
  d.episodes = o.episodes;
  d.seed = 1;
  d.am.threads = o.threads;
  d.input_am = d.am;
  std::fprintf(stderr, "  seed %d: evaluating ...\n", seed);
  const DisturbanceReport report = runDisturbanceRejection(model, robot.model, robot.config, data, d);
  nlohmann::json results = tableOneResults(report, robot.config);
  results["model"] = dir + "/model.lwmodel";
  results["seed"] = seed;
  if (seed == 1) {
    figures = writeDisturbanceFigures(report, data, robot.config, o.out);
    if (o.tradeoff) {
      std::fprintf(stderr, "  seed 1: stop-threshold sweep ...\n");
      tradeoff = tradeoffCurve(model, robot.model, robot.config, data, d, kTradeoffStops, report);
      results["tradeoff"] = tradeoffJson(tradeoff);
      writeTradeoffFigure(tradeoff, robot.config, o.out + "/fig7_tradeoff.png");
      figures.push_back("fig7_tradeoff.png");
    }
  }
  writeFileAtomically(dir + "/results.json", [&](std::ostream& s) { s << results.dump(2) << '\n'; }, false);
  writeFileAtomically(dir + "/table1.md", [&](std::ostream& s) { s << tableOneMarkdown(results); }, false);
  return results;
}

struct SeedWalk {
  PlannedWalk walk;
  SimulationResult sim;
  nlohmann::json sim_json;
  SimulationResult mujoco;
  nlohmann::json mujoco_json;
};

// 4. The seed's walk and its checks in Bullet and MuJoCo, written to <dir>/walk/ (sim.json,
// sim_mujoco.json).
SeedWalk walkSeed(const ReproduceOptions& o, const LoadedRobot& robot, const TrainedModel& model, const std::string& dir) {
  WalkOptions w;
  w.windows = o.walk_windows;
  w.iterations = o.walk_iterations;
  w.threads = o.threads;
  applyRobotToWalk(w, robot.config);
  SeedWalk out{planRobotWalk(robot, model, w, dir + "/model.lwmodel"), {}, {}, {}, {}};
  writeWalkFiles(out.walk, dir + "/walk");
  for (const char* engine : {"bullet", "mujoco"}) {
    SimulationChoices choices;
    choices.engine = engine;
    const SimulationOptions sim_options = simulationOptions(robot.config, choices, SimulationOptions{});
    const bool bullet = choices.engine == "bullet";
    SimulationResult& sim = bullet ? out.sim : out.mujoco;
    nlohmann::json& json = bullet ? out.sim_json : out.mujoco_json;
    sim = simulateTrajectory(robot.model, robot.config, out.walk.trajectory, sim_options);
    json = simulationJson(sim, sim_options, dir + "/walk/trajectory.csv", robot.config);
    writeFileAtomically(dir + (bullet ? "/walk/sim.json" : "/walk/sim_mujoco.json"), [&](std::ostream& s) { s << json.dump(2) << '\n'; }, false);
  }
  return out;
}

// One figure of every seed's results for `method`.
std::vector<double> methodSeries(const nlohmann::json& per_seed, const std::string& method, const std::function<double(const nlohmann::json&)>& get) {
  std::vector<double> v;
  for (const auto& s : per_seed) v.push_back(get(s["results"][method]));
  return v;
}

// One figure of every seed's walk ("walk") or its check in Bullet ("simulation") or MuJoCo ("simulation_mujoco").
std::vector<double> walkSeries(const nlohmann::json& per_seed, const char* part, const char* key) {
  std::vector<double> v;
  for (const auto& s : per_seed) v.push_back(s[part][key].get<double>());
  return v;
}

std::vector<double> seedFlags(const nlohmann::json& per_seed, const char* part, const char* key) {
  std::vector<double> v;
  for (const auto& s : per_seed) v.push_back(s[part][key].get<bool>() ? 1.0 : 0.0);
  return v;
}

double marginP(const nlohmann::json& r, const char* margin) { return r["success_by_margin"][margin]["p"].get<double>(); }

// 5. Across seeds: mean, sd and per-seed values of every method's figures, the walk's and Bullet's.
nlohmann::json acrossSeeds(const ReproduceOptions& o, const LoadedRobot& robot, const nlohmann::json& per_seed) {
  nlohmann::json summary_json;
  std::vector<int> seeds;
  for (int s = 1; s <= o.seeds; ++s) seeds.push_back(s);
  summary_json["seeds"] = seeds;
  summary_json["robot"] = robot.config.name;
  summary_json["episodes"] = o.episodes;
  summary_json["samples"] = o.samples;
  summary_json["epochs"] = o.epochs;
  for (const auto& [method, label] : kMethods) {
    if (!per_seed[0]["results"].contains(method)) continue;
    nlohmann::json m;
    nlohmann::json margins;
    for (const char* margin : kSuccessMarginNames)
      margins[margin] = summary(methodSeries(per_seed, method, [margin](const nlohmann::json& r) { return marginP(r, margin); }));
    m["success_by_margin"] = margins;
    m["dyn_feasible_12"] = summary(methodSeries(per_seed, method, [](const nlohmann::json& r) { return r["dyn_feasible_12"]["p"].get<double>(); }));
    m["success_and_feasible"] =
        summary(methodSeries(per_seed, method, [](const nlohmann::json& r) { return r["success_and_feasible"]["p"].get<double>(); }));
    m["joint_change_median_rad"] =
        summary(methodSeries(per_seed, method, [](const nlohmann::json& r) { return r["joint_change_median_rad"].get<double>(); }));
    m["time_to_stable_median_s"] =
        summary(methodSeries(per_seed, method, [](const nlohmann::json& r) { return number(r["time_to_stable_median_s"]); }));
    summary_json[method] = m;
  }
  summary_json["walk"] = {{"distance_m", summary(walkSeries(per_seed, "walk", "distance_m"))},
                          {"stable_fraction_lp", summary(walkSeries(per_seed, "walk", "stable_fraction_lp"))},
                          {"stances_in_order", summary(seedFlags(per_seed, "walk", "stances_in_order"))},
                          {"max_joint_velocity", summary(walkSeries(per_seed, "walk", "max_joint_velocity"))}};
  for (const char* part : {"simulation", "simulation_mujoco"})
    summary_json[part] = {{"fell", summary(seedFlags(per_seed, part, "fell"))},
                          {"distance_m", summary(walkSeries(per_seed, part, "distance_m"))},
                          {"slip_median_m", summary(walkSeries(per_seed, part, "slip_median_m"))},
                          {"slip_max_m", summary(walkSeries(per_seed, part, "slip_max_m"))},
                          {"contact_breaks", summary(walkSeries(per_seed, part, "contact_breaks"))},
                          {"attitude_error_max_rad", summary(walkSeries(per_seed, part, "attitude_error_max_rad"))}};
  return summary_json;
}

// report.md's tables of Table I: success by margin (with the paper's figures), every margin, motion.
void methodTablesMarkdown(std::ostream& md, const nlohmann::json& summary_json, const nlohmann::json& per_seed) {
  md << "## Success by support-polygon margin (%)\n\n| method | margin 0 | margin 31 | dynamically feasible (12 rad/s) | successful and feasible |\n|---|---|---|---|---|\n";
  for (const auto& [method, label] : kMethods) {
    if (!summary_json.contains(method)) continue;
    md << "| " << label << " | " << cell(methodSeries(per_seed, method, [](const nlohmann::json& r) { return marginP(r, "0"); }), 100) << " | "
       << cell(methodSeries(per_seed, method, [](const nlohmann::json& r) { return marginP(r, "31"); }), 100) << " | "
       << cell(summary_json[method]["dyn_feasible_12"]["per_seed"].get<std::vector<double>>(), 100) << " | "
       << cell(summary_json[method]["success_and_feasible"]["per_seed"].get<std::vector<double>>(), 100) << " |\n";
  }
  for (const auto& [method, label] : {std::pair{"latent_am", "latent-AM (paper)"}, std::pair{"input_am", "input-AM (paper)"}}) {
    const nlohmann::json& paper = paperTableOne()[method];
    char row[160];
    std::snprintf(row, sizeof row, "| %s | %.1f | %.1f | %.1f | %.1f |\n", label, 100 * paper["success_by_margin"]["0"].get<double>(),
                  100 * paper["success_by_margin"]["31"].get<double>(), 100 * paper["dyn_feasible"].get<double>(),
                  100 * paper["success_and_feasible"].get<double>());
    md << row;
  }
  md << "\n";
  md << "All margins, per method (mean ± sd over seeds, %):\n\n| method |";
  for (const char* margin : kSuccessMarginNames) md << " " << margin << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < kSuccessMargins.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& [method, label] : kMethods) {
    if (!summary_json.contains(method)) continue;
    md << "| " << label << " |";
    for (const char* margin : kSuccessMarginNames) {
      char buf[48];
      std::snprintf(buf, sizeof buf, " %.1f ± %.1f |", 100 * summary_json[method]["success_by_margin"][margin]["mean"].get<double>(),
                    100 * summary_json[method]["success_by_margin"][margin]["sd"].get<double>());
      md << buf;
    }
    md << "\n";
  }
  md << "\n## Motion (medians per seed, then mean ± sd)\n\n| method | joint change (rad) | time to stable (s) |\n|---|---|---|\n";
  for (const auto& [method, label] : kMethods) {
    if (!summary_json.contains(method)) continue;
    md << "| " << label << " | " << cell(summary_json[method]["joint_change_median_rad"]["per_seed"].get<std::vector<double>>(), 1, "%.3f") << " | "
       << cell(methodSeries(per_seed, method, [](const nlohmann::json& r) { return number(r["time_to_stable_median_s"]); }), 1, "%.3f") << " |\n";
  }
}

void walkTableMarkdown(std::ostream& md, const ReproduceOptions& o, const nlohmann::json& per_seed) {
  md << "\n## The walk (" << o.walk_windows << " windows, " << o.walk_iterations << " iterations each) and its checks in Bullet and "
     << "MuJoCo, per seed\n\n| figure | mean ± sd (per seed) |\n|---|---|\n"
     << "| stances visited in order (fraction of seeds) | " << cell(seedFlags(per_seed, "walk", "stances_in_order"), 1, "%.2f") << " |\n"
     << "| planned distance (mm) | " << cell(walkSeries(per_seed, "walk", "distance_m"), 1e3, "%.0f") << " |\n"
     << "| LP-stable ticks (%) | " << cell(walkSeries(per_seed, "walk", "stable_fraction_lp"), 100) << " |\n"
     << "| max joint velocity (rad/s) | " << cell(walkSeries(per_seed, "walk", "max_joint_velocity"), 1, "%.2f") << " |\n";
  for (const auto& [part, engine] : {std::pair{"simulation", "Bullet"}, std::pair{"simulation_mujoco", "MuJoCo"}})
    md << "| fell in " << engine << " (fraction of seeds) | " << cell(seedFlags(per_seed, part, "fell"), 1, "%.2f") << " |\n"
       << "| distance in " << engine << " (mm) | " << cell(walkSeries(per_seed, part, "distance_m"), 1e3, "%.0f") << " |\n"
       << "| " << engine << ": slip per stance phase, median (mm) | " << cell(walkSeries(per_seed, part, "slip_median_m"), 1e3) << " |\n"
       << "| " << engine << ": slip per stance phase, max (mm) | " << cell(walkSeries(per_seed, part, "slip_max_m"), 1e3) << " |\n"
       << "| " << engine << ": contact breaks | " << cell(walkSeries(per_seed, part, "contact_breaks"), 1, "%.0f") << " |\n"
       << "| " << engine << ": attitude error, max (rad) | " << cell(walkSeries(per_seed, part, "attitude_error_max_rad"), 1, "%.3f") << " |\n";
}

// A plain reading of the table: does a baseline beat latent-AM on success and feasibility together?
void readingMarkdown(std::ostream& md, const nlohmann::json& summary_json) {
  md << "## Reading\n\n";
  const double latent31 = summary_json["latent_am"]["success_by_margin"]["31"]["mean"];
  for (const auto& [method, label] : kMethods) {
    if (method == "latent_am" || !summary_json.contains(method)) continue;
    const double s31 = summary_json[method]["success_by_margin"]["31"]["mean"], feasible = summary_json[method]["dyn_feasible_12"]["mean"];
    if (s31 > latent31 && feasible >= summary_json["latent_am"]["dyn_feasible_12"]["mean"].get<double>()) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "- **%s beats latent-AM** on success at margin 31 %% (%.1f against %.1f %%) at equal or better feasibility "
                    "(%.1f %% at 12 rad/s).\n",
                    label.c_str(), 100 * s31, 100 * latent31, 100 * feasible);
      md << line;
    }
  }
}

void runReproduce(const ReproduceOptions& o) {
  const auto start = Clock::now();
  LoadedRobot robot = loadRobot(o.robot);
  ensureDirectory(o.out);
  std::printf("Reproducing on %s: %d samples, %d seeds x (%d epochs, %d episodes, a %d-window walk of %d iterations per window in Bullet), %d threads -> %s\n",
              robot.config.display_name.c_str(), o.samples, o.seeds, o.epochs, o.episodes, o.walk_windows, o.walk_iterations, o.threads,
              o.out.c_str());
  std::fflush(stdout);
  writeReproduceDataset(o, robot);
  const Dataset data = readDataset(o.out + "/dataset.lwds");

  nlohmann::json per_seed = nlohmann::json::array();
  std::vector<TradeoffPoint> tradeoff;
  std::vector<std::string> figures;
  for (int seed = 1; seed <= o.seeds; ++seed) {
    const std::string dir = o.out + "/seed_" + std::to_string(seed);
    ensureDirectory(dir);
    const auto t_train = Clock::now();
    const TrainedModel model = trainSeed(o, robot, data, seed);
    writeModel(dir + "/model.lwmodel", model);
    const double train_s = since(t_train);
    const auto t_eval = Clock::now();
    const nlohmann::json results = evaluateSeed(o, robot, data, model, seed, dir, figures, tradeoff);
    const double eval_s = since(t_eval);
    const auto t_walk = Clock::now();
    const SeedWalk walked = walkSeed(o, robot, model, dir);
    const double walk_s = since(t_walk);
    std::printf("  seed %d: trained in %.0f s (stability AUC %.4f), evaluated in %.0f s (latent-AM %.1f / %.1f %% at margins 0 / 31), "
                "walk %.0f mm %s, Bullet %s, slip max %.1f mm, MuJoCo %s, slip max %.1f mm (%.0f s)\n",
                seed, train_s, evaluateHeldOut(model, data).latent_stability_auc, eval_s, 100 * marginP(results["latent_am"], "0"),
                100 * marginP(results["latent_am"], "31"), 1e3 * walked.walk.geometry.distance,
                walked.walk.geometry.stances_in_order ? "stances in order" : "stances NOT in order", walked.sim.fell ? "FELL" : "stayed up",
                1e3 * walked.sim.slip_max_m, walked.mujoco.fell ? "FELL" : "stayed up", 1e3 * walked.mujoco.slip_max_m, walk_s);
    std::fflush(stdout);
    per_seed.push_back({{"seed", seed}, {"results", results}, {"walk", walked.walk.metrics}, {"simulation", walked.sim_json},
                        {"simulation_mujoco", walked.mujoco_json},
                        {"seconds", {{"train", train_s}, {"evaluate", eval_s}, {"walk_and_simulate", walk_s}}}});
  }

  nlohmann::json summary_json = acrossSeeds(o, robot, per_seed);
  std::ostringstream md;
  md << "# LatentWalk: reproduction over " << o.seeds << " training seeds\n\n"
     << "Robot " << robot.config.display_name << "; one dataset of " << o.samples << " samples (seed 1); models trained with seeds 1.."
     << o.seeds << " (" << o.epochs << " epochs each); the same " << o.episodes
     << " unstable test configurations for every model; 300 ticks at 200 Hz. Cells: mean ± standard deviation over seeds, "
        "then the per-seed values. The paper's figures (ANYmal B) beside ours.\n\n";
  methodTablesMarkdown(md, summary_json, per_seed);
  walkTableMarkdown(md, o, per_seed);
  if (!tradeoff.empty()) md << "\n## The trade-off of the stop threshold (seed 1)\n\n" << tradeoffMarkdown(tradeoff) << "\n";
  md << "\n## Figures (seed 1)\n\n";
  for (const std::string& f : figures) md << "![" << f << "](" << f << ")\n\n";
  readingMarkdown(md, summary_json);
  md << "- Time: " << std::lround(since(start)) << " s on " << o.threads << " threads.\n";
  summary_json["per_seed"] = per_seed;
  summary_json["seconds"] = since(start);
  writeFileAtomically(o.out + "/results_seeds.json", [&](std::ostream& s) { s << summary_json.dump(2) << '\n'; }, false);
  writeFileAtomically(o.out + "/report.md", [&](std::ostream& s) { s << md.str(); }, false);
  std::printf("Wrote %s/report.md and results_seeds.json in %.0f s\n", o.out.c_str(), since(start));
}

}  // namespace

void addReproduceCommand(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand("reproduce", "Every experiment over several training seeds: report.md and results_seeds.json");
  cmd->add_option("--seeds", o->seeds, "Training seeds 1..N")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--samples", o->samples, "Dataset samples (seed 1)")->capture_default_str()->check(CLI::Range(1000, 10000000));
  cmd->add_option("--episodes", o->episodes, "Unstable test configurations per model")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--epochs", o->epochs, "Training epochs per model")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--windows", o->walk_windows, "Walk windows per model")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--iterations", o->walk_iterations, "Walk optimiser iterations per window")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--threads", o->threads, "Worker threads")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_flag("!--no-tradeoff", o->tradeoff, "Skip the stop-threshold sweep on seed 1");
  o->robot.addFlags(*cmd);
  cmd->callback([o] { runReproduce(*o); });
}

}  // namespace lw::app
