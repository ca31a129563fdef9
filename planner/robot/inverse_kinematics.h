// Closed-form inverse kinematics of one leg (HAA, then a planar HFE-KFE pair) on the
// knee branch the config names (knee_configuration), and the practical joint-limit check.
#pragma once
#include <optional>

#include "robot_model.h"

namespace lw {

// Joint angles that put the foot of `leg` at `foot_in_base`; nullopt when out of reach.
// Of the two HAA solutions it prefers one within the practical limits, then the one nearer
// zero; the knee takes the sign the config gives its leg (RobotModel::kfe_sign;
// ANYmal's X: front legs KFE < 0, hind legs KFE > 0). Angles are not limit-checked here.
std::optional<Eigen::Vector3d> inverseKinematicsLeg(const RobotModel& model, int leg, const Eigen::Vector3d& foot_in_base);
// All four legs; nullopt if any leg is out of reach.
std::optional<JointVector> inverseKinematics(const RobotModel& model, const FootPositions& feet_in_base);

bool withinJointLimits(const RobotModel& model, const JointVector& q);

}  // namespace lw
