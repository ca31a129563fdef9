// The stance-aware trackers' two force-level parts, as free functions so that each is tested on
// its own (the Shape issue): the wrench that PD on the base pose asks of the ground, and its
// distribution over the standing feet by weighted least squares near nominal forces, each foot
// kept above a least normal load (an active set) and inside its friction cone. World frame.
// Used by the plan tracker (tracking_controller.h) and the closed-loop posture tracker
// (closed_loop/posture_tracker.h). Knows no plan, no engine.
#pragma once
#include <Eigen/Geometry>
#include <vector>

#include "ground_plane.h"
#include "robot_config.h"
#include "robot_model.h"

namespace lw {

using Wrench = Eigen::Matrix<double, 6, 1>;  // force, then moment about the CoM

struct BasePdGains {
  double position_kp = 100;  // 1/s^2: the base's desired acceleration a = kp e + kd e'
  double position_kd = 20;   // 1/s
  double attitude_kp = 300;  // 1/s^2: alpha = kp e_R + kd e_omega, times the base inertia
  double attitude_kd = 30;   // 1/s
};

// The rotation vector taking `from` to `to` (world frame): log(to * from^T).
Eigen::Vector3d rotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from);

// The ground wrench about the CoM (world) that makes the base follow `base_ref` (with velocity
// v_ref, angular velocity omega_ref) under gravity: m (a + g) and the base body's inertia
// (model.body_inertia[0], turned into the world) times alpha.
Wrench basePoseWrench(const RobotModel& model, const RobotConfig& config, const BasePdGains& gains, const Eigen::Isometry3d& base_in_world,
                      const Eigen::Vector3d& base_velocity, const Eigen::Vector3d& base_angular_velocity,
                      const Eigen::Isometry3d& base_ref, const Eigen::Vector3d& v_ref, const Eigen::Vector3d& omega_ref);

// One standing foot of the distribution.
struct WrenchFoot {
  Eigen::Vector3d lever_m = Eigen::Vector3d::Zero();  // foot - CoM, world
  Eigen::Vector3d nominal_n = Eigen::Vector3d::Zero();  // the force to stay near (already weighted), world
  double weight = 1;                                   // > 0: the share of the correction it takes
  double least_normal_n = 0;                           // its normal force is held at least here
};

struct WrenchDistributionOptions {
  double regularisation = 1e-3;   // relative weight of small corrections (0: the exact solve)
  double friction_coefficient = 0.4;  // the cone the result is clipped to (|f_xy| <= mu f_z)
  // The ground: on a slope, "normal" (the least load, the cone's axis) is its normal; the
  // problem is solved in the ground's frame and the forces turned back into the world.
  GroundPlane ground;
  // Whether a foot the solve leaves outside its cone is held at its clipped force and the rest of
  // the wrench solved again over the other feet (an active set, the worst foot first, at most
  // once per foot), rather than clipped after the solve with its excess lost.
  bool friction_active_set = false;
};

// f = f0 + W G^T (G W G^T + eps I)^-1 (wrench - G f0) over the feet, eps = regularisation *
// trace / 6; a foot left under its least normal load is held there and the wrench solved again
// over the rest (at most once per foot); then each force is clipped to its least load and its
// friction cone. A wrench the feet can make inside their cones comes back exactly (with 0
// regularisation); one they cannot comes back as its least-squares share, clipped. With
// friction_active_set, a foot outside its cone is held at its clipped force first and the other
// feet take up what it cannot (so the wrench comes back whole where the others' cones allow it).
// Returns one force per foot, world.
std::vector<Eigen::Vector3d> distributeWrench(const Wrench& wrench, const std::vector<WrenchFoot>& feet,
                                              const WrenchDistributionOptions& options);

}  // namespace lw
