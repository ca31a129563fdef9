#include "robot_setup.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "robot_path.h"

namespace lw::app {
namespace {
// The <name> of a ROS package.xml in `dir`, or "".
std::string packageXmlName(const std::string& dir) {
  std::ifstream in(dir + "/package.xml");
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  std::smatch m;
  const std::string text = ss.str();
  static const std::regex name_tag("<name>\\s*([^<\\s]+)\\s*</name>");
  return std::regex_search(text, m, name_tag) ? m[1].str() : "";
}

// The known config whose description_package is the folder's name or its package.xml name.
std::string configForFolder(const std::string& dir) {
  std::error_code ec;
  const std::string base = std::filesystem::weakly_canonical(dir, ec).filename().string();
  const std::string package = packageXmlName(dir);
  for (const std::string& name : knownRobots()) {
    const RobotConfig c = loadRobotConfig(robotConfigPath(name));
    if (c.description_package == base || c.description_package == package) return robotConfigPath(name);
    if (std::filesystem::is_directory(dir + "/" + c.description_package, ec)) return robotConfigPath(name);
  }
  return defaultRobotConfigPath();  // an ANYmal C clone in a folder of another name
}
}  // namespace

void RobotOptions::addFlags(CLI::App& command) {
  std::string known;
  for (const std::string& n : knownRobots()) known += (known.empty() ? "" : ", ") + n;
  command.add_option("--robot", robot,
                     "Robot: a name in assets/robots/ (" + known + "; default anymal_c) or the directory of its description "
                     "(else found in $LATENTWALK_ROBOT_PATH, assets/<package>, ../shared/<package>)");
  command.add_option("--config", config_path, "Robot config JSON (default: assets/robots/<robot>.json; docs/robots.md)");
}

LoadedRobot loadRobot(const RobotOptions& options) {
  std::string config_path = options.config_path, dir;
  const std::string robot = options.robot.empty() ? kDefaultRobot : options.robot;
  const std::vector<std::string> known = knownRobots();
  std::error_code ec;
  if (std::find(known.begin(), known.end(), robot) == known.end() && std::filesystem::is_directory(robot, ec)) {
    dir = robot;  // a description folder
    if (config_path.empty()) config_path = configForFolder(dir);
  } else if (config_path.empty()) {
    config_path = robotConfigPath(robot);  // a name; unknown names get one line listing the known ones
  }
  RobotConfig config = loadRobotConfig(config_path);
  const std::string package = findRobotPackage(dir, config);
  RobotModel model = loadRobotModel(package + "/" + config.urdf_relative_path, package, config);
  return {std::move(config), std::move(model)};
}

}  // namespace lw::app
