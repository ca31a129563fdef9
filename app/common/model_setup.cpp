#include "model_setup.h"

namespace lw::app {

void ModelOptions::addFlags(CLI::App& command) {
  command.add_option("--model", path, "Model file from `latentwalk train` (default: the robot's shipped model, assets/models/<robot>.lwmodel)");
}

TrainedModel loadModel(const ModelOptions& options, const RobotConfig& robot) {
  return readModel(options.resolved(robot), robot.hash);
}

}  // namespace lw::app
