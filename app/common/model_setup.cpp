#include "model_setup.h"

namespace lw::app {

void ModelOptions::addFlags(CLI::App& command) {
  command.add_option("--model", path, "Model file from `latentwalk train` (default: the robot's shipped model, assets/models/<robot>.lwmodel)");
}

TrainedModel loadModel(const ModelOptions& options, const RobotConfig& robot) {
  return readModel(options.resolved(robot), robot.hash);
}

Dataset loadDatasetFor(const std::string& path, const RobotConfig& robot) {
  Dataset data = readDataset(path);
  if (data.config_hash != robot.hash)
    throw DatasetError("'" + path + "' was generated for another robot config; regenerate it with `latentwalk generate`");
  return data;
}

}  // namespace lw::app
