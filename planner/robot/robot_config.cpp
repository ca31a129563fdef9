#include "robot_config.h"

#include <algorithm>
#include <cmath>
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

std::string text(const json& root, const std::string& key, const std::string& origin) {
  const json& v = entry(root, key, origin);
  if (!v.is_string() || v.get<std::string>().empty()) throw RobotConfigError(origin + ": '" + key + "' must be a non-empty string");
  return v.get<std::string>();
}

double sign(const json& v, const std::string& key, const std::string& origin) {
  if (!v.is_number() || std::abs(std::abs(v.get<double>()) - 1.0) > 0) throw RobotConfigError(origin + ": '" + key + "' must be -1 or 1");
  return v.get<double>();
}

RobotNaming parseNaming(const json& root, const std::string& origin) {
  RobotNaming n;
  const json& v = entry(root, "naming", origin);
  if (!v.is_object()) throw RobotConfigError(origin + ": 'naming' must be an object");
  n.root_link = text(v, "root_link", origin);
  const json& legs = entry(v, "legs", origin);
  const json& joints = entry(v, "joints", origin);
  if (!legs.is_object() || !joints.is_object()) throw RobotConfigError(origin + ": 'naming.legs' and 'naming.joints' must be objects");
  const char* leg_slots[] = {"LF", "RF", "LH", "RH"};
  const char* joint_slots[] = {"HAA", "HFE", "KFE"};
  for (int leg = 0; leg < 4; ++leg) n.legs[std::size_t(leg)] = text(legs, leg_slots[leg], origin + " naming.legs");
  for (int k = 0; k < 3; ++k) n.joints[std::size_t(k)] = text(joints, joint_slots[k], origin + " naming.joints");
  n.joint_pattern = text(v, "joint_pattern", origin);
  n.foot_pattern = text(v, "foot_pattern", origin);
  if (n.joint_pattern.find("{leg}") == std::string::npos || n.joint_pattern.find("{joint}") == std::string::npos)
    throw RobotConfigError(origin + ": 'naming.joint_pattern' must contain {leg} and {joint}");
  if (n.foot_pattern.find("{leg}") == std::string::npos) throw RobotConfigError(origin + ": 'naming.foot_pattern' must contain {leg}");
  // Twelve distinct joints and four distinct feet, whatever the patterns make of the names.
  std::vector<std::string> names;
  for (int leg = 0; leg < 4; ++leg) {
    for (int k = 0; k < 3; ++k) names.push_back(n.jointName(leg, k));
    names.push_back(n.footName(leg));
  }
  std::sort(names.begin(), names.end());
  if (const auto twin = std::adjacent_find(names.begin(), names.end()); twin != names.end())
    throw RobotConfigError(origin + ": the naming gives two slots the URDF name '" + *twin + "'");
  return n;
}

std::string substitute(std::string pattern, const std::string& key, const std::string& value) {
  for (auto at = pattern.find(key); at != std::string::npos; at = pattern.find(key, at + value.size()))
    pattern.replace(at, key.size(), value);
  return pattern;
}

std::array<double, 2> range(const json& v, const std::string& key, const std::string& origin) {
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    throw RobotConfigError(origin + ": '" + key + "' must be a [low, high] pair of numbers");
  std::array<double, 2> r{v[0].get<double>(), v[1].get<double>()};
  if (!(r[0] < r[1])) throw RobotConfigError(origin + ": '" + key + "' has low >= high");
  return r;
}

// The physics tracker's gains and thresholds (`tracking`).
TrackingConfig parseTracking(const json& root, const std::string& origin) {
  TrackingConfig t;
  const json& tracking = entry(root, "tracking", origin);
  if (!tracking.is_object()) throw RobotConfigError(origin + ": 'tracking' must be an object");
  const std::string where = origin + " tracking";
  t.swing_kp = number(tracking, "swing_kp", where, 0.0, 1e6);
  t.swing_kd = number(tracking, "swing_kd", where, 0.0, 1e4);
  t.standing_kp = number(tracking, "standing_kp", where, 0.0, 1e6);
  t.standing_kd = number(tracking, "standing_kd", where, 0.0, 1e4);
  t.contact_on_n = number(tracking, "contact_on_n", where, 0.0, 1e5);
  t.contact_off_n = number(tracking, "contact_off_n", where, 0.0, t.contact_on_n);
  if (!(t.contact_off_n < t.contact_on_n))
    throw RobotConfigError(where + ": 'contact_off_n' must be below 'contact_on_n' (the contact hysteresis)");
  t.fall_height_m = number(tracking, "fall_height_m", where, 0.0, 5.0);
  if (tracking.contains("stance_settings")) {
    const json& settings = tracking["stance_settings"];
    if (!settings.is_object()) throw RobotConfigError(where + ": 'stance_settings' must be an object");
    for (const auto& [key, value] : settings.items()) {
      const json& v = entry(settings, key, where);
      t.stance_settings.emplace_back(key, v.is_boolean() ? double(v.get<bool>()) : number(settings, key, where + " stance_settings", -1e9, 1e9));
    }
  }
  return t;
}

