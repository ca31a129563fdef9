#include "robot_setup.h"

#include <algorithm>
#include <filesystem>

#include "asset_paths.h"
#include "physics_simulation.h"
#include "robot_path.h"

namespace lw::app {
namespace {
// The known config that describes a folder: first one whose description_package is the
// folder's package (package.xml <name>, else the folder's name), then one whose package the
// folder contains. Refused when none or several match, with one line saying what to pass.
std::string configForFolder(const std::string& dir) {
  std::error_code ec;
  const std::string package = descriptionPackageName(dir);
  std::vector<std::string> exact, contained;
  for (const std::string& name : knownRobots(assetsDirectory())) {
    RobotConfig c;
    try {
      c = loadRobotConfig(robotConfigPath(assetsDirectory(), name));
    } catch (const RobotConfigError&) {
      continue;  // a broken config of another robot does not stand in the way
    }
    if (c.description_package == package) exact.push_back(name);
    else if (std::filesystem::is_directory(dir + "/" + c.description_package, ec)) contained.push_back(name);
  }
  const std::vector<std::string>& found = exact.empty() ? contained : exact;
  if (found.size() == 1) return robotConfigPath(assetsDirectory(), found.front());
  std::string names;
  for (const std::string& n : found) names += (names.empty() ? "" : ", ") + n;
  if (found.empty())
    throw RobotConfigError("no config in assets/robots/ describes '" + dir + "' (package '" + package +
                           "'): pass --robot NAME, or write a config (docs/robots.md) and pass --config FILE");
  throw RobotConfigError("'" + dir + "' holds the descriptions of several robots (" + names + "): pass --robot NAME");
}
}  // namespace

void RobotOptions::addFlags(CLI::App& command) {
  std::string known;
  for (const std::string& n : knownRobots(assetsDirectory())) known += (known.empty() ? "" : ", ") + n;
  command.add_option("--robot", robot,
                     "Robot: a name in assets/robots/ (" + known + "; default anymal_c) or the directory of its description "
                     "(else found in $LATENTWALK_ROBOT_PATH, assets/<package>, ../shared/<package>)");
  command.add_option("--config", config_path, "Robot config JSON (default: assets/robots/<robot>.json; docs/robots.md)");
}

LoadedRobot loadRobot(const RobotOptions& options) {
  std::string config_path = options.config_path, dir;
  const std::string robot = options.robot.empty() ? kDefaultRobot : options.robot;
  const std::vector<std::string> known = knownRobots(assetsDirectory());
  std::error_code ec;
  if (std::find(known.begin(), known.end(), robot) == known.end() && std::filesystem::is_directory(robot, ec)) {
    dir = robot;  // a description folder
    if (config_path.empty()) config_path = configForFolder(dir);
  } else if (config_path.empty()) {
    config_path = robotConfigPath(assetsDirectory(), robot);  // a name; unknown names get one line listing the known ones
  }
  RobotConfig config = loadRobotConfig(config_path);
  // Its stance tracker defaults name settings of the physics layer's table: checked here, so that
  // a typo is one error naming the file when the robot loads, not a failure after hours of work.
  try {
    simulationOptionsFor(config);
  } catch (const std::invalid_argument& e) {
    throw RobotConfigError(config_path + ": " + e.what());
  }
  if (dir.empty() && options.config_path.empty() && config.name != robot)
    throw RobotConfigError(config_path + " says \"robot\": \"" + config.name + "\"; a config's robot must be its file name");
  // A name and a config file for another robot: say so rather than pick one (the shipped model
  // is chosen by the config's name).
  if (dir.empty() && !options.robot.empty() && !options.config_path.empty() && config.name != options.robot)
    throw RobotConfigError("--robot " + options.robot + " and --config " + options.config_path + " (robot '" + config.name +
                           "') name different robots");
  const std::string package = findRobotPackage(dir, config, robotPackageFolders());
  RobotModel model = loadRobotModel(package + "/" + config.urdf_relative_path, package, config);
  return {std::move(config), std::move(model)};
}

}  // namespace lw::app
