// RobotModel: the immutable kinematic, mass and geometry model of a quadruped built from its
// URDF with urdfdom, in LatentWalk's slots (legs LF RF LH RH, joints HAA HFE KFE). Fixed joints are merged into 13 moving bodies (base + 12 leg bodies).
// Holds no per-pose state: algorithms (kinematics.h, inverse_kinematics.h) take it plus q.
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot_config.h"

namespace lw {

constexpr int kLegs = 4;
constexpr int kJointsPerLeg = 3;
constexpr int kJoints = 12;
constexpr int kBodies = 13;  // 0 = base, 1 + j = child body of joint j (j = 3 * leg + k)
enum Leg : int { LF = 0, RF = 1, LH = 2, RH = 3 };
inline constexpr std::array<const char*, kLegs> kLegNames{"LF", "RF", "LH", "RH"};
inline constexpr std::array<const char*, kJointsPerLeg> kJointTypeNames{"HAA", "HFE", "KFE"};
inline bool isFrontLeg(int leg) { return leg == LF || leg == RF; }
inline bool isLeftLeg(int leg) { return leg == LF || leg == LH; }

using JointVector = Eigen::Matrix<double, kJoints, 1>;
using FootPositions = Eigen::Matrix<double, 3, kLegs>;  // one column per leg
using ContactForces = Eigen::Matrix<double, 3, kLegs>;
using ContactSet = std::array<bool, kLegs>;
using BodyPoses = std::array<Eigen::Isometry3d, kBodies>;
using LegJacobians = std::array<Eigen::Matrix3d, kLegs>;

struct RobotModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct JointSpec {
  std::string name;
  Eigen::Isometry3d parent_body_to_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // in the joint frame, unit length
  double urdf_lower = 0, urdf_upper = 0, urdf_effort = 0, urdf_velocity = 0;
};

// Closed-form leg geometry for analytic IK (HFE and KFE axes parallel, HAA perpendicular).
struct LegIkGeometry {
  Eigen::Isometry3d base_to_haa = Eigen::Isometry3d::Identity();  // HAA joint frame in base
  Eigen::Vector3d haa_axis = Eigen::Vector3d::UnitX();           // in the HAA joint frame
  // In the hip body frame at HFE = KFE = 0:
  Eigen::Vector3d hfe_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d hfe_axis = Eigen::Vector3d::UnitY();
  double kfe_axis_sign = 1.0;  // KFE turns about kfe_axis_sign * hfe_axis
  double lateral_offset = 0;   // (foot - hfe_origin) . hfe_axis, constant in q
  Eigen::Vector3d thigh_in_plane = Eigen::Vector3d::Zero();  // HFE -> KFE, projected
  Eigen::Vector3d shank_in_plane = Eigen::Vector3d::Zero();  // KFE -> foot, projected at KFE = 0
};

struct CollisionPrimitive {
  enum class Type { Box, Cylinder, Sphere } type = Type::Sphere;
  int body = 0;
  Eigen::Isometry3d body_to_shape = Eigen::Isometry3d::Identity();
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // full edge lengths
  double radius = 0, length = 0;                       // cylinder along its z axis
};

struct VisualMesh {
  std::string link;
  int body = 0;
  std::string mesh_file;  // resolved absolute path ("" if the visual is not a mesh)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d body_to_visual = Eigen::Isometry3d::Identity();
};

struct RobotModel {
  std::string urdf_path;
  std::string package_dir;
  std::array<std::string, kBodies> body_names;
  std::array<JointSpec, kJoints> joints;
  std::array<Eigen::Isometry3d, kLegs> shank_to_foot;
  std::array<LegIkGeometry, kLegs> ik;
  std::array<double, kBodies> body_mass{};
  std::array<Eigen::Vector3d, kBodies> body_com;  // in the body frame
  // Rotational inertia of each merged body about its CoM, in the body frame (kg m^2).
  std::array<Eigen::Matrix3d, kBodies> body_inertia;
  double total_mass = 0;
  std::vector<CollisionPrimitive> collisions;
  std::vector<VisualMesh> visuals;
  // Practical limits from RobotConfig (see assets/robots/<robot>.json), per joint.
  JointVector lower_limit, upper_limit;
  std::array<double, kLegs> kfe_sign{-1, -1, 1, 1};  // the knee branch's KFE sign per leg
  double foot_radius = 0.03;

  static int parentBody(int joint) { return joint % kJointsPerLeg == 0 ? 0 : joint; }
};

// Parses the URDF at `urdf_path` with the config's naming, resolving package://<name>/ to
// `package_dir`. Throws RobotModelError naming the problem.
RobotModel loadRobotModel(const std::string& urdf_path, const std::string& package_dir, const RobotConfig& config);

std::string jointName(int joint);  // LatentWalk's slot name, "LF_HAA" ... (CSV columns)

}  // namespace lw
