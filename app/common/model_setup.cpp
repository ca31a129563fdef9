#include "model_setup.h"

namespace lw::app {

void ModelOptions::addFlags(CLI::App& command) {
  command.add_option("--model", path, "Model file from `latentwalk train` (default: the robot's shipped model, assets/models/<robot>.lwmodel)");
}

TrainedModel readModelFor(const std::string& path, const RobotConfig& robot) {
  try {
    return readModel(path, robot.hash);
  } catch (const ModelRobotMismatch& e) {
    const std::string other = robotNamedByHash(assetsDirectory(), e.trained_for);
    if (other.empty()) throw;
    throw ModelFileError("'" + path + "' was trained for robot '" + other + "' (pass --robot " + other +
                         "), not the robot config loaded; retrain with `latentwalk train`");
  }
}

TrainedModel loadModel(const ModelOptions& options, const RobotConfig& robot) { return readModelFor(options.resolved(robot), robot); }

std::string datasetRobotMismatch(const Dataset& data, const RobotConfig& robot, const std::string& path) {
  if (data.config_hash == robot.hash) return "";
  const std::string other = robotNamedByHash(assetsDirectory(), data.config_hash);
  return "'" + path + "' was generated for " + (other.empty() ? "another robot config" : other) + ", not " + robot.name +
         " (regenerate it with `latentwalk generate --robot " + robot.name + "`)";
}

Dataset loadDatasetFor(const std::string& path, const RobotConfig& robot) {
  Dataset data = readDataset(path);
  if (const std::string mismatch = datasetRobotMismatch(data, robot, path); !mismatch.empty()) throw DatasetError(mismatch);
  return data;
}

}  // namespace lw::app
