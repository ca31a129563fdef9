#include "robot_setup.h"

#include "robot_path.h"

namespace lw::app {

void RobotOptions::addFlags(CLI::App& command) {
  command.add_option("--robot", robot_dir,
                     "Directory of anymal_c_simple_description (default: $LATENTWALK_ROBOT_PATH, "
                     "assets/anymal_c_simple_description, ../shared/anymal_c_simple_description)");
  command.add_option("--config", config_path, "Robot config JSON (default: assets/robot_config.json)");
}

LoadedRobot loadRobot(const RobotOptions& options) {
  RobotConfig config = loadRobotConfig(options.config_path.empty() ? defaultRobotConfigPath() : options.config_path);
  const std::string package = findRobotPackage(options.robot_dir, config.urdf_relative_path);
  RobotModel model = loadRobotModel(package + "/" + config.urdf_relative_path, package, config);
  return {std::move(config), std::move(model)};
}

}  // namespace lw::app
