// RobotConfig: LatentWalk's own numbers for one quadruped (where its description lives, how
// its URDF names LatentWalk's leg slots and joints, limits, friction, sampling ranges), read
// from assets/robots/<name>.json. Not the URDF: geometry and masses live in RobotModel.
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

// How the URDF spells LatentWalk's slots. Leg slots are LF, RF, LH, RH (left front, right
// front, left hind, right hind); joint slots HAA, HFE, KFE (abduction, hip flexion, knee).
// A joint's URDF name is joint_pattern with {leg} and {joint} replaced, a foot link's is
// foot_pattern with {leg} replaced.
struct RobotNaming {
  std::string root_link = "base";
  std::array<std::string, 4> legs{"LF", "RF", "LH", "RH"};  // URDF leg name of slot LF, RF, LH, RH
  std::array<std::string, 3> joints{"HAA", "HFE", "KFE"};   // URDF joint name part of HAA, HFE, KFE
  std::string joint_pattern = "{leg}_{joint}";
  std::string foot_pattern = "{leg}_FOOT";
  std::string jointName(int leg, int joint_type) const;
  std::string footName(int leg) const;
};

// What tracking a plan in physics needs of the robot: joint PD gains (they scale with the legs'
// inertia: too stiff a light leg chatters at 1 kHz), the engine-force thresholds of a contact
// (they scale with the weight) and the base height that counts as a fall.
struct TrackingConfig {
  double swing_kp = 2000, swing_kd = 20;     // N m/rad, N m s/rad: swing legs (and joint-PD mode)
  double standing_kp = 300, standing_kd = 8;  // standing legs, under the feed-forward forces
  double contact_on_n = 20, contact_off_n = 5;
  double fall_height_m = 0.2;
  // This robot's defaults for settings of the stance tracker, by their key in its settings table
  // (stanceTrackingSettings(), tracking_schedule.h): "tracking": {"stance_settings": {"<key>":
  // {"value": x, "source": "..."}}}. Optional; not in the hash (it shapes tracking, not datasets
  // or models). Checked by the physics layer, which owns the table (applyTrackingConfig; the
  // front ends' loadRobot applies them once on load): an unknown key or a value out of its range
  // is refused.
  std::vector<std::pair<std::string, double>> stance_settings;
};

struct RobotConfig {
  // The walk planner's support term weight for this robot (WalkOptions::support_weight where a
  // caller leaves it < 0). Optional in the config ("walk_support_weight", default 3e4) and not
  // in the hash: it shapes plans, not datasets or models.
  double walk_support_weight = 3e4;
  // The longest forward step per gait cycle a walk to a goal takes when no duration is given
  // (StepLimits::forward_m). Optional ("walk_step_limit_forward_m", default ANYmal's 0.20 m) and
  // not in the hash, like walk_support_weight.
  double walk_step_limit_forward_m = 0.20;
  std::string name = "anymal_c";               // the config's file stem, --robot NAME
  std::string display_name = "ANYmal C";       // titles and captions
  std::string description_package = "anymal_c_simple_description";  // folder searched for
  std::string repository = "https://github.com/ANYbotics/anymal_c_simple_description";
  std::string urdf_relative_path = "urdf/anymal.urdf";
  RobotNaming naming;
  double friction_coefficient = 0.5;
  std::array<double, 3> torque_limits_nm{80.0, 80.0, 80.0};  // HAA, HFE, KFE
  double velocity_limit_paper = 12.0;  // the evaluation's feasibility threshold
  double velocity_limit_urdf = 7.5;
  double gravity = 9.81;
  double foot_radius = 0.03;
  std::array<double, 2> haa_limits{-0.6, 0.6};
  std::array<double, 2> hfe_limits{-1.5, 1.5};
  std::array<double, 2> kfe_magnitude_limits{0.1, 2.7};
  // Sign of KFE on the knee branch, front and hind legs: ANYmal's X is {-1, +1}.
  std::array<double, 2> kfe_sign{-1.0, 1.0};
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
  TrackingConfig tracking;
  // FNV-1a over the canonical dump of every value: models and datasets record it.
  std::uint64_t hash = 0;

  double torqueLimit(int joint) const { return torque_limits_nm[std::size_t(joint % 3)]; }
  double kfeSign(bool front) const { return front ? kfe_sign[0] : kfe_sign[1]; }
};

// Reads and validates the config; throws RobotConfigError with one line naming the problem.
RobotConfig loadRobotConfig(const std::string& path);
RobotConfig parseRobotConfig(const std::string& json_text, const std::string& origin);

inline constexpr const char* kDefaultRobot = "anymal_c";
// The robots of an assets folder (the app says where it is): <assets>/robots/<name>.json;
// throws RobotConfigError listing the known robots when absent.
std::string robotConfigPath(const std::string& assets_dir, const std::string& name);
// The names of the configs in <assets>/robots/, sorted.
std::vector<std::string> knownRobots(const std::string& assets_dir);
// The name of the known robot whose config hashes to `hash`, or "" (for error messages).
std::string robotNamedByHash(const std::string& assets_dir, std::uint64_t hash);

}  // namespace lw
