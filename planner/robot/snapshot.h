// One static snapshot of the robot, the x of the paper: joint angles, feet, torques, contact
// forces and the gravity force, all in the base frame, with its labels and world pose.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "robot_model.h"
#include "stance.h"

namespace lw {

constexpr int kFeatureDim = 51;  // q 12, p_f 12, tau 12, lambda 12, g 3
using FeatureVector = Eigen::Matrix<double, kFeatureDim, 1>;
enum FeatureGroup : int { kGroupQ = 0, kGroupFeet = 12, kGroupTau = 24, kGroupLambda = 36, kGroupGravity = 48 };

struct Snapshot {
  JointVector q = JointVector::Zero();
  FootPositions feet_in_base = FootPositions::Zero();
  JointVector tau = JointVector::Zero();
  ContactForces lambda_in_base = ContactForces::Zero();
  Eigen::Vector3d gravity_force_in_base = Eigen::Vector3d::Zero();
  bool stable = false;
  int stance = 0;
  ContactSet contact{};
  Eigen::Vector3d com_in_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_position_in_world = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation_in_world = Eigen::Quaterniond::Identity();
};

FeatureVector features(const Snapshot& s);
// The 51 feature names in order: q_<leg>_<joint>, pf_<leg>_<x|y|z>, tau_..., lambda_..., g_<x|y|z>.
const std::vector<std::string>& featureNames();

}  // namespace lw
