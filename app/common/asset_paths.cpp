#include "asset_paths.h"

#include <cstdlib>
#include <sstream>

namespace lw::app {

std::string assetsDirectory() {
  if (const char* env = std::getenv("LATENTWALK_ASSETS"); env && *env) return env;
  return std::string(LATENTWALK_SOURCE_DIR) + "/assets";
}

std::vector<std::string> robotPackageFolders() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("LATENTWALK_ROBOT_PATH"); env && *env) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) out.push_back(item);
  }
  out.push_back(assetsDirectory());
  out.push_back(std::string(LATENTWALK_SOURCE_DIR) + "/../shared");
  out.push_back("../shared");
  return out;
}

std::string shippedModelPath(const std::string& robot_name) { return assetsDirectory() + "/models/" + robot_name + ".lwmodel"; }

std::string shaderDirectory() { return assetsDirectory() + "/shaders"; }

}  // namespace lw::app
