// RobotConfig: LatentWalk's own numbers for ANYmal C (limits, friction, sampling ranges),
// read from assets/robot_config.json. Not the URDF: geometry and masses live in RobotModel.
#pragma once
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lw {

struct RobotConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RobotConfig {
  std::string urdf_relative_path = "urdf/anymal.urdf";
  double friction_coefficient = 0.5;
  double torque_limit_nm = 80.0;
  double velocity_limit_paper = 12.0;
  double velocity_limit_urdf = 7.5;
  double gravity = 9.81;
  double foot_radius = 0.03;
  std::array<double, 2> haa_limits{-0.6, 0.6};
  std::array<double, 2> hfe_limits{-1.5, 1.5};
  std::array<double, 2> kfe_magnitude_limits{0.1, 2.7};
  double min_knee_height = 0.05;
  double nominal_foot_x = 0.36;
  double nominal_foot_y = 0.28;
  double step_length = 0.14;
  double foot_noise = 0.01;
  double com_range_x = 0.12;
  double com_range_y = 0.10;
  std::array<double, 2> body_height_range{0.45, 0.56};
  double body_attitude_range = 0.1;
  std::vector<double> swing_heights{0.0, 0.04, 0.08, 0.12};
  std::vector<std::pair<std::string, std::string>> self_collision_excluded_pairs;
  // FNV-1a over the canonical dump of every value: models and datasets record it.
  std::uint64_t hash = 0;
};

// Reads and validates the config; throws RobotConfigError with one line naming the problem.
RobotConfig loadRobotConfig(const std::string& path);
RobotConfig parseRobotConfig(const std::string& json_text, const std::string& origin);
// The default config file: $LATENTWALK_ASSETS/robot_config.json or the source tree's assets/.
std::string defaultRobotConfigPath();
std::string assetsDirectory();

}  // namespace lw
