// Model.plan_walk (the walk of `latentwalk walk`, paper III-D) and lw.simulate (the physics
// check of `latentwalk simulate`): the same wiring as the command-line tool (app/common), with
// metrics.json's and sim.json's figures and the files' columns as numpy arrays.
#include <pybind11/stl.h>

#include <optional>

#include "bindings.h"
#include "command_model.h"
#include "csv_table.h"
#include "settings_keywords.h"
#include "numpy_conversions.h"
#include "push_recovery.h"
#include "simulation_io.h"
#include "simulation_setup.h"
#include "tracking_schedule.h"
#include "walk_setup.h"

namespace lw::python {
namespace {

using namespace pybind11::literals;

// The trajectory's columns, as trajectory.csv holds them, into `out`.
void addTrajectoryArrays(const Trajectory& traj, py::dict& out) {
  const py::ssize_t n = py::ssize_t(traj.ticks.size());
  RowMatrix x(n, kFeatureDim), base_position(n, 3), base_orientation(n, 4);
  std::vector<double> t, p;
  py::array_t<bool> contact({n, py::ssize_t(kLegs)});
  py::array_t<int> stance(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    const TrajectoryTick& k = traj.ticks[std::size_t(i)];
    x.row(i) = features(k.state).transpose();
    base_position.row(i) = k.state.base_position_in_world.transpose();
    const Eigen::Quaterniond& q = k.state.base_orientation_in_world;
    base_orientation.row(i) << q.w(), q.x(), q.y(), q.z();
    t.push_back(k.time);
    p.push_back(k.p_stable);
    for (int leg = 0; leg < kLegs; ++leg) contact.mutable_data()[i * kLegs + leg] = k.state.contact[std::size_t(leg)];
    stance.mutable_data()[i] = k.state.stance;
  }
  out["t"] = toArray(t);
  out["x"] = toArray(x, false);
  out["p_stable"] = toArray(p);
  out["contact"] = contact;
  out["stance"] = stance;
  out["base_position"] = toArray(base_position, false);
  out["base_orientation"] = toArray(base_orientation, false);
}

// plan_walk's slope=: None (level), a pitch in degrees, or (pitch, roll).
GroundPlane slopeArgument(const py::object& slope) {
  if (slope.is_none()) return {};
  std::vector<double> deg;
  if (py::isinstance<py::float_>(slope) || py::isinstance<py::int_>(slope)) deg.push_back(slope.cast<double>());
  else if (py::isinstance<py::tuple>(slope) || py::isinstance<py::list>(slope))
    for (const auto& v : slope) {
      if (!py::isinstance<py::float_>(v) && !py::isinstance<py::int_>(v)) throw py::value_error("slope: expected degrees, a number or (pitch, roll)");
      deg.push_back(v.cast<double>());
    }
  else throw py::value_error("slope: expected degrees, a number or (pitch, roll)");
  if (deg.empty() || deg.size() > 2) throw py::value_error("slope: expected a pitch or (pitch, roll), in degrees");
  for (double d : deg)
    if (!(std::abs(d) <= 30)) throw py::value_error("slope: each angle within -30..30 degrees");
  return app::groundFromDegrees(deg);
}

// A pose or velocity argument: three numbers (x, y, yaw), or None.
std::optional<GroundPose> poseArgument(const py::object& value, const char* name) {
  if (value.is_none()) return std::nullopt;
  std::vector<double> v;
  if (py::isinstance<py::sequence>(value) && !py::isinstance<py::str>(value))
    for (const py::handle item : value.cast<py::sequence>()) {
      if (!py::isinstance<py::float_>(item) && !py::isinstance<py::int_>(item)) break;
      v.push_back(item.cast<double>());
    }
  if (v.size() != 3 || py::len(value) != 3) throw py::value_error(std::string(name) + ": expected three numbers (x, y, yaw)");
  return GroundPose{v[0], v[1], v[2]};
}

// The walk's command from plan_walk's (and command_model's) arguments: the step length, the
// ground and the target, into `o` (through applyRobotToWalk); the goal to plan towards.
std::optional<GroundPose> commandedWalk(const RobotConfig& config, const py::object& slope, const py::object& step_length,
                                        const app::WalkTarget& walk_target, app::WalkFromConfig given, WalkOptions& o) {
  if (!step_length.is_none()) {
    if (!py::isinstance<py::float_>(step_length) && !py::isinstance<py::int_>(step_length)) throw py::value_error("step_length: expected metres");
    const double v = step_length.cast<double>();
    if (!(v >= 0 && v <= 0.6)) throw py::value_error("step_length: expected 0..0.6 m");
    given.step_length = v;
  }
  app::applyRobotToWalk(o, config, false, given);
  o.ground = slopeArgument(slope);
  if ((walk_target.goal || walk_target.velocity) && given.step_length) throw py::value_error("step_length: the goal sets the step; give one of them");
  try {
    return app::resolveWalkTarget(walk_target, o);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
}

// goal=, velocity=, duration= as a WalkTarget.
app::WalkTarget walkTargetArgument(const py::object& goal, const py::object& velocity, const py::object& duration) {
  app::WalkTarget target;
  target.goal = poseArgument(goal, "goal");
  target.velocity = poseArgument(velocity, "velocity");
  if (!duration.is_none()) {
    if ((!py::isinstance<py::float_>(duration) && !py::isinstance<py::int_>(duration)) || py::isinstance<py::bool_>(duration))
      throw py::value_error("duration: expected seconds");
    target.duration_s = duration.cast<double>();
  }
  return target;
}

// window_ticks= of plan_walk and command_model: None leaves the cadence to the target (400 ticks,
// or 300 for a goal that needs a long step: WalkTarget::pick_cadence), a number (80..2000) sets it.
int windowTicksArgument(const py::object& window_ticks, app::WalkTarget& target) {
  target.pick_cadence = window_ticks.is_none();
  if (window_ticks.is_none()) return WalkOptions{}.ticks_per_window;
  if (!py::isinstance<py::int_>(window_ticks) || py::isinstance<py::bool_>(window_ticks)) throw py::value_error("window_ticks: expected a whole number");
  const int ticks = window_ticks.cast<int>();
  if (ticks < 80 || ticks > 2000) throw py::value_error("window_ticks: expected 80..2000");
  return ticks;
}

// The optimiser's and the cadence's settings of plan_walk, as `walk --iterations --warm-iterations
// --step --window-ticks --knot-ticks`.
struct PyWalkSchedule {
  int iterations = 200, warm_iterations = 0, window_ticks = 400, knot_ticks = 1;
  double step = WalkOptions{}.step;
};

py::dict planWalkDict(const PyModel& m, int windows, const PyWalkSchedule& schedule, int threads, const py::object& slope,
                      const py::object& step_length, const app::WalkTarget& walk_target, const py::dict& weights) {
  if (windows < 1 || windows > 100) throw py::value_error("windows: expected 1..100");
  if (schedule.iterations < 1) throw py::value_error("iterations: expected at least 1");
  if (schedule.warm_iterations < 0) throw py::value_error("warm_iterations: expected 0 or more");
  if (!(schedule.step > 0 && schedule.step <= 10)) throw py::value_error("step: expected a number in (0, 10]");
  if (threads < 1 || threads > kMaxThreads) throw py::value_error("threads: expected 1.." + std::to_string(kMaxThreads));
  WalkOptions o;
  o.windows = windows;
  o.iterations = schedule.iterations;
  o.warm_iterations = schedule.warm_iterations;
  o.ticks_per_window = schedule.window_ticks;
  o.knot_ticks = schedule.knot_ticks;
  o.step = schedule.step;
  o.threads = threads;
  app::WalkFromConfig given;
  for (const auto& [key, value] : weights) {
    const std::string name = key.cast<std::string>();
    if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value)) throw py::value_error(name + ": expected a number");
    const double w = value.cast<double>();
    const std::string term_name = name.size() > 7 && name.compare(name.size() - 7, 7, "_weight") == 0 ? name.substr(0, name.size() - 7) : "";
    const WalkTerm* term = findWalkTerm(term_name);
    if (!term) throw py::value_error("unknown walk weight '" + name + "' (see latentwalk.walk_terms())");
    if (const std::string problem = walkWeightProblem(term->name, w); !problem.empty()) throw py::value_error(name + ": " + problem);
    if (term->weight_option == &WalkOptions::support_weight) given.support_weight = w;  // else the robot config's
    else o.*term->weight_option = w;
  }
  const std::optional<GroundPose> goal = commandedWalk(m.robot.config(), slope, step_length, walk_target, given, o);
  if (o.knot_ticks < 1 || o.knot_ticks > o.ticks_per_window / 4)  // against the cadence the goal picked
    throw py::value_error("knot_ticks: expected 1.." + std::to_string(o.ticks_per_window / 4) + " (a quarter of the walk's " +
                          std::to_string(o.ticks_per_window) + "-tick windows)");
  app::PlannedWalk walk;
  {
    py::gil_scoped_release release;
    walk = app::planRobotWalk(*m.robot.loaded, *m.trained, o, m.path, {}, goal);
  }
  py::dict out = fromJson(walk.metrics);
  addTrajectoryArrays(walk.trajectory, out);
  const py::ssize_t n = py::ssize_t(walk.plan.ticks.size());
  RowMatrix prob(n, kStanceOutputs), target(n, kStanceOutputs);
  for (py::ssize_t i = 0; i < n; ++i)
    for (int b = 0; b < kStanceOutputs; ++b) {
      prob(i, b) = walk.plan.ticks[std::size_t(i)].stance_probability[std::size_t(b)];
      target(i, b) = walk.plan.ticks[std::size_t(i)].stance_target[std::size_t(b)];
    }
  out["stance_probability"] = toArray(prob, false);
  out["stance_target"] = toArray(target, false);
  return out;
}

// The trajectory to track: a trajectory CSV path, or planned states (T, 51) judged as
// `latentwalk walk` judges them and passed through the file's 9 significant digits, so that
// both give `latentwalk simulate`'s numbers.
Trajectory trajectoryOf(const PyRobot& robot, const py::handle& plan, double tick_hz) {
  if (py::isinstance<py::str>(plan)) return readTrajectoryCsv(plan.cast<std::string>());
  py::object states = py::reinterpret_borrow<py::object>(plan);
  if (py::isinstance<py::dict>(plan)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(plan);
    if (!d.contains("x")) throw py::value_error("plan: a dict needs 'x' (T, 51), as plan_walk returns");
    states = py::object(d["x"]);
  }
  const Rows x = rowsOf(states, kFeatureDim, "x");
  if (x.values.rows() < 2) throw py::value_error("x: expected at least 2 ticks");
  for (Eigen::Index i = 0; i < x.values.rows(); ++i)
    if (x.values.row(i).segment<3>(kGroupGravity).norm() <= 0) throw py::value_error("x: row " + std::to_string(i) + " has no gravity (g = 0)");
  WalkPlan walk;
  std::vector<FeatureVector> xs;
  for (Eigen::Index i = 0; i < x.values.rows(); ++i) {
    WalkTick t;
    t.x = x.values.row(i).transpose();
    walk.ticks.push_back(t);
    xs.push_back(t.x);
  }
  const WalkGeometry g = judgeWalk(robot.model(), robot.config(), xs, tick_hz);
  return parseTrajectoryCsv(trajectoryCsv(walkTrajectory(robot.model(), robot.config(), walk, g, tick_hz)), "the plan's states");
}

// sim.csv's columns as arrays (full precision), in `out["columns"]` and (where no figure has
// the name) at the top.
void addSimulationColumns(const SimulationResult& r, py::dict& out) {
  const CsvTable table = simulationTable(r);
  py::dict columns;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::vector<double> v;
    v.reserve(table.rows.size());
    for (const auto& row : table.rows) v.push_back(row[c]);
    columns[py::str(table.columns[c])] = toArray(v);
  }
  out["columns"] = columns;
  // The columns at the top level too (sim["slip_LF"]), where no sim.json figure has the name.
  for (auto item : columns)
    if (!out.contains(item.first)) out[item.first] = item.second;
}

