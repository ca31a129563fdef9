#include "rigid_fit.h"

#include <Eigen/SVD>
#include <cmath>

namespace lw {

RigidFit fitRigidTransform(const FootPositions& from, const FootPositions& to, const ContactSet& use) {
  Eigen::Vector4d weights;
  for (int leg = 0; leg < kLegs; ++leg) weights[leg] = use[leg] ? 1.0 : 0.0;
  return fitRigidTransform(from, to, weights);
}

RigidFit fitRigidTransform(const FootPositions& from, const FootPositions& to, const Eigen::Vector4d& weights) {
  RigidFit fit;
  int n = 0;
  double total = 0;
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (int leg = 0; leg < kLegs; ++leg)
    if (weights[leg] > 0) {
      cf += weights[leg] * from.col(leg);
      ct += weights[leg] * to.col(leg);
      total += weights[leg];
      ++n;
    }
  if (n == 0) return fit;
  cf /= total;
  ct /= total;
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (n >= 3) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (int leg = 0; leg < kLegs; ++leg)
      if (weights[leg] > 0) h += weights[leg] * (from.col(leg) - cf) * (to.col(leg) - ct).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
    r = svd.matrixV() * d * svd.matrixU().transpose();
  }
  fit.transform.linear() = r;
  fit.transform.translation() = ct - r * cf;
  double sq = 0;
  for (int leg = 0; leg < kLegs; ++leg)
    if (weights[leg] > 0) sq += weights[leg] * (fit.transform * from.col(leg) - to.col(leg)).squaredNorm();
  fit.rms_residual = std::sqrt(sq / total);
  return fit;
}

}  // namespace lw
