// Where a robot's description lives: the search path of METHOD.md (--robot DIR,
// LATENTWALK_ROBOT_PATH, assets/<package>, ../shared/<package>), <package> being the config's
// description_package (anymal_c_simple_description for ANYmal C).
#pragma once
#include <string>
#include <vector>

#include "robot_config.h"

namespace lw {

// Candidate directories in search order (existing or not), for messages and tests.
std::vector<std::string> robotSearchPath(const std::string& explicit_dir, const std::string& package_name);
// First candidate holding the config's URDF; throws RobotModelError with one line naming the
// repository to clone when there is none.
std::string findRobotPackage(const std::string& explicit_dir, const RobotConfig& config);

}  // namespace lw