// A closed-loop run (the Closed loop issue): the robot standing on `plan` (None: the nominal
// stance; else one state x, its contacts the feet with a normal force), pushed as `push` says,
// caught by `controller`; one row per control tick.
py::dict simulateClosedLoop(const PyRobot& robot, const py::handle& plan, const std::string& engine, double dt, double settle,
                            const std::string& controller, const py::object& push, const py::object& model,
                            const std::optional<std::uint64_t>& randomize, double latency_ms) {
  const FeedbackControllerEntry* entry = findFeedbackController(controller);
  if (!entry) throw py::value_error("controller: unknown '" + controller + "' (latent_am, hold, input_am, nearest_stable)");
  if (entry->needs_dataset) throw py::value_error("controller: " + controller + " needs a dataset; use push_trials(dataset=...)");
  if (entry->needs_model && model.is_none()) throw py::value_error("controller: " + controller + " needs model=lw.Model()");
  const PyModel* trained = model.is_none() ? nullptr : &model.cast<const PyModel&>();
  if (trained && trained->robot.config().hash != robot.config().hash) throw py::value_error("model: trained for another robot");
  PushTrial trial;
  trial.method = controller;
  const auto kind = engineFromName(engine);
  if (!kind) throw py::value_error("engine: expected 'bullet' or 'mujoco'");
  trial.engine = *kind;
  PushOptions o;
  o.dt_s = dt;
  o.settle_s = settle;
  o.record = true;
  o.randomize_seed = randomize;
  o.latency_s = 1e-3 * latency_ms;
  if (!push.is_none()) {
    const py::tuple p = py::reinterpret_borrow<py::tuple>(py::tuple(push));
    if (p.size() < 2 || p.size() > 3) throw py::value_error("push: expected (impulse_mps, direction_rad[, duration_s])");
    trial.impulse_mps = p[0].cast<double>();
    trial.direction_rad = p[1].cast<double>();
    if (p.size() == 3) o.duration_s = p[2].cast<double>();
    if (!(trial.impulse_mps >= 0)) throw py::value_error("push: the impulse must be >= 0 m/s");
  }
  try {
    validatePushOptions(o);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  Snapshot start;
  if (plan.is_none()) {
    start = pushStartPoses(robot.model(), robot.config(), nullptr, 1, 1).front();
  } else {
    const Rows x = rowsOf(plan, kFeatureDim, "plan");
    if (!x.single) throw py::value_error("plan: a closed-loop run starts from one state x (51,) or None");
    const FeatureVector xs = x.values.row(0).transpose();
    ContactSet contact{};
    for (int leg = 0; leg < kLegs; ++leg) contact[std::size_t(leg)] = xs[kGroupLambda + 3 * leg + 2] > 1.0;
    start = snapshotFromFeatures(robot.model(), robot.config(), xs, contact, 0, Eigen::Isometry3d::Identity());
  }
  const ControllerContext context{robot.model(), robot.config(), trained ? trained->trained.get() : nullptr, nullptr};
  PushTrialResult r;
  {
    py::gil_scoped_release release;
    r = runPushTrial(context, start, trial, o);
  }
  py::dict out("controller"_a = controller, "engine"_a = engine, "fell"_a = r.fell, "stable"_a = r.stable, "success"_a = r.success(),
               "time_to_stable_s"_a = r.time_to_stable_s, "steps"_a = r.steps, "max_joint_velocity_rad_s"_a = r.max_joint_velocity_rad_s,
               "slip_max_m"_a = r.slip_max_m);
  if (r.mismatch) out["model_mismatch"] = fromJson(app::modelMismatchJson(*r.mismatch, robot.config()));
  SimulationResult sim;
  sim.rows = r.rows;
  if (!sim.rows.empty()) addSimulationColumns(sim, out);
  return out;
}

py::dict simulate(const PyRobot& robot, const py::handle& plan, const std::string& engine, const std::string& tracking, double dt,
                  double settle, bool feedforward, double tick_hz, const py::object& controller, const py::object& push,
                  const py::object& model, const std::optional<std::uint64_t>& randomize, double latency_ms, double end_hold,
                  const py::kwargs& gains) {
  if (!(dt >= 1e-5 && dt <= 0.05)) throw py::value_error("dt: expected 1e-5..0.05 s");
  if (!(settle >= 0 && settle <= 60)) throw py::value_error("settle: expected 0..60 s");
  if (!(end_hold >= 0 && end_hold <= 60)) throw py::value_error("end_hold: expected 0..60 s");
  if (!(tick_hz > 0)) throw py::value_error("tick_hz: expected > 0");
  if (!(latency_ms >= 0 && latency_ms <= 1000)) throw py::value_error("latency_ms: expected 0..1000");
  if (!controller.is_none() && !gains.empty()) throw py::value_error("stance tracking keywords: the closed loop tracks no plan");
  if (!controller.is_none())
    return simulateClosedLoop(robot, plan, engine, dt, settle, controller.cast<std::string>(), push, model, randomize, latency_ms);
  if (!push.is_none()) throw py::value_error("push: a push needs a controller (controller='hold', 'latent_am', ...)");
  if (plan.is_none()) throw py::value_error("plan: expected states x (T, 51), plan_walk's dict or a trajectory CSV");
  const Trajectory traj = trajectoryOf(robot, plan, tick_hz);
  app::SimulationChoices choices;
  choices.engine = engine;
  choices.tracking = tracking;
  choices.feedforward = feedforward;
  SimulationOptions base;
  base.dt_s = dt;
  base.settle_seconds = settle;
  base.end_hold_seconds = end_hold;
  SimulationOptions options = app::simulationOptions(robot.config(), choices, base);
  applySettingKeywords(stanceTrackingSettings(), gains, options.stance, "stance tracking");
  if (randomize) options.mismatch = drawModelMismatch(*randomize);
  options.latency_s = 1e-3 * latency_ms;
  SimulationResult r;
  {
    py::gil_scoped_release release;
    r = simulateTrajectory(robot.model(), robot.config(), traj, options);
  }
  py::dict out = fromJson(app::simulationJson(r, options, py::isinstance<py::str>(plan) ? plan.cast<std::string>() : "", robot.config()));
  addSimulationColumns(r, out);
  return out;
}

// command_model(): the Model a walk with this command plans with (see its docstring).
PyModel commandModel(const py::object& robot_arg, const py::object& goal, const py::object& velocity, const py::object& duration,
                     const py::object& slope, const py::object& step_length, const py::object& window_ticks, const std::string& cache_dir,
                     int samples, int epochs) {
  const PyRobot robot = robotArgument(robot_arg);
  if (samples < 64) throw py::value_error("samples: expected at least 64");
  if (epochs < 1) throw py::value_error("epochs: expected at least 1");
  WalkOptions o;
  app::WalkTarget target = walkTargetArgument(goal, velocity, duration);
  o.ticks_per_window = windowTicksArgument(window_ticks, target);
  const std::optional<GroundPose> walk_goal = commandedWalk(robot.config(), slope, step_length, target, {}, o);
  const std::optional<DrawRanges> ranges = app::walkCommandRanges(robot.config(), o, walk_goal);
  std::string path;
  if (ranges) {
    app::CommandModelOptions c;
    c.cache_dir = cache_dir, c.samples = samples, c.epochs = epochs;
    py::gil_scoped_release release;
    path = app::ensureCommandModel(*robot.loaded, *ranges, c);
  }
  return makeModel(path, py::cast(robot));
}

}  // namespace

