#include "statics.h"

#include <Eigen/Dense>

namespace lw {
Eigen::Matrix3d crossProductMatrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

ContactForces minimumNormContactForces(const FootPositions& feet_in_base, const ContactSet& contact,
                                       const Eigen::Vector3d& com_in_base, const Eigen::Vector3d& gravity_force_in_base) {
  ContactForces forces = ContactForces::Zero();
  int n = 0;
  std::array<int, kLegs> legs{};
  for (int leg = 0; leg < kLegs; ++leg)
    if (contact[leg]) legs[n++] = leg;
  if (n == 0) return forces;
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3 * kLegs> grasp(6, 3 * n);
  for (int i = 0; i < n; ++i) {
    grasp.block<3, 3>(0, 3 * i).setIdentity();
    grasp.block<3, 3>(3, 3 * i) = crossProductMatrix(feet_in_base.col(legs[i]) - com_in_base);
  }
  Eigen::Matrix<double, 6, 1> wrench;
  wrench << -gravity_force_in_base, Eigen::Vector3d::Zero();
  // Min-norm solution: f = G^T (G G^T)^+ w; with fewer than three feet G G^T is singular.
  Eigen::Matrix<double, 6, 6> ggt = grasp * grasp.transpose();
  Eigen::Matrix<double, 6, 1> multipliers = ggt.completeOrthogonalDecomposition().solve(wrench);
  Eigen::VectorXd f = grasp.transpose() * multipliers;
  for (int i = 0; i < n; ++i) forces.col(legs[i]) = f.segment<3>(3 * i);
  return forces;
}

JointVector staticJointTorques(const LegJacobians& jacobians_in_base, const ContactForces& forces_in_base) {
  JointVector tau;
  for (int leg = 0; leg < kLegs; ++leg)
    tau.segment<3>(kJointsPerLeg * leg) = -jacobians_in_base[leg].transpose() * forces_in_base.col(leg);
  return tau;
}

}  // namespace lw
