// The model every command loads: --model, else the default model in assets/models/, with one
// clear error line when it is missing, corrupt or made for another robot config.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "model_file.h"

namespace lw::app {

struct ModelOptions {
  std::string path;  // empty: assets/models/default.lwmodel
  void addFlags(CLI::App& command);
  std::string resolved() const { return path.empty() ? defaultModelPath() : path; }
};

TrainedModel loadModel(const ModelOptions& options, std::uint64_t robot_config_hash);

}  // namespace lw::app
