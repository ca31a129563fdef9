// `latentwalk evaluate`: the disturbance-rejection experiment (paper IV-C) in one command:
// results.json, table1.md, episodes.csv, optional trajectories/ and the figures.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "atomic_file.h"
#include "commands.h"
#include "disturbance_figures.h"
#include "disturbance_report.h"
#include "settings_io.h"
#include "disturbance_rejection.h"
#include "kinematics.h"
#include "model_setup.h"
#include "rigid_fit.h"
#include "robot_setup.h"
#include "trajectory_io.h"

namespace lw::app {
namespace {

struct EvaluateOptions {
  RobotOptions robot;
  ModelOptions model;
  std::string data = "out/dataset.lwds";
  std::string out = "out/evaluate";
  int episodes = 1000;
  std::uint64_t seed = 1;
  int threads = 2;
  int save_trajectories = 0;
  std::string optimiser = "normalised";
  AmOptions am = evaluationAmOptions();  // latent-AM's; input-AM's differs in its step alone
  double input_step = 0.01;
  bool figures = true;
  bool timings = true;
  bool baselines = true;
  bool tradeoff = false;
};

AmOptimiser parseOptimiser(const std::string& name) {
  if (name == "normalised") return AmOptimiser::NormalisedGd;
  if (name == "plain") return AmOptimiser::PlainGd;
  if (name == "adam") return AmOptimiser::Adam;
  throw std::invalid_argument("unknown optimiser '" + name + "'");
}

std::string episodesCsv(const DisturbanceReport& r, const Dataset& data) {
  std::ostringstream s;
  s << "method,episode,dataset_row,stance";
  for (const char* m : kSuccessMarginNames) s << ",success_m" << m;
  s << ",success_lp,success_predicted_contacts,kin_feasible,within_joint_limits,collision_free,max_joint_velocity,"
       "max_joint_acceleration,joint_change,com_shift,stance_foot_drift,hold_tick,final_p_stable\n";
  s.precision(7);
  for (const MethodRun* run : methodRuns(r))
    for (std::size_t e = 0; e < run->outcomes.size(); ++e) {
      const EpisodeOutcome& o = run->outcomes[e];
      s << run->name << ',' << e << ',' << r.episode_rows[e] << ',' << data.stance(r.episode_rows[e]);
      for (bool b : o.success_by_margin) s << ',' << int(b);
      s << ',' << int(o.success_lp) << ',' << int(o.success_predicted_contacts) << ',' << int(o.kinematically_feasible()) << ','
        << int(o.within_joint_limits) << ',' << int(o.collision_free) << ',' << o.max_joint_velocity << ','
        << o.max_joint_acceleration << ',' << o.joint_change << ',' << o.com_shift << ',' << o.stance_foot_drift << ','
        << o.hold_tick << ',' << o.final_p_stable << '\n';
    }
  return s.str();
}

void runEvaluate(const EvaluateOptions& o) {
  LoadedRobot robot = loadRobot(o.robot);
  const TrainedModel model = loadModel(o.model, robot.config);
  const Dataset data = loadDatasetFor(o.data, robot.config);
  ensureDirectory(o.out);
  DisturbanceOptions d;
  d.episodes = o.episodes;
  d.seed = o.seed;
  d.am = o.am;
  d.am.optimiser = parseOptimiser(o.optimiser);
  d.am.threads = o.threads;
  d.input_am = d.am;
  d.input_am.step = o.input_step;
  d.reviewer_baselines = o.baselines;
  std::printf("Evaluating %s on %d unstable test configurations of %s (%d ticks, %s steps of %.3g, stop at p > %.4g)\n",
              o.model.resolved(robot.config).c_str(), o.episodes, o.data.c_str(), o.am.ticks, o.optimiser.c_str(), o.am.step,
              o.am.stop_probability);
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  DisturbanceReport report = runDisturbanceRejection(model, robot.model, robot.config, data, d, [](const std::string& stage) {
    std::fprintf(stderr, "  %s ...\n", stage.c_str());
  });
  nlohmann::json results = tableOneResults(report, robot.config);
  results["model"] = o.model.resolved(robot.config);
  results["dataset"] = o.data;
  results["episodes"] = o.episodes;
  results["steps"] = o.am.ticks;
  results["seed"] = o.seed;
  // Latent-AM's settings (amSettings(): step, stop_probability, offset_ramp_ticks, ticks, ...).
  results["optimiser"] = {{"name", o.optimiser}, {"input_step", o.input_step}};
  addSettingsJson(results["optimiser"], amSettings(), o.am);
  std::vector<TradeoffPoint> tradeoff;
  if (o.tradeoff) {
    std::fprintf(stderr, "  stop-threshold sweep ...\n");
    tradeoff = tradeoffCurve(model, robot.model, robot.config, data, d, kTradeoffStops, report);
    results["tradeoff"] = tradeoffJson(tradeoff);
    writeFileAtomically(o.out + "/tradeoff.md", [&](std::ostream& s) { s << tradeoffMarkdown(tradeoff); }, false);
  }
  // Wall-clock seconds are the one figure a seed cannot fix; without them the file is the same
  // byte for byte on every run with the same inputs.
  if (!o.timings)
    for (const MethodRun* run : methodRuns(report)) results[run->name].erase("seconds");
  writeFileAtomically(o.out + "/results.json", [&](std::ostream& s) { s << results.dump(2) << '\n'; }, false);
  writeFileAtomically(o.out + "/table1.md", [&](std::ostream& s) { s << tableOneMarkdown(results); }, false);
  writeFileAtomically(o.out + "/episodes.csv", [&](std::ostream& s) { s << episodesCsv(report, data); }, false);
  if (o.save_trajectories > 0) {
    ensureDirectory(o.out + "/trajectories");
    for (const MethodRun* run : methodRuns(report))
      for (int e = 0; e < std::min<int>(o.save_trajectories, int(run->trajectories.size())); ++e) {
        char name[64];
        std::snprintf(name, sizeof name, "/trajectories/%s_%03d.csv", run->name.c_str(), e);
        const Snapshot x0 = loadSnapshot(data.row(report.episode_rows[std::size_t(e)]));
        writeTrajectoryCsv(o.out + name, amEpisodeTrajectory(robot.model, robot.config, x0, run->trajectories[std::size_t(e)],
                                                            run->p_stable[std::size_t(e)], d.am.tick_hz));
      }
  }
  std::vector<std::string> figures;
  if (o.figures) figures = writeDisturbanceFigures(report, data, robot.config, o.out);
  if (o.figures && o.tradeoff) {
    writeTradeoffFigure(tradeoff, robot.config, o.out + "/fig7_tradeoff.png");
    figures.push_back("fig7_tradeoff.png");
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("\n%s\n", tableOneMarkdown(results).c_str());
  if (o.tradeoff) std::printf("Stop-threshold sweep (tradeoff.md):\n\n%s\n", tradeoffMarkdown(tradeoff).c_str());
  std::printf("Wrote %s/results.json, table1.md, episodes.csv%s%s", o.out.c_str(), o.tradeoff ? ", tradeoff.md" : "",
              o.save_trajectories ? ", trajectories/" : "");
  for (const auto& f : figures) std::printf(", %s", f.c_str());
  std::printf("\nTime: %.1f s (", total);
  for (const MethodRun* run : methodRuns(report)) std::printf("%s%s %.1f s", run == &report.latent_am ? "" : ", ", run->name.c_str(), run->seconds);
  std::printf(")\n");
}

}  // namespace

void addEvaluateCommand(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Disturbance rejection: latent-AM against input-AM (Table I, Figs. 3-6)");
  o->model.addFlags(*cmd);
  cmd->add_option("--data", o->data, "Dataset (its test split supplies the unstable starts)")->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Unstable test configurations")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", o->seed, "Seed for the choice of episodes and the map landmarks")->capture_default_str();
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--save-trajectories", o->save_trajectories, "Write the first N episodes of each method tick by tick")
      ->capture_default_str()->check(CLI::Range(0, 1000000));
  cmd->add_option("--threads", o->threads, "Worker threads")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_option("--optimiser", o->optimiser, "normalised (z -= step g/|g|), plain (z -= step g) or adam")
      ->capture_default_str()->check(CLI::IsMember({"normalised", "plain", "adam"}));
  addSettingFlags(*cmd, amSettings(), o->am);
  cmd->add_option("--input-step", o->input_step, "Input-AM's step per tick (standardised x); --step is latent-AM's")
      ->capture_default_str()->check(CLI::Range(1e-9, 100.0));
  cmd->add_flag("!--no-figures", o->figures, "Skip the PNG figures");
  cmd->add_flag("!--no-baselines", o->baselines,
                "Skip the reviewer's baselines (the prototype and the nearest stable pose at the speed limit, input-AM on q)");
  cmd->add_flag("--tradeoff", o->tradeoff,
                "Also sweep the stop threshold (0.95 ... 0.99999) of every AM method: tradeoff.md, results.json \"tradeoff\", "
                "fig7_tradeoff.png");
  cmd->add_flag("!--no-timings", o->timings,
                "Leave each method's wall-clock \"seconds\" out of results.json, so that the same seed gives the same bytes");
  o->robot.addFlags(*cmd);
  cmd->callback([o] { runEvaluate(*o); });
}

}  // namespace lw::app
