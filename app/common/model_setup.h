// The model every command loads: --model, else the default model in assets/models/, with one
// clear error line when it is missing, corrupt or made for another robot config.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "dataset.h"
#include "asset_paths.h"
#include "model_file.h"
#include "robot_config.h"

namespace lw::app {

struct ModelOptions {
  std::string path;  // empty: the robot's shipped model, assets/models/<robot>.lwmodel
  void addFlags(CLI::App& command);
  std::string resolved(const RobotConfig& robot) const { return path.empty() ? shippedModelPath(robot.name) : path; }
};

// The model, refused with one line when it was trained for another robot config.
TrainedModel loadModel(const ModelOptions& options, const RobotConfig& robot);
// readModel for `robot`; a model of another known robot's config is refused naming that robot.
TrainedModel readModelFor(const std::string& path, const RobotConfig& robot);

// The dataset at `path`, refused with one line (DatasetError) when it was generated for another
// robot config.
// Why the dataset read from `path` does not fit `robot` (naming the robot it was made for), or "".
std::string datasetRobotMismatch(const Dataset& data, const RobotConfig& robot, const std::string& path);
Dataset loadDatasetFor(const std::string& path, const RobotConfig& robot);

}  // namespace lw::app