void bindWalk(py::module_& m) {
  m.def("stance_tracking_settings", [] { return settingsTable(stanceTrackingSettings(), StanceTrackingGains{}); },
        "The stance tracker's settings, simulate's keywords: {keyword: (default, min, max, doc)}.");
  m.def("walk_terms", [] {
    py::dict out;
    for (const WalkTerm& term : walkTerms(WalkOptions{})) out[py::str(term.name)] = py::make_tuple(term.weight, term.description);
    return out;
  }, "The walk's loss terms: {name: (default weight, description)}; plan_walk takes <name>_weight=...");
  m.def("command_model", &commandModel, "robot"_a = py::none(), "goal"_a = py::none(), "velocity"_a = py::none(), "duration"_a = py::none(), "slope"_a = py::none(),
     "step_length"_a = py::none(), "window_ticks"_a = py::none(), "cache_dir"_a = "out/models", "samples"_a = 88000, "epochs"_a = 25,
     R"(The Model a walk with this command plans with, as `latentwalk walk` picks it without --model:
the robot's shipped model for the straight walk on level ground at the config's step; for a goal
(or velocity and duration), a slope or another step_length, a model trained on that one step and
ground (docs/experiments.md "One model per slope"), read from cache_dir, or made there first
(`generate` with `samples` poses, `train` for `epochs`; about 25 s on 2 cores) and kept.
Arguments as plan_walk's; pass the same ones to the returned model's plan_walk.)");
  py::class_<PyModel> model = py::reinterpret_borrow<py::class_<PyModel>>(m.attr("Model"));
  model.def("plan_walk", [](const PyModel& mo, const py::object& windows_arg, int iterations, int warm_iterations, const py::object& window_ticks_arg,
                            int knot_ticks, double step, int threads, const py::object& slope,
                            const py::object& step_length, const py::object& goal, const py::object& velocity, const py::object& duration,
                            const py::kwargs& weights) {
    if (!windows_arg.is_none() && (!py::isinstance<py::int_>(windows_arg) || py::isinstance<py::bool_>(windows_arg)))
      throw py::value_error("windows: expected a whole number");
    if (!windows_arg.is_none() && !(goal.is_none() && velocity.is_none() && duration.is_none()))
      throw py::value_error("windows: a goal's windows come from its duration (or its steps); give one of them");
    const int windows = windows_arg.is_none() ? 3 : windows_arg.cast<int>();
    app::WalkTarget target = walkTargetArgument(goal, velocity, duration);
    const int window_ticks = windowTicksArgument(window_ticks_arg, target);
    return planWalkDict(mo, windows, PyWalkSchedule{iterations, warm_iterations, window_ticks, knot_ticks, step}, threads, slope, step_length,
                        target, weights);
  }, "windows"_a = py::none(), "iterations"_a = 200, "warm_iterations"_a = 0, "window_ticks"_a = py::none(), "knot_ticks"_a = 1, "step"_a = WalkOptions{}.step,
     "threads"_a = 2, "slope"_a = py::none(), "step_length"_a = py::none(), "goal"_a = py::none(),
     "velocity"_a = py::none(), "duration"_a = py::none(),
     R"(Plans a walk as `latentwalk walk` does (paper III-D): windows of 400 ticks (two steps
each) from the standing pose, each a whole latent trajectory optimised for `iterations`
steps; warm_iterations=N starts each window from the third on from the one a gait cycle
before and optimises it N steps, as `walk --warm-iterations`; window_ticks (the cadence, as
`walk --window-ticks`; None: 400, or 300 for a goal or velocity with a duration that needs more
than the robot's step limit, ANYmal's 0.2 m, a gait cycle at 400), knot_ticks=N decodes every N-th tick and interpolates between, as
`walk --knot-ticks`, and step (the optimiser's first step, as `walk --step`). TOWR's walk:
command_model(robot, step_length=0.40).plan_walk(step_length=0.40, windows=4, window_ticks=300,
iterations=100, step=0.03, warm_iterations=40, knot_ticks=3). Loss weights as keywords: velocity_weight=..., slip_weight=... (walk_terms()).
slope: degrees of pitch (uphill ahead) or (pitch, roll), as `walk --slope`; step_length: m per
foot per cycle, as `walk --step-length` (default: the robot config's). goal=(x, y, yaw) (m, m,
rad in the start's frame) or velocity=(vx, vy, wz) with duration=seconds, as `walk --goal /
--velocity / --duration`: the planner picks the step per cycle (and, for a goal without a
duration, the windows) and re-aims it up to four times, with this model; the dict then has goal,
reached, goal_error, step_per_cycle and attempts (every plan's step, model_of_step, reached pose,
error and seconds). The shipped models know the straight walk on level
ground: for a slope, a turn or another step, plan with command_model(robot, slope=..., goal=...)
(a model of that command, made once and cached), as `latentwalk walk` does without --model.

Returns a dict: metrics.json's figures (distance_m, stances_visited, stable_fraction_lp,
slip_median_m, loss_terms, ...) and trajectory.csv's columns as arrays: t (T,) s,
x (T, 51), p_stable (T,), stance_probability (T, 4), stance_target (T, 4), contact (T, 4)
bool, stance (T,) int, base_position (T, 3) m and base_orientation (T, 4) w x y z, world.
Releases the GIL.)");
  m.def("simulate", &simulate, "robot"_a, "plan"_a = py::none(), "engine"_a = "bullet", "tracking"_a = "stance", "dt"_a = 1e-3, "settle"_a = 0.5,
        "feedforward"_a = false, "tick_hz"_a = 200.0, "controller"_a = py::none(), "push"_a = py::none(), "model"_a = py::none(),
        "randomize"_a = py::none(), "latency_ms"_a = 0.0, "end_hold"_a = 0.5,
        R"(Tracks a plan in physics as `latentwalk simulate` does (the Physics issue).

plan: states x (T, 51) at tick_hz (plan_walk's "x"), plan_walk's dict, or a trajectory CSV path.
engine: 'bullet' or 'mujoco'. tracking: 'stance' (anchored feet, plan forces, base feedback)
or 'joint' (PD on every joint). dt: physics step, s. settle: seconds standing first. end_hold:
seconds holding the last pose, where the end pose (distance_m, the goal's reached) is measured.
Returns a dict: sim.json's figures (fell, distance_m, slip_median_m, slip_max_m,
contact_breaks, attitude_error_max_rad, real_time_factor, stance_phases_per_leg, ...) and
sim.csv's columns as arrays (tick, t, base_x, ..., contact_LF, slip_LF, ...), both at the top
level and in "columns".
randomize: a seed of model mismatch (masses, CoMs, friction, motors); latency_ms: the tracker
sees the base and contacts this late. The stance tracker's settings are keywords named as
`latentwalk simulate`'s flags (base_kp=, min_normal_load=, foot_placement=, ...):
lw.stance_tracking_settings() lists them with the table's defaults, ranges and units (a robot
config may set its own defaults, tracking.stance_settings: Go1's feet_following is 0.5).
Closed loop (the Closed loop issue): controller='latent_am' | 'hold' | 'input_am' (model=lw.Model()
for the AM ones) stands the robot on plan (one state x, or None for the nominal stance), pushes
it with push=(impulse_mps, direction_rad[, duration_s]) and returns the trial's figures (fell,
stable, success, time_to_stable_s, steps, ...) with sim.csv's columns per control tick
(push_fx.., p_stable, base_vx..).
Releases the GIL.)");
}

}  // namespace lw::python
