#include "walk_setup.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "asset_paths.h"
#include "atomic_file.h"
#include "sampling.h"
#include "self_collision.h"

namespace lw::app {

void applyRobotToWalk(WalkOptions& o, const RobotConfig& config, bool plain, const WalkFromConfig& given) {
  o.command.forward_m = given.step_length.value_or(config.step_length);
  o.clearance = given.clearance.value_or(0.5 * *std::max_element(config.swing_heights.begin(), config.swing_heights.end()));
  o.nominal_foot_x = config.nominal_foot_x;
  o.nominal_foot_y = config.nominal_foot_y;
  o.support_weight = given.support_weight.value_or(config.walk_support_weight);
  o.step_limits.forward_m = config.walk_step_limit_forward_m;
  if (plain)
    o.ground_weight = o.slip_weight = o.clearance_weight = o.footprint_weight = o.sway_weight = o.support_weight = o.speed_limit_weight = 0;
}

FeatureVector walkStartFeatures(const LoadedRobot& robot, const GroundPlane& ground) {
  SelfCollisionChecker collisions(robot.model, robot.config.self_collision_excluded_pairs);
  SamplingContext ctx{robot.model, robot.config, collisions};
  const auto nominal = stanceSnapshot(ctx, 0, ground);
  if (!nominal) throw std::runtime_error("the standing pose of stance 0 is not reachable with this robot config");
  return features(*nominal);
}

GroundPlane groundFromDegrees(const std::vector<double>& pitch_roll_deg) {
  if (pitch_roll_deg.size() > 2) throw std::invalid_argument("a slope is a pitch and at most a roll, in degrees");
  GroundPlane g;
  if (!pitch_roll_deg.empty()) g.pitch_rad = pitch_roll_deg[0] * M_PI / 180.0;
  if (pitch_roll_deg.size() == 2) g.roll_rad = pitch_roll_deg[1] * M_PI / 180.0;
  if (!isReasonableGround(g)) throw std::invalid_argument("a slope's pitch and roll must be finite and below 60 degrees");
  return g;
}

nlohmann::json groundJson(const GroundPlane& ground) {
  return {{"pitch_deg", ground.pitch_rad * 180.0 / M_PI}, {"roll_deg", ground.roll_rad * 180.0 / M_PI}};
}

namespace {
// The object `key` of the JSON record beside `csv` (metrics.json, sim.json), or nullopt: no csv,
// no record, not JSON, no such object. `path` gets the record's path for error lines.
std::optional<nlohmann::json> objectBeside(const std::string& csv, const std::string& record, const char* key, std::string& path) {
  if (csv.empty()) return std::nullopt;
  path = (std::filesystem::path(csv).parent_path() / record).string();
  std::ifstream in(path);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains(key) || !j[key].is_object()) return std::nullopt;
  return j[key];
}
}  // namespace

GroundPlane groundOfWalk(const std::string& csv, const std::string& record) {
  std::string metrics;
  const std::optional<nlohmann::json> object = objectBeside(csv, record, "ground", metrics);
  if (!object) return {};
  const nlohmann::json& g = *object;
  const auto angle = [&](const char* key) {
    if (!g.contains(key)) return 0.0;
    if (!g[key].is_number()) throw std::runtime_error(metrics + ": ground." + key + " is not a number of degrees");
    return g[key].get<double>();
  };
  return groundFromDegrees({angle("pitch_deg"), angle("roll_deg")});
}

LoadedRobot loadRobotOfWalk(RobotOptions options, const std::string& csv, const std::string& record) {
  const std::string named = csv.empty() ? "" : walkRobotName((std::filesystem::path(csv).parent_path() / record).string());
  const std::vector<std::string> known = knownRobots(assetsDirectory());
  const bool known_name = std::find(known.begin(), known.end(), named) != known.end();
  if (options.robot.empty() && options.config_path.empty() && known_name) options.robot = named;
  LoadedRobot robot = loadRobot(options);
  if (!named.empty() && robot.config.name != named) {
    throw std::runtime_error("'" + csv + "' is a walk of " + named + " (its " + record + "), not of " + robot.config.name + ": give " +
                             (known_name ? "--robot " + named : "--robot with its description folder or --config with its config"));
  }
  return robot;
}

