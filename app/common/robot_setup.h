// The robot every command loads: flags --robot and --config, the search path of METHOD.md,
// and one clear error line when the description or the config cannot be found.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "robot_config.h"
#include "robot_model.h"

namespace lw::app {

struct RobotOptions {
  std::string robot_dir;
  std::string config_path;
  void addFlags(CLI::App& command);
};

struct LoadedRobot {
  RobotConfig config;
  RobotModel model;
};

LoadedRobot loadRobot(const RobotOptions& options);

}  // namespace lw::app
