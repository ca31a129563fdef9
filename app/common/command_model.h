// A model for one command, made on demand (docs/experiments.md "One model per slope" and "Walking
// to a goal"): the shipped model knows the level, straight walk at the robot config's step; a
// walk on another ground, turning, stepping sideways or with another step takes a model trained
// on that one ground and step. It is generated and trained with the default settings (about 25 s
// on 2 cores) the first time and kept in a cache folder under a name that says what it knows.
// Wiring of planner/data and planner/learning; no algorithm lives here.
#pragma once
#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "ground_plane.h"
#include "robot_setup.h"
#include "sampling.h"
#include "stance.h"
#include "training.h"
#include "walk_goal.h"
#include "walk_planner.h"

namespace lw::app {

struct CommandModelOptions {
  std::string cache_dir = "out/models";
  int samples = 88000;  // `generate`'s default
  int epochs = 25;      // `train`'s default
  std::uint64_t seed = 1;
  int threads = 2;
  // Called before a model is made (its path), and as it is made: stage "generate" (samples) or
  // "train" (batches over all epochs).
  std::function<void(const std::string& path)> on_make;
  std::function<void(const char* stage, long done, long total)> progress;
  const std::atomic<bool>* cancel = nullptr;
  // --model-cache, --model-samples, --model-epochs (`walk`, the studio).
  void addFlags(CLI::App& command);
};

// What a model of `step` on `ground` is trained on: the step exactly (a forward step under 1 cm:
// 0-2 cm, as the measured turn's model), the ground exactly; the config's straight step on level
// ground gives DrawRanges{} (the shipped model's, the paper's dataset).
DrawRanges commandRanges(const RobotConfig& config, const StepCommand& step, const GroundPlane& ground);
inline bool shippedModelKnows(const DrawRanges& r) { return !r.sloped() && r.step_length_min == 0 && r.step_length_max == 0 &&
                                                            r.lateral_min == 0 && r.lateral_max == 0 && r.yaw_min_rad == 0 && r.yaw_max_rad == 0; }

// The step a walk with `options` plans first: the goal's (stepTowards over its cycles), else the command.
StepCommand firstStepOfWalk(const WalkOptions& options, const std::optional<GroundPose>& goal);

// The ranges of the model a walk with `options` (its command and ground, through applyRobotToWalk
// and resolveWalkTarget) towards `goal` needs, or nullopt when the shipped model knows it.
std::optional<DrawRanges> walkCommandRanges(const RobotConfig& config, const WalkOptions& options, const std::optional<GroundPose>& goal);

// The cache file of the model of `ranges`: <cache>/<robot>-<what it knows>-<hash>.lwmodel, the
// hash over the robot config and every setting that changes the model.
std::string commandModelPath(const CommandModelOptions& options, const RobotConfig& config, const DrawRanges& ranges);

// The path of the model of `ranges`, generated and trained first (and written atomically) when the
// cache does not hold it. Throws what generate and train throw.
std::string ensureCommandModel(const LoadedRobot& robot, const DrawRanges& ranges, const CommandModelOptions& options);

// The models a walk plans its steps with: one model for every step (--model, a Python Model), or
// a model per step: the shipped model where it knows the step and the ground, else the step's
// own from the cache (made there first), each read once. A re-aimed step (planWalkToGoal) asks
// again and gets the model of the re-aimed step (a re-aim that came out no closer is retried with
// the closest plan's model, which it keeps). Used from one thread.
class WalkModels {
 public:
  WalkModels(const TrainedModel& model, std::string path) : fixed_(&model), fixed_path_(std::move(path)) {}
  WalkModels(const LoadedRobot& robot, CommandModelOptions options) : robot_(&robot), options_(std::move(options)) {}
  const TrainedModel& of(const StepCommand& step, const GroundPlane& ground);
  std::string pathOf(const StepCommand& step, const GroundPlane& ground) const;

 private:
  const TrainedModel* fixed_ = nullptr;
  std::string fixed_path_;
  const LoadedRobot* robot_ = nullptr;
  CommandModelOptions options_;
  std::map<std::string, std::unique_ptr<const TrainedModel>> read_;
};

}  // namespace lw::app