std::vector<std::pair<std::string, std::string>> parseExcludedPairs(const json& root, const std::string& origin) {
  std::vector<std::pair<std::string, std::string>> out;
  const json& pairs = entry(root, "self_collision_excluded_pairs", origin);
  if (!pairs.is_array()) throw RobotConfigError(origin + ": 'self_collision_excluded_pairs' must be an array");
  for (const json& p : pairs) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string())
      throw RobotConfigError(origin + ": each excluded pair must be two body names");
    out.emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
  }
  return out;
}

// Hashes the values only (comments and sources may change without changing the robot).
std::uint64_t configHash(const RobotConfig& c) {
  std::ostringstream canon;
  canon.precision(17);
  canon << c.name << '|' << c.description_package << '|' << c.urdf_relative_path << '|' << c.naming.root_link << '|'
        << c.naming.joint_pattern << '|' << c.naming.foot_pattern;
  for (const auto& leg : c.naming.legs) canon << '|' << leg;
  for (const auto& joint : c.naming.joints) canon << '|' << joint;
  canon << '|' << c.friction_coefficient;
  for (double t : c.torque_limits_nm) canon << '|' << t;
  canon << '|' << c.kfe_sign[0] << ',' << c.kfe_sign[1] << '|' << c.velocity_limit_paper << '|' << c.velocity_limit_urdf << '|' << c.gravity << '|' << c.foot_radius;
  for (auto r : {c.haa_limits, c.hfe_limits, c.kfe_magnitude_limits, c.body_height_range}) canon << '|' << r[0] << ',' << r[1];
  canon << '|' << c.min_knee_height << '|' << c.nominal_foot_x << '|' << c.nominal_foot_y << '|' << c.step_length << '|'
        << c.foot_noise << '|' << c.com_range_x << '|' << c.com_range_y << '|' << c.body_attitude_range;
  for (double h : c.swing_heights) canon << '|' << h;
  for (auto& p : c.self_collision_excluded_pairs) canon << '|' << p.first << '-' << p.second;
  const TrackingConfig& t = c.tracking;
  canon << '|' << t.swing_kp << ',' << t.swing_kd << ',' << t.standing_kp << ',' << t.standing_kd << ',' << t.contact_on_n << ','
        << t.contact_off_n << ',' << t.fall_height_m;
  return fnv1a64(canon.str());
}
}  // namespace

std::string RobotNaming::jointName(int leg, int joint_type) const {
  return substitute(substitute(joint_pattern, "{leg}", legs[std::size_t(leg)]), "{joint}", joints[std::size_t(joint_type)]);
}
std::string RobotNaming::footName(int leg) const { return substitute(foot_pattern, "{leg}", legs[std::size_t(leg)]); }

