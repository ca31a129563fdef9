#include "model_setup.h"

namespace lw::app {

void ModelOptions::addFlags(CLI::App& command) {
  command.add_option("--model", path, "Model file from `latentwalk train` (default: assets/models/default.lwmodel)");
}

TrainedModel loadModel(const ModelOptions& options, std::uint64_t robot_config_hash) {
  return readModel(options.resolved(), robot_config_hash);
}

}  // namespace lw::app
