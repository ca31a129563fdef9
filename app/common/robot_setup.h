// The robot every command loads: --robot NAME (a config in assets/robots/) or DIR (a
// description folder, matched to its config by package name), --config FILE, the search path
// of docs/method.md, and one clear error line when the description or the config cannot be found.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "robot_config.h"
#include "robot_model.h"

namespace lw::app {

struct RobotOptions {
  std::string robot;        // a name in assets/robots/ or a description folder; "" = anymal_c
  std::string config_path;  // overrides the config the name or folder selects
  void addFlags(CLI::App& command);
};

struct LoadedRobot {
  RobotConfig config;
  RobotModel model;
};

LoadedRobot loadRobot(const RobotOptions& options);

}  // namespace lw::app
