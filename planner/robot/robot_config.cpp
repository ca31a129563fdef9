#include "robot_config.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "hashing.h"

namespace lw {
namespace {
using nlohmann::json;

const json& entry(const json& root, const std::string& key, const std::string& origin) {
  if (!root.contains(key)) throw RobotConfigError(origin + ": missing entry '" + key + "'");
  const json& e = root.at(key);
  if (e.is_object() && e.contains("value")) return e.at("value");
  return e;
}

double number(const json& root, const std::string& key, const std::string& origin, double lo, double hi) {
  const json& v = entry(root, key, origin);
  if (!v.is_number()) throw RobotConfigError(origin + ": '" + key + "' must be a number");
  double x = v.get<double>();
  if (!(x >= lo && x <= hi))
    throw RobotConfigError(origin + ": '" + key + "' = " + std::to_string(x) + " is outside [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::array<double, 2> range(const json& v, const std::string& key, const std::string& origin) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw RobotConfigError(origin + ": '" + key + "' must be a [low, high] pair of numbers");
  std::array<double, 2> r{v[0].get<double>(), v[1].get<double>()};
  if (!(r[0] < r[1])) throw RobotConfigError(origin + ": '" + key + "' has low >= high");
  return r;
}
}  // namespace

RobotConfig parseRobotConfig(const std::string& json_text, const std::string& origin) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for huge numbers
    throw RobotConfigError(origin + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!root.is_object()) throw RobotConfigError(origin + ": top level must be an object");
  if (!root.contains("format_version") || root["format_version"] != 1)
    throw RobotConfigError(origin + ": unsupported or missing format_version (expected 1)");
  RobotConfig c;
  try {
    const json& urdf = entry(root, "urdf_relative_path", origin);
    if (!urdf.is_string()) throw RobotConfigError(origin + ": 'urdf_relative_path' must be a string");
    c.urdf_relative_path = urdf.get<std::string>();
    c.friction_coefficient = number(root, "friction_coefficient", origin, 0.01, 5.0);
    c.torque_limit_nm = number(root, "torque_limit", origin, 0.1, 1e4);
    c.velocity_limit_paper = number(root, "velocity_limit_paper", origin, 0.01, 1e3);
    c.velocity_limit_urdf = number(root, "velocity_limit_urdf", origin, 0.01, 1e3);
    c.gravity = number(root, "gravity", origin, 0.1, 100.0);
    c.foot_radius = number(root, "foot_radius", origin, 0.0, 0.5);
    const json& limits = entry(root, "joint_limits", origin);
    if (!limits.is_object()) throw RobotConfigError(origin + ": 'joint_limits' must be an object");
    c.haa_limits = range(entry(limits, "HAA", origin), "joint_limits.HAA", origin);
    c.hfe_limits = range(entry(limits, "HFE", origin), "joint_limits.HFE", origin);
    c.kfe_magnitude_limits = range(entry(limits, "KFE_magnitude", origin), "joint_limits.KFE_magnitude", origin);
    if (c.kfe_magnitude_limits[0] < 0) throw RobotConfigError(origin + ": KFE_magnitude must be non-negative");
    const json& knee = entry(root, "knee_configuration", origin);
    if (knee != "X") throw RobotConfigError(origin + ": only the 'X' knee configuration is supported");
    c.min_knee_height = number(root, "min_knee_height", origin, -1.0, 1.0);
    c.nominal_foot_x = number(root, "nominal_foot_x", origin, 0.05, 1.0);
    c.nominal_foot_y = number(root, "nominal_foot_y", origin, 0.05, 1.0);
    c.step_length = number(root, "step_length", origin, 0.0, 0.5);
    c.foot_noise = number(root, "foot_noise", origin, 0.0, 0.1);
    c.com_range_x = number(root, "com_range_x", origin, 0.0, 0.5);
    c.com_range_y = number(root, "com_range_y", origin, 0.0, 0.5);
    c.body_height_range = range(entry(root, "body_height_range", origin), "body_height_range", origin);
    c.body_attitude_range = number(root, "body_attitude_range", origin, 0.0, 1.0);
    const json& swing = entry(root, "swing_heights", origin);
    if (!swing.is_array() || swing.empty()) throw RobotConfigError(origin + ": 'swing_heights' must be a non-empty array");
    c.swing_heights.clear();
    for (const json& h : swing) {
      if (!h.is_number() || h.get<double>() < 0 || h.get<double>() > 0.5)
        throw RobotConfigError(origin + ": 'swing_heights' entries must be numbers in [0, 0.5]");
      c.swing_heights.push_back(h.get<double>());
    }
    const json& pairs = entry(root, "self_collision_excluded_pairs", origin);
    if (!pairs.is_array()) throw RobotConfigError(origin + ": 'self_collision_excluded_pairs' must be an array");
    for (const json& p : pairs) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string())
        throw RobotConfigError(origin + ": each excluded pair must be two body names");
      c.self_collision_excluded_pairs.emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
    }
  } catch (const json::exception& e) {
    throw RobotConfigError(origin + ": " + e.what());
  }
  // Hash the values only (comments and sources may change without changing the robot).
  std::ostringstream canon;
  canon.precision(17);
  canon << c.urdf_relative_path << '|' << c.friction_coefficient << '|' << c.torque_limit_nm << '|'
        << c.velocity_limit_paper << '|' << c.velocity_limit_urdf << '|' << c.gravity << '|' << c.foot_radius;
  for (auto r : {c.haa_limits, c.hfe_limits, c.kfe_magnitude_limits, c.body_height_range}) canon << '|' << r[0] << ',' << r[1];
  canon << '|' << c.min_knee_height << '|' << c.nominal_foot_x << '|' << c.nominal_foot_y << '|' << c.step_length << '|'
        << c.foot_noise << '|' << c.com_range_x << '|' << c.com_range_y << '|' << c.body_attitude_range;
  for (double h : c.swing_heights) canon << '|' << h;
  for (auto& p : c.self_collision_excluded_pairs) canon << '|' << p.first << '-' << p.second;
  c.hash = fnv1a64(canon.str());
  return c;
}

RobotConfig loadRobotConfig(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RobotConfigError("cannot read robot config '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseRobotConfig(ss.str(), path);
}

std::string assetsDirectory() {
  if (const char* env = std::getenv("LATENTWALK_ASSETS"); env && *env) return env;
  return std::string(LATENTWALK_SOURCE_DIR) + "/assets";
}

std::string defaultRobotConfigPath() { return assetsDirectory() + "/robot_config.json"; }

}  // namespace lw