RobotConfig parseRobotConfig(const std::string& json_text, const std::string& origin) {
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for huge numbers
    throw RobotConfigError(origin + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!root.is_object()) throw RobotConfigError(origin + ": top level must be an object");
  if (!root.contains("format_version") || root["format_version"] != 2)
    throw RobotConfigError(origin + ": unsupported or missing format_version (expected 2; see docs/robots.md)");
  RobotConfig c;
  try {
    c.name = text(root, "robot", origin);
    c.display_name = text(root, "display_name", origin);
    c.description_package = text(root, "description_package", origin);
    c.repository = text(root, "repository", origin);
    c.urdf_relative_path = text(root, "urdf_relative_path", origin);
    c.naming = parseNaming(root, origin);
    c.friction_coefficient = number(root, "friction_coefficient", origin, 0.01, 5.0);
    const json& torques = entry(root, "torque_limits", origin);
    if (!torques.is_object()) throw RobotConfigError(origin + ": 'torque_limits' must be an object");
    c.torque_limits_nm = {number(torques, "HAA", origin + " torque_limits", 0.1, 1e4), number(torques, "HFE", origin + " torque_limits", 0.1, 1e4),
                          number(torques, "KFE", origin + " torque_limits", 0.1, 1e4)};
    c.velocity_limit_paper = number(root, "velocity_limit_paper", origin, 0.01, 1e3);
    c.velocity_limit_urdf = number(root, "velocity_limit_urdf", origin, 0.01, 1e3);
    c.gravity = number(root, "gravity", origin, 0.1, 100.0);
    c.foot_radius = number(root, "foot_radius", origin, 1e-3, 0.5);
    const json& limits = entry(root, "joint_limits", origin);
    if (!limits.is_object()) throw RobotConfigError(origin + ": 'joint_limits' must be an object");
    c.haa_limits = range(entry(limits, "HAA", origin), "joint_limits.HAA", origin);
    c.hfe_limits = range(entry(limits, "HFE", origin), "joint_limits.HFE", origin);
    c.kfe_magnitude_limits = range(entry(limits, "KFE_magnitude", origin), "joint_limits.KFE_magnitude", origin);
    if (c.kfe_magnitude_limits[0] < 0) throw RobotConfigError(origin + ": KFE_magnitude must be non-negative");
    const json& knee = entry(root, "knee_configuration", origin);
    if (!knee.is_object()) throw RobotConfigError(origin + ": 'knee_configuration' must be {\"front_kfe_sign\": -1|1, \"hind_kfe_sign\": -1|1}");
    c.kfe_sign = {sign(entry(knee, "front_kfe_sign", origin), "knee_configuration.front_kfe_sign", origin),
                  sign(entry(knee, "hind_kfe_sign", origin), "knee_configuration.hind_kfe_sign", origin)};
    c.min_knee_height = number(root, "min_knee_height", origin, -1.0, 1.0);
    c.nominal_foot_x = number(root, "nominal_foot_x", origin, 0.05, 1.0);
    c.nominal_foot_y = number(root, "nominal_foot_y", origin, 0.05, 1.0);
    c.step_length = number(root, "step_length", origin, 0.0, 0.5);
    c.foot_noise = number(root, "foot_noise", origin, 0.0, 0.1);
    c.com_range_x = number(root, "com_range_x", origin, 0.0, 0.5);
    c.com_range_y = number(root, "com_range_y", origin, 0.0, 0.5);
    c.body_height_range = range(entry(root, "body_height_range", origin), "body_height_range", origin);
    if (!(c.body_height_range[0] > 0 && c.body_height_range[1] <= 3.0))
      throw RobotConfigError(origin + ": 'body_height_range' must lie in (0, 3] m");
    c.body_attitude_range = number(root, "body_attitude_range", origin, 0.0, 1.0);
    const json& swing = entry(root, "swing_heights", origin);
    if (!swing.is_array() || swing.empty()) throw RobotConfigError(origin + ": 'swing_heights' must be a non-empty array");
    c.swing_heights.clear();
    for (const json& h : swing) {
      if (!h.is_number() || h.get<double>() < 0 || h.get<double>() > 0.5)
        throw RobotConfigError(origin + ": 'swing_heights' entries must be numbers in [0, 0.5]");
      c.swing_heights.push_back(h.get<double>());
    }
    if (root.contains("walk_support_weight")) c.walk_support_weight = number(root, "walk_support_weight", origin, 0.0, 1e9);
    if (root.contains("walk_step_limit_forward_m"))
      c.walk_step_limit_forward_m = number(root, "walk_step_limit_forward_m", origin, 0.01, 1.0);
    c.tracking = parseTracking(root, origin);
    c.self_collision_excluded_pairs = parseExcludedPairs(root, origin);
  } catch (const json::exception& e) {
    throw RobotConfigError(origin + ": " + e.what());
  }
  c.hash = configHash(c);
  return c;
}

RobotConfig loadRobotConfig(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RobotConfigError("cannot read robot config '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseRobotConfig(ss.str(), path);
}

std::vector<std::string> knownRobots(const std::string& assets_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(assets_dir + "/robots", ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string robotConfigPath(const std::string& assets_dir, const std::string& name) {
  const std::string path = assets_dir + "/robots/" + name + ".json";
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return path;
  std::string known;
  for (const std::string& n : knownRobots(assets_dir)) known += (known.empty() ? "" : ", ") + n;
  throw RobotConfigError("unknown robot '" + name + "' (known: " + (known.empty() ? "none" : known) +
                         "; or pass a description folder, or --config FILE)");
}

std::string robotNamedByHash(const std::string& assets_dir, std::uint64_t hash) {
  for (const std::string& name : knownRobots(assets_dir)) {
    try {
      if (loadRobotConfig(robotConfigPath(assets_dir, name)).hash == hash) return name;
    } catch (const RobotConfigError&) {
    }
  }
  return "";
}

}  // namespace lw