std::optional<GroundPose> goalOfWalk(const std::string& csv) {
  std::string metrics;
  const std::optional<nlohmann::json> object = objectBeside(csv, "metrics.json", "goal", metrics);
  if (!object) return std::nullopt;
  const nlohmann::json& g = *object;
  for (const char* key : {"x_m", "y_m", "yaw_rad"})
    if (!g.contains(key) || !g[key].is_number()) throw std::runtime_error(metrics + ": goal." + key + " is not a number");
  return GroundPose{g["x_m"].get<double>(), g["y_m"].get<double>(), g["yaw_rad"].get<double>()};
}

std::optional<GroundPose> resolveWalkTarget(const WalkTarget& t, WalkOptions& o) {
  const auto finite = [](const GroundPose& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw); };
  if (t.goal && t.velocity) throw std::invalid_argument("give a goal or a velocity, not both");
  if ((t.goal && !finite(*t.goal)) || (t.velocity && !finite(*t.velocity))) throw std::invalid_argument("a goal or velocity must be finite numbers");
  const double window_s = o.ticks_per_window / o.tick_hz;
  if (t.duration_s) {
    if (!(*t.duration_s >= window_s / 2 && *t.duration_s <= 100 * window_s))
      throw std::invalid_argument("a duration must lie within " + std::to_string(std::lround(window_s / 2)) + ".." +
                                  std::to_string(std::lround(100 * window_s)) + " s (windows of " + std::to_string(std::lround(window_s)) + " s)");
    o.windows = std::clamp(int(std::lround(*t.duration_s / window_s)), 1, 100);
  }
  if (t.velocity && !t.duration_s) throw std::invalid_argument("a velocity needs a duration (--duration S)");
  if (!t.goal && !t.velocity) return std::nullopt;
  // A velocity's goal: where it leads over the windows at the options' cadence.
  const auto target_pose = [&t, &o] {
    if (t.goal) return *t.goal;
    const double cycle_s = o.ticks_per_window / o.tick_hz / kCyclesPerWindow;
    return poseAfterSteps({t.velocity->x * cycle_s, t.velocity->y * cycle_s, t.velocity->yaw * cycle_s}, o.windows * kCyclesPerWindow);
  };
  GroundPose goal = target_pose();
  const StepLimits& limits = o.step_limits;
  if (!t.duration_s) o.windows = windowsForGoal(goal, limits);
  const bool long_step = std::abs(stepTowards(goal, o.windows * kCyclesPerWindow).forward_m) > limits.forward_m;
  const int quick_windows = t.duration_s ? int(std::lround(*t.duration_s * o.tick_hz / kLongStepWindowTicks)) : 0;
  if (t.pick_cadence && long_step && o.ticks_per_window == WalkOptions{}.ticks_per_window && quick_windows >= 1 && quick_windows <= 100) {
    o.ticks_per_window = kLongStepWindowTicks;
    o.windows = quick_windows;
    goal = target_pose();
  }
  // Refused: a step more than twice the limits (no dataset here draws one).
  const StepCommand step = stepTowards(goal, o.windows * kCyclesPerWindow);
  if (std::abs(step.forward_m) > 2 * limits.forward_m || std::abs(step.lateral_m) > 2 * limits.lateral_m ||
      std::abs(step.yaw_rad) > 2 * limits.yaw_rad) {
    char line[256];
    std::snprintf(line, sizeof line, "the goal needs %.3f m forward, %.3f m sideways and %.0f degrees per gait cycle (%d windows); at most "
                  "%.2f m, %.2f m and %.0f degrees: give a longer duration or a nearer goal",
                  step.forward_m, step.lateral_m, step.yaw_rad * 180 / M_PI, o.windows, 2 * limits.forward_m, 2 * limits.lateral_m,
                  2 * limits.yaw_rad * 180 / M_PI);
    throw std::invalid_argument(line);
  }
  return goal;
}

namespace {
nlohmann::json poseJson(const GroundPose& p) { return {{"x_m", p.x}, {"y_m", p.y}, {"yaw_rad", p.yaw}}; }
nlohmann::json errorJson(const GoalError& e) { return {{"position_m", e.position_m}, {"yaw_rad", e.yaw_rad}}; }
nlohmann::json stepJson(const StepCommand& c) { return {{"forward_m", c.forward_m}, {"lateral_m", c.lateral_m}, {"yaw_rad", c.yaw_rad}}; }

}  // namespace

