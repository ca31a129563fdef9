// The static stability label of the dataset (after Orsolino et al. 2019, "Feasible Region"):
// does a set of contact forces exist that balances gravity about the CoM, lies in linearised
// friction pyramids and needs joint torques within the limits? Solved with COIN-OR Clp.
#pragma once
#include "robot_model.h"

namespace lw {

struct StabilityProblem {
  FootPositions feet_in_base = FootPositions::Zero();
  ContactSet contact{};
  Eigen::Vector3d com_in_base = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_force_in_base = Eigen::Vector3d::Zero();  // m g, N
  Eigen::Vector3d ground_normal_in_base = Eigen::Vector3d::UnitZ();
  double friction_coefficient = 0.5;
  LegJacobians jacobians_in_base{};
  Eigen::Vector3d torque_limit_nm = Eigen::Vector3d::Constant(80.0);  // |tau| per joint type: HAA, HFE, KFE
};

// The config's torque limits per joint type, as StabilityProblem takes them.
inline Eigen::Vector3d torqueLimits(const RobotConfig& config) {
  return {config.torque_limits_nm[0], config.torque_limits_nm[1], config.torque_limits_nm[2]};
}

// The problem of a state standing on `contact`: feet, foot Jacobians and CoM by forward
// kinematics of q, gravity m g along `gravity_in_base` (any length), the ground normal against
// it, and the config's friction coefficient and torque limits.
StabilityProblem stabilityProblemOf(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                    const Eigen::Vector3d& gravity_in_base, const ContactSet& contact);

// The same on inclined ground (ground_plane.h): the ground's normal in the base frame, no longer
// against gravity.
StabilityProblem stabilityProblemOf(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                    const Eigen::Vector3d& gravity_in_base, const Eigen::Vector3d& ground_normal_in_base,
                                    const ContactSet& contact);

// The linearised friction cone's two tangent directions: the first downhill (gravity's part in
// the ground's plane), so that a slope's pull is met by a face of the pyramid and the LP's
// friction limit down a slope is exactly mu, in whatever frame the problem is written; on level
// ground (no downhill) any orthogonal pair. The pyramid's corners allow up to sqrt(2) mu
// across the slope's diagonal (an outer linearisation, as in Orsolino et al.).
std::array<Eigen::Vector3d, 2> frictionPyramidTangents(const Eigen::Vector3d& normal, const Eigen::Vector3d& gravity);

// Which way a call was decided (for benchmarks): the minimum-norm forces already satisfy
// every constraint, or Clp solved the LP.
enum class StabilityLpPath { MinimumNormFeasible, Solver };

// True iff the LP is feasible. Thread-safe (each call builds its own Clp model).
bool isStaticallyStable(const StabilityProblem& problem, StabilityLpPath* path = nullptr);

}  // namespace lw
