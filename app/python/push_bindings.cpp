// Push recovery from Python (the Closed loop issue): lw.push (the sweep of `latentwalk push`,
// results.json's figures), lw.push_sweep and lw.push_trials (a given list of trials, so that a
// dask.distributed client or any pool can map them over a cluster) and lw.push_results (the
// figures of trial results gathered from anywhere: the merge). Typed results converted to
// Python objects; the computation is planner/closed_loop's.
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "settings_keywords.h"
#include "model_setup.h"
#include "numpy_conversions.h"
#include "push_recovery.h"
#include "push_report.h"

namespace lw::python {
namespace {

using namespace pybind11::literals;

py::dict trialDict(const PushTrial& t) {
  return py::dict("trial"_a = t.trial, "start"_a = t.start, "direction"_a = t.direction, "direction_rad"_a = t.direction_rad,
                  "impulse_mps"_a = t.impulse_mps, "method"_a = t.method, "engine"_a = std::string(engineName(t.engine)));
}

PushTrial trialOf(const py::handle& h) {
  if (!py::isinstance<py::dict>(h)) throw py::value_error("a trial is a dict, as push_sweep returns");
  const py::dict d = py::reinterpret_borrow<py::dict>(h);
  for (const char* key : {"trial", "start", "direction", "direction_rad", "impulse_mps", "method", "engine"})
    if (!d.contains(key)) throw py::value_error(std::string("a trial lacks '") + key + "'");
  PushTrial t;
  t.trial = d["trial"].cast<int>();
  t.start = d["start"].cast<int>();
  t.direction = d["direction"].cast<int>();
  t.direction_rad = d["direction_rad"].cast<double>();
  t.impulse_mps = d["impulse_mps"].cast<double>();
  t.method = d["method"].cast<std::string>();
  const auto engine = engineFromName(d["engine"].cast<std::string>());
  if (!engine) throw py::value_error("engine: expected 'bullet' or 'mujoco'");
  t.engine = *engine;
  if (!(t.impulse_mps >= 0)) throw py::value_error("impulse_mps: expected >= 0");
  if (!findFeedbackController(t.method)) throw py::value_error("unknown method '" + t.method + "'");
  return t;
}

py::dict resultDict(const PushTrialResult& r) {
  py::dict d = trialDict(r.trial);
  d["fell"] = r.fell;
  d["stable"] = r.stable;
  d["success"] = r.success();
  d["time_to_stable_s"] = r.time_to_stable_s;
  d["steps"] = r.steps;
  d["swings"] = r.swings;
  d["max_joint_velocity_rad_s"] = r.max_joint_velocity_rad_s;
  d["slip_max_m"] = r.slip_max_m;
  py::list calibration;
  for (const auto& [p, lp] : r.calibration) calibration.append(py::make_tuple(p, lp));
  d["calibration"] = calibration;
  if (r.mismatch) d["friction_coefficient"] = r.mismatch->friction_coefficient;
  return d;
}

PushTrialResult resultOf(const py::handle& h) {
  PushTrialResult r;
  r.trial = trialOf(h);
  const py::dict d = py::reinterpret_borrow<py::dict>(h);
  for (const char* key : {"fell", "stable", "time_to_stable_s", "steps", "max_joint_velocity_rad_s", "slip_max_m"})
    if (!d.contains(key)) throw py::value_error(std::string("a trial result lacks '") + key + "' (push_trials returns them)");
  r.fell = d["fell"].cast<bool>();
  r.stable = d["stable"].cast<bool>();
  r.time_to_stable_s = d["time_to_stable_s"].cast<double>();
  r.steps = d["steps"].cast<int>();
  if (d.contains("swings")) r.swings = d["swings"].cast<int>();
  r.max_joint_velocity_rad_s = d["max_joint_velocity_rad_s"].cast<double>();
  r.slip_max_m = d["slip_max_m"].cast<double>();
  if (d.contains("calibration"))
    for (const auto& pair : d["calibration"]) {
      const py::tuple t = py::reinterpret_borrow<py::tuple>(pair);
      r.calibration.emplace_back(t[0].cast<double>(), t[1].cast<bool>());
    }
  return r;
}

struct PushSettings {
  int starts = 3;
  std::uint64_t seed = 1;
  PushOptions options;
};

// The controllers' settings (feedbackSettings(): am_steps=, stop=, am_step=, steps=, ...) come as
// keywords named as `latentwalk push`'s flags.
PushSettings settingsOf(int starts, std::uint64_t seed, double duration, double after, double control_hz, double dt,
                        const std::optional<std::uint64_t>& randomize, double latency_ms, const py::kwargs& feedback) {
  PushSettings s;
  if (starts < 1 || starts > 1000) throw py::value_error("starts: expected 1..1000");
  s.starts = starts;
  s.seed = seed;
  s.options.duration_s = duration;
  s.options.after_s = after;
  s.options.control_hz = control_hz;
  s.options.dt_s = dt;
  applySettingKeywords(feedbackSettings(), feedback, s.options.feedback, "push controller");
  s.options.randomize_seed = randomize;
  s.options.latency_s = 1e-3 * latency_ms;
  s.options.noise_seed = seed;
  try {
    validatePushOptions(s.options);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  return s;
}

std::vector<PushTrialResult> runTrials(const PyModel& model, const std::vector<PushTrial>& trials, const py::object& dataset,
                                       const PushSettings& s, int threads) {
  if (threads < 1 || threads > kMaxThreads) throw py::value_error("threads: expected 1.." + std::to_string(kMaxThreads));
  const Dataset* data = nullptr;
  if (!dataset.is_none()) {
    data = dataset.cast<const PyDataset&>().data.get();
    if (const std::string mismatch = app::datasetRobotMismatch(*data, model.robot.config(), "the dataset"); !mismatch.empty()) throw py::value_error(mismatch);
  }
  for (const PushTrial& t : trials) {
    if (!data && findFeedbackController(t.method)->needs_dataset) throw py::value_error(t.method + " needs a dataset (dataset=...)");
    if (!data && t.start > 0) throw py::value_error("start poses beyond the nominal stance (start > 0) need a dataset");
  }
  const std::vector<Snapshot> starts = pushStartPoses(model.robot.model(), model.robot.config(), data, data ? s.starts : 1, s.seed);
  const ControllerContext context{model.robot.model(), model.robot.config(), model.trained.get(), data};
  py::gil_scoped_release release;
  return runPushTrials(context, starts, trials, s.options, threads);
}

std::vector<PhysicsEngineKind> enginesOf(const std::vector<std::string>& names) {
  std::vector<PhysicsEngineKind> engines;
  for (const std::string& name : names) {
    if (name == "both") {
      engines.push_back(PhysicsEngineKind::Bullet), engines.push_back(PhysicsEngineKind::Mujoco);
      continue;
    }
    const auto kind = engineFromName(name);
    if (!kind) throw py::value_error("engine: expected 'bullet', 'mujoco' or 'both', not '" + name + "'");
    engines.push_back(*kind);
  }
  return engines;
}

std::vector<PushTrial> sweep(int starts, int directions, const std::vector<double>& impulses, const std::vector<std::string>& methods,
                             const std::vector<std::string>& engines) {
  if (directions < 1 || directions > 360) throw py::value_error("directions: expected 1..360");
  for (double i : impulses)
    if (!(i >= 0)) throw py::value_error("impulses: expected >= 0 m/s");
  for (const std::string& m : methods)
    if (!findFeedbackController(m)) throw py::value_error("unknown method '" + m + "'");
  return pushTrials(starts, directions, impulses, methods, enginesOf(engines));
}

const std::vector<std::string> kAllMethods = defaultPushMethods();
const std::vector<double> kDefaultImpulses{0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0};

}  // namespace

void bindPush(py::module_& m) {
  m.def("push_sweep", [](int starts, int directions, const std::vector<double>& impulses, const std::vector<std::string>& methods,
                         const std::vector<std::string>& engines) {
    py::list out;
    for (const PushTrial& t : sweep(starts, directions, impulses, methods, engines)) out.append(trialDict(t));
    return out;
  }, "starts"_a = 3, "directions"_a = 8, "impulses"_a = kDefaultImpulses, "methods"_a = kAllMethods,
     "engines"_a = std::vector<std::string>{"both"},
     "The trials of a push sweep, numbered as `latentwalk push` numbers them: a list of dicts (trial, start, direction, "
     "direction_rad, impulse_mps, method, engine).");
  m.def("push_trials", [](const PyModel& model, const py::list& trials, const py::object& dataset, int starts, std::uint64_t seed,
                          double duration, double after, double control_hz, double dt, const std::optional<std::uint64_t>& randomize,
                          double latency_ms, int threads, const py::kwargs& feedback) {
    std::vector<PushTrial> list;
    for (const auto& t : trials) list.push_back(trialOf(t));
    const PushSettings s = settingsOf(starts, seed, duration, after, control_hz, dt, randomize, latency_ms, feedback);
    py::list out;
    for (const PushTrialResult& r : runTrials(model, list, dataset, s, threads)) out.append(resultDict(r));
    return out;
  }, "model"_a, "trials"_a, "dataset"_a = py::none(), "starts"_a = 3, "seed"_a = 1, "duration"_a = 0.1, "after"_a = 3.0,
     "control_hz"_a = 200.0, "dt"_a = 1e-3, "randomize"_a = py::none(), "latency_ms"_a = 0.0, "threads"_a = 1,
     R"(Runs the given push trials (push_sweep's dicts, any subset, in any process): each a push
on the base of the standing robot in Bullet or MuJoCo, caught by its method on the observed
state. `starts` and `seed` pick the start poses as `latentwalk push` does (the dataset's stable
four-foot test poses after the nominal stance), so trials run anywhere give the single run's
results. Returns one dict per trial: fell, stable, success, time_to_stable_s, steps,
max_joint_velocity_rad_s, slip_max_m, calibration [(p_stable, lp_stable)]. The controllers'
settings are keywords named as `latentwalk push`'s flags (am_steps=1, stop=0.999, am_step=,
steps=, step_lift=, static_forces=, ...): lw.push_controller_settings() lists them. Releases the GIL.)");
  m.def("push_results", [](const PyModel& model, const py::list& results) {
    std::vector<PushTrialResult> list;
    for (const auto& r : results) list.push_back(resultOf(r));
    return fromJson(app::pushResults(list, model.robot.config(), nlohmann::json::object()));
  }, "model"_a, "results"_a, "results.json's figures (success per method, engine and impulse with Wilson intervals, medians, calibration) "
                              "of trial results gathered from push_trials calls.");
  m.def("push", [](const PyModel& model, const py::object& dataset, int starts, int directions, const std::vector<double>& impulses,
                   const std::vector<std::string>& methods, const std::string& engine, std::uint64_t seed, double duration, double after,
                   double control_hz, const std::optional<std::uint64_t>& randomize, double latency_ms, int threads,
                   const py::kwargs& feedback) {
    const PushSettings s = settingsOf(starts, seed, duration, after, control_hz, 1e-3, randomize, latency_ms, feedback);
    const int n_starts = dataset.is_none() ? 1 : starts;
    const std::vector<PushTrial> trials = sweep(n_starts, directions, impulses, methods, {engine});
    return fromJson(app::pushResults(runTrials(model, trials, dataset, s, threads), model.robot.config(), nlohmann::json::object()));
  }, "model"_a, "dataset"_a = py::none(), "starts"_a = 3, "directions"_a = 8, "impulses"_a = kDefaultImpulses, "methods"_a = kAllMethods,
     "engine"_a = "both", "seed"_a = 1, "duration"_a = 0.1, "after"_a = 3.0, "control_hz"_a = 200.0, "randomize"_a = py::none(),
     "latency_ms"_a = 0.0, "threads"_a = 2,
     "The push experiment of `latentwalk push`: returns results.json's figures. Without a dataset only the nominal stance starts "
     "(and nearest_stable cannot run). The controllers' settings are push_trials' keywords. Releases the GIL.");
  m.def("push_controller_settings", [] { return settingsTable(feedbackSettings(), FeedbackOptions{}); },
        "The closed-loop controllers' settings, push_trials' and push's keywords: {keyword: (default, min, max, doc)}.");
}

}  // namespace lw::python
