// A walk pointed at a goal (the Walk issue): the goal as a pose on the ground in the start's
// frame, the constant step per gait cycle that reaches it (the SE(2) logarithm of the goal over
// the cycles), the number of windows a duration or the step limits ask for, the pose a judged
// walk reached, and the plan that re-aims its step from what the closest plan so far reached.
#pragma once
#include <functional>
#include <vector>

#include "walk_evaluation.h"
#include "walk_planner.h"

namespace lw {

// A pose on the ground: x forward, y left (m), yaw to the left (rad), in the start's frame.
struct GroundPose {
  double x = 0, y = 0, yaw = 0;
};

// One window is four stance transitions, two of the four swings of a gait cycle.
constexpr double kCyclesPerWindow = 0.5;

// The pose `cycles` repetitions of `step` reach (the SE(2) exponential of the twist), and the
// step whose `cycles` repetitions reach `goal` (its logarithm; cycles > 0). Throws
// std::invalid_argument for a goal no constant twist reaches (whole turns and a shift).
GroundPose poseAfterSteps(const StepCommand& step, double cycles);
StepCommand stepTowards(const GroundPose& goal, double cycles);

// The fewest windows in which `goal` stays within `limits` per cycle (at least 1, at most 100).
// A step more than twice its limit is refused by the front ends (walk_setup.h).
int windowsForGoal(const GroundPose& goal, const StepLimits& limits);

// The base's pose at the walk's last tick relative to its first, on the ground's plane; its yaw
// is the heading's change summed over the ticks (a walk may turn past half a turn).
GroundPose reachedPose(const WalkGeometry& geometry, const GroundPlane& ground = {});
GroundPose reachedPose(const std::vector<Eigen::Isometry3d>& base_in_world, const GroundPlane& ground = {});
// Where `goal` (in the frame of the base at `start`, on the ground) lies in the world: its point on
// the ground's plane and its heading along it (unit); the inverse of reachedPose.
struct GoalInWorld {
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), heading = Eigen::Vector3d::UnitX();
};
GoalInWorld goalInWorld(const Eigen::Isometry3d& start, const GroundPose& goal, const GroundPlane& ground = {});
// How far `reached` is from `goal`: the distance of their positions (m) and of their headings (rad).
struct GoalError {
  double position_m = 0, yaw_rad = 0;
};
GoalError goalError(const GroundPose& goal, const GroundPose& reached);

// One plan of a walk to a goal: the step it was planned with, the step whose model planned it,
// where it ended and how far off.
struct GoalAttempt {
  StepCommand command, model_step;
  GroundPose reached;
  GoalError error;
  double seconds = 0;
};
struct GoalWalk {
  WalkPlan plan;  // its seconds: of every plan made
  WalkGeometry geometry;
  StepCommand command;     // the step the returned plan was planned with
  StepCommand model_step;  // the step whose model planned it (ModelOfStep's argument)
  GroundPose reached;
  GoalError error;
  int plans = 0;
  std::vector<GoalAttempt> attempts;  // every plan made, in order (the returned one among them)
};
struct GoalTolerance {
  double position_m = 0.05, yaw_rad = 0.1;
  int replans = 4;  // ANYmal B's arc: 53 mm after two, 32 mm after four (docs/experiments.md)
};
// The model a step is planned with: one for every step, or a model of each step (a family of
// models, one per command: app/common/command_model.h), asked again for a re-aimed step (unless
// it is retried with the closest plan's model).
using ModelOfStep = std::function<const TrainedModel&(const StepCommand& step)>;
// A walk planned towards `goal` over options.windows windows: the first plan takes the step
// stepTowards(goal); when it misses by more than `tolerance`, the step is re-aimed (up to
// `replans` times) by what the plan fell short of per cycle (the best plan's step plus the wanted
// step minus the realised one, times a gain of 1 or less, within twice options.step_limits) and planned
// again; the closest plan wins.
// A re-aim that came out no closer with a model of its own step is planned again with the best
// plan's model (a family's model of another step may turn or step less than the model that came
// closest, asked for the re-aimed step); one that came out no closer with the best plan's model
// halves the next correction.
GoalWalk planWalkToGoal(const ModelOfStep& model_of, const RobotModel& robot, const RobotConfig& config, const FeatureVector& start,
                        const WalkOptions& options, const GroundPose& goal, const GoalTolerance& tolerance = {},
                        const std::function<void(int plan, int window, int iteration)>& progress = {});
GoalWalk planWalkToGoal(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config, const FeatureVector& start,
                        const WalkOptions& options, const GroundPose& goal, const GoalTolerance& tolerance = {},
                        const std::function<void(int plan, int window, int iteration)>& progress = {});

}  // namespace lw
