#include "test_support.h"

#include "robot_path.h"

namespace lw::test {
const RobotConfig& robotConfig() {
  static const RobotConfig config = loadRobotConfig(defaultRobotConfigPath());
  return config;
}
const RobotModel& robotModel() {
  static const RobotModel model = [] {
    const std::string package = findRobotPackage("", robotConfig().urdf_relative_path);
    return loadRobotModel(package + "/" + robotConfig().urdf_relative_path, package, robotConfig());
  }();
  return model;
}
}  // namespace lw::test
