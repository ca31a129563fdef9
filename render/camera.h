// The orbit camera: a target point, yaw and pitch about it, a distance; orbit, pan, zoom, and
// named presets (front, side, top, three-quarter). World frame is z up (REP-103).
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "robot_config.h"

namespace lw::render {

struct OrbitCamera {
  Eigen::Vector3d target{0.0, 0.0, 0.3};
  double yaw = 0.7;     // rad, about world z; 0 looks along -x from the +x side
  double pitch = 0.35;  // rad above the horizon
  double distance = 2.4;
  double fov_y = 0.75;  // rad
  double near_plane = 0.05, far_plane = 50.0;

  Eigen::Vector3d eye() const;
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(double aspect) const;
  void orbit(double d_yaw, double d_pitch);
  void pan(double dx, double dy);  // in units of the view height at the target
  void zoom(double factor);        // distance *= factor
};

const std::vector<std::string>& cameraPresetNames();
// Throws std::invalid_argument naming the presets for an unknown name. `scale` multiplies
// the preset's distance (framingScale of the robot).
OrbitCamera cameraPreset(const std::string& name, const Eigen::Vector3d& target = Eigen::Vector3d(0, 0, 0.3), double scale = 1.0);

// How large the robot is against ANYmal C, whose framing the presets were made for: its
// nominal fore-aft foot spread plus its highest body (0.36 + 0.56 m on ANYmal C). Camera
// distances and the height looked at scale with it.
double framingScale(const lw::RobotConfig& config);

}  // namespace lw::render
