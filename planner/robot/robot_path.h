// Where a robot's description lives: the search path of docs/method.md (--robot DIR, else each
// folder the app passes: LATENTWALK_ROBOT_PATH, assets/, ../shared/, as the folder itself or its
// <package>), <package> being the config's description_package (anymal_c_simple_description
// for ANYmal C).
#pragma once
#include <string>
#include <vector>

#include "robot_config.h"

namespace lw {

// The ROS package a description folder holds: the <name> of its package.xml, else the folder's
// own name.
std::string descriptionPackageName(const std::string& dir);

// Candidate directories in search order (existing or not), for messages and tests: the explicit
// directory alone when given, else each folder and its <package> subfolder.
std::vector<std::string> robotSearchPath(const std::string& explicit_dir, const std::string& package_name,
                                         const std::vector<std::string>& folders);
// First candidate holding the config's URDF; throws RobotModelError with one line naming the
// repository to clone when there is none. A search-path folder that is itself a package counts
// only when it is the config's package (ANYmal B and C share urdf/anymal.urdf); an explicit
// --robot DIR is taken as the user's word.
std::string findRobotPackage(const std::string& explicit_dir, const RobotConfig& config, const std::vector<std::string>& folders);

}  // namespace lw
