#include "kinematics.h"

namespace lw {
namespace {
inline Eigen::Matrix3d rotationAbout(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}
}  // namespace

Eigen::Vector3d footPosition(const RobotModel& model, int leg, const Eigen::Vector3d& q_leg,
                             Eigen::Matrix3d* jacobian_in_base) {
  Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
  std::array<Eigen::Vector3d, kJointsPerLeg> axis_in_base, origin_in_base;
  for (int k = 0; k < kJointsPerLeg; ++k) {
    const JointSpec& joint = model.joints[kJointsPerLeg * leg + k];
    frame = frame * joint.parent_body_to_joint;
    axis_in_base[k] = frame.linear() * joint.axis;
    origin_in_base[k] = frame.translation();
    frame.linear() = frame.linear() * rotationAbout(joint.axis, q_leg[k]);
  }
  const Eigen::Vector3d foot = frame * model.shank_to_foot[leg].translation();
  if (jacobian_in_base)
    for (int k = 0; k < kJointsPerLeg; ++k)
      jacobian_in_base->col(k) = axis_in_base[k].cross(foot - origin_in_base[k]);
  return foot;
}

void forwardKinematics(const RobotModel& model, const JointVector& q, FootPositions& feet_in_base,
                       LegJacobians* jacobians_in_base) {
  for (int leg = 0; leg < kLegs; ++leg)
    feet_in_base.col(leg) =
        footPosition(model, leg, legJoints(q, leg), jacobians_in_base ? &(*jacobians_in_base)[leg] : nullptr);
}

void bodyPoses(const RobotModel& model, const JointVector& q, BodyPoses& poses_in_base) {
  poses_in_base[0] = Eigen::Isometry3d::Identity();
  for (int j = 0; j < kJoints; ++j) {
    const JointSpec& joint = model.joints[j];
    Eigen::Isometry3d pose = poses_in_base[RobotModel::parentBody(j)] * joint.parent_body_to_joint;
    pose.linear() = pose.linear() * rotationAbout(joint.axis, q[j]);
    poses_in_base[1 + j] = pose;
  }
}

Eigen::Vector3d centerOfMass(const RobotModel& model, const BodyPoses& poses_in_base) {
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (int b = 0; b < kBodies; ++b) weighted += model.body_mass[b] * (poses_in_base[b] * model.body_com[b]);
  return weighted / model.total_mass;
}

Eigen::Vector3d centerOfMass(const RobotModel& model, const JointVector& q) {
  BodyPoses poses;
  bodyPoses(model, q, poses);
  return centerOfMass(model, poses);
}

Eigen::Matrix<double, 3, kJoints> centerOfMassJacobian(const RobotModel& model, const BodyPoses& poses_in_base) {
  Eigen::Matrix<double, 3, kJoints> jacobian;
  for (int j = 0; j < kJoints; ++j) {
    const Eigen::Isometry3d& joint_frame = poses_in_base[std::size_t(1 + j)];
    const Eigen::Vector3d axis = joint_frame.linear() * model.joints[std::size_t(j)].axis;
    const int last_body_of_leg = 1 + kJointsPerLeg * (j / kJointsPerLeg) + kJointsPerLeg - 1;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int b = 1 + j; b <= last_body_of_leg; ++b)
      moment += model.body_mass[std::size_t(b)] * (poses_in_base[std::size_t(b)] * model.body_com[std::size_t(b)] - joint_frame.translation());
    jacobian.col(j) = axis.cross(moment) / model.total_mass;
  }
  return jacobian;
}

}  // namespace lw
