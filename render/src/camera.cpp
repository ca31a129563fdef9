#include "camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lw::render {

Eigen::Vector3d OrbitCamera::eye() const {
  return target + distance * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

Eigen::Matrix4f OrbitCamera::view() const {
  const Eigen::Vector3d e = eye();
  const Eigen::Vector3d f = (target - e).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(f.dot(up)) > 0.999) up = Eigen::Vector3d(-std::cos(yaw), -std::sin(yaw), 0);
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.block<1, 3>(0, 0) = s.transpose();
  v.block<1, 3>(1, 0) = u.transpose();
  v.block<1, 3>(2, 0) = -f.transpose();
  v(0, 3) = -s.dot(e);
  v(1, 3) = -u.dot(e);
  v(2, 3) = f.dot(e);
  return v.cast<float>();
}

Eigen::Matrix4f OrbitCamera::projection(double aspect) const {
  const double t = 1.0 / std::tan(fov_y / 2);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = -(far_plane + near_plane) / (far_plane - near_plane);
  p(2, 3) = -2 * far_plane * near_plane / (far_plane - near_plane);
  p(3, 2) = -1;
  return p.cast<float>();
}

void OrbitCamera::orbit(double d_yaw, double d_pitch) {
  yaw += d_yaw;
  pitch = std::clamp(pitch + d_pitch, -1.45, 1.55);
}

void OrbitCamera::pan(double dx, double dy) {
  const Eigen::Vector3d f = (target - eye()).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  const double scale = 2 * distance * std::tan(fov_y / 2);
  target += scale * (-dx * s + dy * u);
}

void OrbitCamera::zoom(double factor) { distance = std::clamp(distance * factor, 0.3, 30.0); }

const std::vector<std::string>& cameraPresetNames() {
  static const std::vector<std::string> names{"three-quarter", "front", "side", "top"};
  return names;
}

double framingScale(const lw::RobotConfig& config) {
  return (config.nominal_foot_x + config.body_height_range[1]) / (0.36 + 0.56);
}

OrbitCamera cameraPreset(const std::string& name, const Eigen::Vector3d& target, double scale) {
  OrbitCamera c;
  c.target = target;
  if (name == "three-quarter") {
    c.yaw = 0.75, c.pitch = 0.38, c.distance = 2.3;
  } else if (name == "front") {
    c.yaw = 0.0, c.pitch = 0.12, c.distance = 2.2;
  } else if (name == "side") {
    c.yaw = 1.5707963267948966, c.pitch = 0.12, c.distance = 2.3;
  } else if (name == "top") {
    c.yaw = 0.0, c.pitch = 1.55, c.distance = 2.4;
  } else {
    std::string known;
    for (const auto& n : cameraPresetNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown camera '" + name + "' (known: " + known + ")");
  }
  c.distance *= scale;
  return c;
}

}  // namespace lw::render
