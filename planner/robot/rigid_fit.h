// The best rigid transform between two point sets (Kabsch / Umeyama without scale), used to
// place the base in the world from the feet in contact and to measure stance-foot drift.
#pragma once
#include <Eigen/Geometry>

#include "robot_model.h"

namespace lw {

struct RigidFit {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // maps `from` onto `to`
  double rms_residual = 0;
};

// Fits the columns of `from` selected by `use` onto the same columns of `to`. With fewer than
// three points the rotation is left at identity (translation only).
RigidFit fitRigidTransform(const FootPositions& from, const FootPositions& to, const ContactSet& use);

// The same with a weight per point (>= 0; 0 leaves a point out): weighted centroids and
// cross-covariance. Rotation only with three or more points of positive weight. The residual is
// the weighted RMS. Weights of 0 and 1 give the unweighted fit exactly.
RigidFit fitRigidTransform(const FootPositions& from, const FootPositions& to, const Eigen::Vector4d& weights);

}  // namespace lw