void addGoalRecord(const GroundPose& goal, const GroundPose& reached, const GoalError& error, nlohmann::json& record) {
  record["goal"] = poseJson(goal);
  record["reached"] = poseJson(reached);
  record["goal_error"] = errorJson(error);
}

namespace {
// What metrics.json records of a walk to a goal.
void addGoalMetrics(const GroundPose& goal, const GoalWalk& w, const WalkOptions& o, nlohmann::json& m) {
  addGoalRecord(goal, w.reached, w.error, m);
  m["step_per_cycle"] = stepJson(w.command);
  m["plans"] = w.plans;
  nlohmann::json attempts = nlohmann::json::array();
  for (const GoalAttempt& a : w.attempts)
    attempts.push_back({{"step_per_cycle", stepJson(a.command)}, {"model_of_step", stepJson(a.model_step)}, {"reached", poseJson(a.reached)},
                        {"goal_error", errorJson(a.error)}, {"seconds", a.seconds}});
  m["attempts"] = attempts;
  m["duration_s"] = o.windows * o.ticks_per_window / o.tick_hz;
}
}  // namespace

PlannedWalk planRobotWalk(const LoadedRobot& robot, const TrainedModel& model, const WalkOptions& options,
                          const std::string& model_path, const std::function<void(int window, int iteration)>& progress,
                          const std::optional<GroundPose>& goal, const GoalTolerance& tolerance) {
  WalkModels models(model, model_path);
  return planRobotWalk(robot, models, options, progress, goal, tolerance);
}

PlannedWalk planRobotWalk(const LoadedRobot& robot, WalkModels& models, const WalkOptions& options,
                          const std::function<void(int window, int iteration)>& progress, const std::optional<GroundPose>& goal,
                          const GoalTolerance& tolerance) {
  PlannedWalk w;
  const FeatureVector start = walkStartFeatures(robot, options.ground);
  std::string model_path = models.pathOf(options.command, options.ground);
  if (goal) {
    const auto model_of = [&](const StepCommand& step) -> const TrainedModel& { return models.of(step, options.ground); };
    w.goal = planWalkToGoal(model_of, robot.model, robot.config, start, options, *goal, tolerance, [&](int plan, int window, int it) {
      if (progress) progress(plan * options.windows + window, it);
    });
    w.plan = w.goal->plan;
    w.geometry = w.goal->geometry;
    model_path = models.pathOf(w.goal->model_step, options.ground);
  } else {
    w.plan = planWalk(models.of(options.command, options.ground), robot.model, start, options, progress);
    w.geometry = judgePlan(robot.model, robot.config, w.plan, options.tick_hz, options.ground);
  }
  const WalkGeometry& g = w.geometry;
  w.trajectory = walkTrajectory(robot.model, robot.config, w.plan, g, options.tick_hz, options.ground);
  nlohmann::json& m = w.metrics;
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
  m["plan_seconds"] = w.plan.seconds;
  m["iterations"] = w.plan.iterations_per_window;
  m["loss_per_window"] = w.plan.loss_per_window;
  m["loss_terms"] = nlohmann::json::parse(lossTermsJson(w.plan));
  m["windows"] = options.windows;
  m["window_ticks"] = options.ticks_per_window;
  if (options.knot_ticks > 1) m["knot_ticks"] = options.knot_ticks;
  if (options.command.forward_m != robot.config.step_length) m["commanded_step_length_m"] = options.command.forward_m;
  m["ticks"] = w.plan.ticks.size();
  m["model"] = model_path;
  m["robot"] = robot.config.name;
  if (!options.ground.flat())
    m["ground"] = groundJson(options.ground);
  if (goal) addGoalMetrics(*goal, *w.goal, options, m);
  return w;
}

void writeWalkFiles(const PlannedWalk& walk, const std::string& dir, bool replace_dir) {
  const std::string target = replace_dir ? dir + ".tmp" : dir;
  if (replace_dir) std::filesystem::remove_all(target);
  ensureDirectory(target);
  writeTrajectoryCsv(target + "/trajectory.csv", walk.trajectory);
  writeFileAtomically(target + "/metrics.json", [&](std::ostream& out) { out << walk.metrics.dump(2) << '\n'; }, false);
  if (!replace_dir) return;
  std::filesystem::remove_all(dir);
  std::filesystem::rename(target, dir);
}

}  // namespace lw::app
