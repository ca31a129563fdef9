#include "command_model.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "atomic_file.h"
#include "dataset.h"
#include "hashing.h"
#include "model_file.h"
#include "model_setup.h"
#include "training.h"

namespace lw::app {

void CommandModelOptions::addFlags(CLI::App& command) {
  command.add_option("--model-cache", cache_dir,
                     "Folder of the models made for a command (a slope, a turn, a sideways or another step) when --model is not given")
      ->capture_default_str();
  command.add_option("--model-samples", samples, "Poses of the dataset a command's model is made from")
      ->capture_default_str()->check(CLI::Range(64, 10000000));
  command.add_option("--model-epochs", epochs, "Training epochs of a command's model")->capture_default_str()->check(CLI::Range(1, 10000));
}

DrawRanges commandRanges(const RobotConfig& config, const StepCommand& step, const GroundPlane& ground) {
  DrawRanges r;
  if (std::abs(step.forward_m - config.step_length) > 1e-6) {
    const bool on_the_spot = std::abs(step.forward_m) < 0.01;
    r.step_length_min = on_the_spot ? 0.0 : step.forward_m;
    r.step_length_max = on_the_spot ? 0.02 : step.forward_m;
  }
  r.lateral_min = r.lateral_max = step.lateral_m;
  r.yaw_min_rad = r.yaw_max_rad = step.yaw_rad;
  r.pitch_min_rad = r.pitch_max_rad = ground.pitch_rad;
  r.roll_min_rad = r.roll_max_rad = ground.roll_rad;
  return r;
}

StepCommand firstStepOfWalk(const WalkOptions& o, const std::optional<GroundPose>& goal) {
  return goal ? stepTowards(*goal, o.windows * kCyclesPerWindow) : o.command;
}

std::optional<DrawRanges> walkCommandRanges(const RobotConfig& config, const WalkOptions& o, const std::optional<GroundPose>& goal) {
  const DrawRanges r = commandRanges(config, firstStepOfWalk(o, goal), o.ground);
  if (shippedModelKnows(r)) return std::nullopt;
  return r;
}

namespace {
// "step0.000-0.020-yaw30.0-pitch10.0": the parts of `r` that are not the shipped model's.
std::string describe(const DrawRanges& r) {
  std::string out;
  char part[96];
  const auto add = [&](const char* name, double lo, double hi, double scale, const char* format) {
    if (lo == 0 && hi == 0) return;
    if (lo == hi) std::snprintf(part, sizeof part, format, name, lo * scale);
    else std::snprintf(part, sizeof part, "%s%.3f..%.3f", name, lo * scale, hi * scale);
    out += (out.empty() ? "" : "-") + std::string(part);
  };
  add("step", r.step_length_min, r.step_length_max, 1.0, "%s%.3f");
  add("lateral", r.lateral_min, r.lateral_max, 1.0, "%s%.3f");
  add("yaw", r.yaw_min_rad, r.yaw_max_rad, 180.0 / M_PI, "%s%.1f");
  add("pitch", r.pitch_min_rad, r.pitch_max_rad, 180.0 / M_PI, "%s%.1f");
  add("roll", r.roll_min_rad, r.roll_max_rad, 180.0 / M_PI, "%s%.1f");
  return out.empty() ? "level" : out;
}
}  // namespace

std::string commandModelPath(const CommandModelOptions& o, const RobotConfig& config, const DrawRanges& r) {
  const double key[] = {r.step_length_min, r.step_length_max, r.lateral_min, r.lateral_max, r.yaw_min_rad, r.yaw_max_rad,
                        r.pitch_min_rad, r.pitch_max_rad, r.roll_min_rad, r.roll_max_rad, config.step_length,
                        double(o.samples), double(o.epochs), double(o.seed), double(kModelFormatVersion)};
  const std::uint64_t h = fnv1a64(key, sizeof key, config.hash);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
  return (std::filesystem::path(o.cache_dir) / (config.name + "-" + describe(r) + "-" + std::string(hex, 8) + ".lwmodel")).string();
}

std::string ensureCommandModel(const LoadedRobot& robot, const DrawRanges& ranges, const CommandModelOptions& o) {
  const std::string path = commandModelPath(o, robot.config, ranges);
  if (std::filesystem::exists(path)) return path;
  ensureDirectory(o.cache_dir);  // before the work: a cache that cannot be made fails at once ("": the working directory)
  if (o.on_make) o.on_make(path);
  GenerationOptions g;
  g.samples = o.samples;
  g.seed = o.seed;
  g.threads = o.threads;
  g.ranges = ranges;
  g.cancel = o.cancel;
  if (o.progress) g.progress = [&](int done, int total) { o.progress("generate", done, total); };
  const Dataset data = generateDataset(robot.model, robot.config, g);
  TrainOptions t;
  t.epochs = o.epochs;
  t.seed = o.seed;
  t.threads = o.threads;
  t.cancel = o.cancel;
  int epoch = 0;
  if (o.progress)
    t.on_batch = [&](int batch, int batches, const LatentLoss&) { o.progress("train", long(epoch) * batches + batch, long(o.epochs) * batches); };
  const TrainedModel model = trainModels(data, robot.config.hash, t, [&](const EpochReport&) { ++epoch; });
  writeModel(path, model);
  return path;
}

std::string WalkModels::pathOf(const StepCommand& step, const GroundPlane& ground) const {
  if (fixed_) return fixed_path_;
  const DrawRanges ranges = commandRanges(robot_->config, step, ground);
  return shippedModelKnows(ranges) ? shippedModelPath(robot_->config.name) : commandModelPath(options_, robot_->config, ranges);
}

const TrainedModel& WalkModels::of(const StepCommand& step, const GroundPlane& ground) {
  if (fixed_) return *fixed_;
  std::string path = pathOf(step, ground);
  auto& model = read_[path];
  if (!model) {
    const DrawRanges ranges = commandRanges(robot_->config, step, ground);
    if (!shippedModelKnows(ranges)) path = ensureCommandModel(*robot_, ranges, options_);
    model = std::make_unique<const TrainedModel>(readModelFor(path, robot_->config));
  }
  return *model;
}

}  // namespace lw::app
