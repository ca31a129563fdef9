// The walk every front end plans (`latentwalk walk`, the Python module): the walk options with
// the robot's own step length, footprint and clearance, the start pose, the judged plan as a
// trajectory and metrics.json. Wiring of planner/walk; no algorithm lives here.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "command_model.h"
#include "robot_setup.h"
#include "trajectory_io.h"
#include "walk_evaluation.h"
#include "walk_goal.h"
#include "walk_planner.h"

namespace lw::app {

// What a user may leave to the robot config: a value given wins over the config's.
struct WalkFromConfig {
  std::optional<double> clearance;       // else half the config's highest swing height
  std::optional<double> support_weight;  // else the config's walk_support_weight
  std::optional<double> step_length;     // else the config's step_length (a model trained on a step range walks others)
};

// Fills what comes from the robot config: step length, nominal foot x, the clearance and the
// support weight (each unless `given`). `plain` switches off every term beyond the paper's.
void applyRobotToWalk(WalkOptions& options, const RobotConfig& config, bool plain = false, const WalkFromConfig& given = {});

// The walk's start: the standing pose of stance 0 (on `ground`, turned onto it). Throws
// std::runtime_error when unreachable.
FeatureVector walkStartFeatures(const LoadedRobot& robot, const GroundPlane& ground = {});

// A ground from a front end's degrees: {} level, {pitch} or {pitch, roll}.
GroundPlane groundFromDegrees(const std::vector<double>& pitch_roll_deg);
// The record metrics.json and sim.json keep of a ground: {"pitch_deg", "roll_deg"}, as
// groundOfWalk reads it back.
nlohmann::json groundJson(const GroundPlane& ground);
// The ground a walk was planned (or simulated) on: the "ground" of `record` (metrics.json, or
// sim.json) beside `csv`, else level.
GroundPlane groundOfWalk(const std::string& csv, const std::string& record = "metrics.json");
// The robot a walk's CSV belongs to: the one `options` name, else the one `record` beside the
// CSV names ("robot"), else ANYmal C. Throws std::runtime_error when the record names another
// robot than the one loaded (a Go1 plan tracked or drawn as ANYmal C).
LoadedRobot loadRobotOfWalk(RobotOptions options, const std::string& csv, const std::string& record = "metrics.json");

// Where a front end points a walk (`walk --goal / --velocity / --duration`, plan_walk(goal=...)):
// a goal pose in the start's frame, or a velocity (m/s, m/s, rad/s) held for the duration; a
// duration (s) sets the windows (of options.ticks_per_window, 2 s by default), else a goal takes
// the fewest windows within options.step_limits (the robot config's). Neither goal nor velocity:
// the straight walk at the config's step.
// With pick_cadence (the user gave no window length) a goal or velocity with a duration whose
// step per cycle at the default 2 s windows passes options.step_limits' forward length is walked
// at kLongStepWindowTicks a window (a velocity's goal then over those windows' time): a faster
// cadence for a longer step (docs/experiments.md, "TOWR's goal at its cadence"); not past 100
// such windows (150 s).
struct WalkTarget {
  std::optional<GroundPose> goal;
  std::optional<GroundPose> velocity;
  std::optional<double> duration_s;
  bool pick_cadence = false;
};
constexpr int kLongStepWindowTicks = 300;  // 1.5 s at 200 Hz
// Sets options.windows from the target and returns the goal to plan towards (nullopt: none).
// Throws std::invalid_argument on a velocity without a duration, both a goal and a velocity, a
// non-finite value, a duration outside half a window..100 windows (1..200 s at 2 s), and a goal
// whose step per cycle passes twice options.step_limits (or that no constant twist reaches).
std::optional<GroundPose> resolveWalkTarget(const WalkTarget& target, WalkOptions& options);

// The goal a walk was planned towards: the "goal" of the metrics.json beside `csv`, else nullopt.
std::optional<GroundPose> goalOfWalk(const std::string& csv);

// The record metrics.json and sim.json keep of a walk to a goal: "goal", "reached", "goal_error".
void addGoalRecord(const GroundPose& goal, const GroundPose& reached, const GoalError& error, nlohmann::json& record);

struct PlannedWalk {
  WalkPlan plan;
  WalkGeometry geometry;
  Trajectory trajectory;  // trajectory.csv's ticks
  nlohmann::json metrics;  // metrics.json
  std::optional<GoalWalk> goal;  // with a goal: the step it was planned with, the pose reached, the error
};

// Plans, judges and records a walk from the standing pose; `model_path` is written into the
// metrics. The options must have been through applyRobotToWalk.
// With a goal, the plan is planWalkToGoal's (its re-aimed plans count on in `progress`'s windows:
// plan p's window w is p * windows + w), and metrics.json gains the goal, the step per cycle, the
// pose reached, the error and every plan made (attempts).
// With WalkModels, each plan's step is planned with its model (a re-aimed step with the model of
// that step, or, retried after it came out no closer, with the closest plan's model), and
// metrics.json names the model of the plan kept.
PlannedWalk planRobotWalk(const LoadedRobot& robot, WalkModels& models, const WalkOptions& options,
                          const std::function<void(int window, int iteration)>& progress = {},
                          const std::optional<GroundPose>& goal = std::nullopt, const GoalTolerance& tolerance = {});
PlannedWalk planRobotWalk(const LoadedRobot& robot, const TrainedModel& model, const WalkOptions& options,
                          const std::string& model_path, const std::function<void(int window, int iteration)>& progress = {},
                          const std::optional<GroundPose>& goal = std::nullopt, const GoalTolerance& tolerance = {});

// trajectory.csv and metrics.json in `dir` (made if absent), each written to a temporary file and
// renamed. With `replace_dir` the pair goes into a fresh folder that then replaces `dir` whole,
// so that a new trajectory never sits beside an old walk's metrics (for a folder that holds
// nothing else: the studio's).
void writeWalkFiles(const PlannedWalk& walk, const std::string& dir, bool replace_dir = false);

}  // namespace lw::app
