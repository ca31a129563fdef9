// Forward kinematics of the robot in the base frame: feet, foot Jacobians, body poses and the
// whole-body CoM. Free functions of (model, q), after Pinocchio's style; no state kept.
#pragma once
#include "robot_model.h"

namespace lw {

inline Eigen::Vector3d legJoints(const JointVector& q, int leg) { return q.segment<3>(kJointsPerLeg * leg); }

// Foot position (origin of <leg>_FOOT) in the base frame; optionally d foot / d q_leg.
Eigen::Vector3d footPosition(const RobotModel& model, int leg, const Eigen::Vector3d& q_leg,
                             Eigen::Matrix3d* jacobian_in_base = nullptr);
// All four feet, one column per leg, and optionally their 3x3 Jacobians.
void forwardKinematics(const RobotModel& model, const JointVector& q, FootPositions& feet_in_base,
                       LegJacobians* jacobians_in_base = nullptr);
// Pose of every body frame in the base frame (body 0 is the identity).
void bodyPoses(const RobotModel& model, const JointVector& q, BodyPoses& poses_in_base);
// Whole-body CoM in the base frame from the URDF inertials.
Eigen::Vector3d centerOfMass(const RobotModel& model, const BodyPoses& poses_in_base);
Eigen::Vector3d centerOfMass(const RobotModel& model, const JointVector& q);
// d CoM / d q (3 x 12, base frame) at the body poses of q: each joint moves the bodies below it
// about its axis, sum over those bodies of m_b / M axis_j x (c_b - o_j).
Eigen::Matrix<double, 3, kJoints> centerOfMassJacobian(const RobotModel& model, const BodyPoses& poses_in_base);
// KFE joint origin of a leg in the base frame (for the knee-height check).
inline Eigen::Vector3d kneePosition(const BodyPoses& poses_in_base, int leg) {
  return poses_in_base[1 + kJointsPerLeg * leg + 2].translation();
}

}  // namespace lw
