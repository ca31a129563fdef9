#include "static_features.h"

#include "kinematics.h"
#include "statics.h"

namespace lw {

FeatureVector staticFeatures(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                             const Eigen::Vector3d& gravity_in_base, const ContactSet& contact) {
  Snapshot s;
  s.q = q;
  s.contact = contact;
  LegJacobians jacobians;
  forwardKinematics(model, q, s.feet_in_base, &jacobians);
  s.com_in_base = centerOfMass(model, q);
  s.gravity_force_in_base = gravity_in_base.normalized() * model.total_mass * config.gravity;
  s.lambda_in_base = minimumNormContactForces(s.feet_in_base, contact, s.com_in_base, s.gravity_force_in_base);
  s.tau = staticJointTorques(jacobians, s.lambda_in_base);
  return features(s);
}

}  // namespace lw
