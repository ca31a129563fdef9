// Static equilibrium of the robot on its contact feet: the smooth minimum-norm contact-force
// distribution (closed form) and the joint torques that hold it. All vectors in the base frame.
#pragma once
#include "robot_model.h"

namespace lw {

// The matrix of v x (): crossProductMatrix(v) * w == v.cross(w).
Eigen::Matrix3d crossProductMatrix(const Eigen::Vector3d& v);

// Forces exerted by the ground on each contact foot (zero columns for feet not in contact)
// that balance the gravity wrench about the CoM with the least sum of squared forces.
ContactForces minimumNormContactForces(const FootPositions& feet_in_base, const ContactSet& contact,
                                       const Eigen::Vector3d& com_in_base, const Eigen::Vector3d& gravity_force_in_base);

// tau = -J_leg^T lambda_leg for every leg (the legs' own weight is not modelled).
JointVector staticJointTorques(const LegJacobians& jacobians_in_base, const ContactForces& forces_in_base);

}  // namespace lw
