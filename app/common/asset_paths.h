// Where the executables find what they read at run time: the assets folder (robot configs,
// shipped models, shaders, the paper's Table I) and the folders a robot description is looked
// for in (docs/method.md, "Robots"). The library takes these as arguments; only the app reads
// the environment or knows where the source tree is.
#pragma once
#include <string>
#include <vector>

namespace lw::app {

// $LATENTWALK_ASSETS, else the source tree's assets/.
std::string assetsDirectory();
// The folders searched for a robot's description package, in order: each entry of
// $LATENTWALK_ROBOT_PATH (':'-separated), assets/, the source tree's ../shared/ and ./../shared/.
std::vector<std::string> robotPackageFolders();
// A robot's shipped model: assets/models/<robot>.lwmodel (anymal_c.lwmodel, ...).
std::string shippedModelPath(const std::string& robot_name);
// The renderer's GLSL sources: assets/shaders.
std::string shaderDirectory();

}  // namespace lw::app
