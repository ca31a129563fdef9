// Where the ANYmal C description lives: the search path of METHOD.md (--robot DIR,
// LATENTWALK_ROBOT_PATH, assets/anymal_c_simple_description, ../shared/...).
#pragma once
#include <string>
#include <vector>

namespace lw {

inline constexpr const char* kRobotPackageName = "anymal_c_simple_description";
inline constexpr const char* kRobotRepository = "https://github.com/ANYbotics/anymal_c_simple_description";

// Candidate directories in search order (existing or not), for messages and tests.
std::vector<std::string> robotSearchPath(const std::string& explicit_dir);
// First candidate holding `urdf_relative_path`; throws RobotModelError with one line naming
// the repository to clone when there is none.
std::string findRobotPackage(const std::string& explicit_dir, const std::string& urdf_relative_path);

}  // namespace lw
