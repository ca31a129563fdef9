#include "robot_path.h"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "robot_config.h"
#include "robot_model.h"

namespace lw {
namespace {
// A directory names the package itself or contains it (ROS_PACKAGE_PATH convention).
void addCandidates(std::vector<std::string>& out, const std::string& dir, const std::string& package_name) {
  if (dir.empty()) return;
  out.push_back(dir);
  out.push_back(dir + "/" + package_name);
}
}  // namespace

std::string descriptionPackageName(const std::string& dir) {
  std::ifstream in(dir + "/package.xml");
  if (in) {
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    static const std::regex name_tag("<name>\\s*([^<\\s]+)\\s*</name>");
    std::smatch m;
    if (std::regex_search(text, m, name_tag)) return m[1].str();
  }
  std::error_code ec;
  return std::filesystem::weakly_canonical(dir, ec).filename().string();
}

std::vector<std::string> robotSearchPath(const std::string& explicit_dir, const std::string& package_name,
                                         const std::vector<std::string>& folders) {
  std::vector<std::string> out;
  if (!explicit_dir.empty()) {
    addCandidates(out, explicit_dir, package_name);
    return out;  // an explicit --robot is the only place looked at
  }
  for (const std::string& folder : folders) addCandidates(out, folder, package_name);
  return out;
}

std::string findRobotPackage(const std::string& explicit_dir, const RobotConfig& config, const std::vector<std::string>& folders) {
  const std::string& urdf_relative_path = config.urdf_relative_path;
  const std::string suffix = "/" + config.description_package;
  for (const std::string& dir : robotSearchPath(explicit_dir, config.description_package, folders)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(dir + "/" + urdf_relative_path, ec)) continue;
    const bool named = dir.size() >= suffix.size() && dir.compare(dir.size() - suffix.size(), suffix.size(), suffix) == 0;
    if (explicit_dir.empty() && !named && descriptionPackageName(dir) != config.description_package) continue;
    return std::filesystem::weakly_canonical(dir, ec).string();
  }
  std::string where = explicit_dir.empty() ? "in LATENTWALK_ROBOT_PATH, assets/ or ../shared/" : "in '" + explicit_dir + "'";
  throw RobotModelError(config.display_name + " description (" + config.description_package + "/" + urdf_relative_path + ") not found " + where +
                        ": clone " + config.repository + " into assets/ or pass --robot DIR");
}

}  // namespace lw
