// The state x of a pose that stands still: joint angles q on a contact set under gravity, with
// the feet by forward kinematics, the minimum-norm contact forces and the static torques (the
// dataset generator's statics, without its LP label). What the geometric baselines command.
#pragma once
#include "robot_config.h"
#include "robot_model.h"
#include "snapshot.h"

namespace lw {

// gravity_in_base: any length, its direction is kept; the force is m g along it.
FeatureVector staticFeatures(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                             const Eigen::Vector3d& gravity_in_base, const ContactSet& contact);

}  // namespace lw
