#include "wrench_distribution.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>

#include "statics.h"

namespace lw {

Eigen::Vector3d rotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  const Eigen::AngleAxisd aa(to * from.transpose());
  return aa.angle() * aa.axis();
}

Wrench basePoseWrench(const RobotModel& model, const RobotConfig& config, const BasePdGains& gains, const Eigen::Isometry3d& base_in_world,
                      const Eigen::Vector3d& base_velocity, const Eigen::Vector3d& base_angular_velocity,
                      const Eigen::Isometry3d& base_ref, const Eigen::Vector3d& v_ref, const Eigen::Vector3d& omega_ref) {
  const Eigen::Matrix3d& rotation = base_in_world.linear();
  const Eigen::Vector3d accel = gains.position_kp * (base_ref.translation() - base_in_world.translation()) +
                                gains.position_kd * (v_ref - base_velocity);
  const Eigen::Vector3d alpha = gains.attitude_kp * rotationError(base_ref.linear(), rotation) +
                                gains.attitude_kd * (omega_ref - base_angular_velocity);
  Wrench wrench;
  wrench.head<3>() = model.total_mass * (accel + Eigen::Vector3d(0, 0, config.gravity));
  wrench.tail<3>() = rotation * model.body_inertia[0] * rotation.transpose() * alpha;
  return wrench;
}

namespace {
using Grasp = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3 * kLegs>;
using Forces = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kLegs, 1>;

// A foot's force raised to its least load and scaled into its cone (|f_xy| <= mu f_z).
Eigen::Vector3d clippedForce(const Eigen::Vector3d& force, const WrenchFoot& foot, double mu) {
  Eigen::Vector3d fi = force;
  fi.z() = std::max(fi.z(), foot.least_normal_n);
  const double tangential = fi.head<2>().norm();
  if (tangential > mu * fi.z()) fi.head<2>() *= mu * fi.z() / tangential;
  return fi;
}

// The foot the solve leaves furthest outside its cone (-1: none).
int worstOutsideItsCone(const Forces& f, const std::vector<WrenchFoot>& feet, const std::vector<bool>& pinned, double mu) {
  int worst = -1;
  double worst_excess = 1e-9;
  for (int i = 0; i < int(feet.size()); ++i) {
    if (pinned[std::size_t(i)]) continue;
    const double excess = f.segment<2>(3 * i).norm() - mu * std::max(f(3 * i + 2), feet[std::size_t(i)].least_normal_n);
    if (excess > worst_excess) worst = i, worst_excess = excess;
  }
  return worst;
}

// f = f0 + W G^T (G W G^T + eps I)^-1 (wrench - G f0) with the held feet's normal forces and the
// pinned feet's whole forces fixed (their columns out of the solve, their parts out of the wrench).
Forces solveOverFreeFeet(const Wrench& wrench, const Grasp& G, const Forces& f0, const Forces& share, const std::vector<WrenchFoot>& feet,
                         const std::vector<bool>& held, const std::vector<bool>& pinned, const Forces& pinned_force, double regularisation) {
  const int n = int(feet.size());
  Grasp Gf = G;
  Forces fixed = Forces::Zero(3 * n);
  bool any_free = false, any_pinned = false;
  for (int i = 0; i < n; ++i) {
    if (pinned[std::size_t(i)]) {
      fixed.segment<3>(3 * i) = pinned_force.segment<3>(3 * i) - f0.segment<3>(3 * i);
      Gf.middleCols<3>(3 * i).setZero();
      any_pinned = true;
      continue;
    }
    any_free = true;
    if (held[std::size_t(i)]) {
      fixed(3 * i + 2) = feet[std::size_t(i)].least_normal_n - f0(3 * i + 2);
      Gf.col(3 * i + 2).setZero();
    }
  }
  if (!any_free) return f0 + fixed;
  const Grasp GW = Gf * share.asDiagonal();
  const Eigen::Matrix<double, 6, 6> A = GW * Gf.transpose();
  // With feet pinned the rest may not span the wrench's six directions: a floor keeps the solve
  // defined (its least-squares share) where the regularisation is 0.
  const double eps = std::max(regularisation * A.trace() / 6.0, any_pinned ? 1e-9 * A.trace() : 0.0);
  return f0 + fixed + GW.transpose() * (A + eps * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(wrench - G * (f0 + fixed));
}
}  // namespace

std::vector<Eigen::Vector3d> distributeWrench(const Wrench& wrench, const std::vector<WrenchFoot>& feet,
                                              const WrenchDistributionOptions& options) {
  const int n = int(feet.size());
  if (n == 0) return {};
  if (!options.ground.flat()) {
    const Eigen::Matrix3d r = options.ground.rotation(), rt = r.transpose();
    Wrench in_ground;
    in_ground << rt * wrench.head<3>(), rt * wrench.tail<3>();
    std::vector<WrenchFoot> turned = feet;
    for (WrenchFoot& foot : turned) foot.lever_m = rt * foot.lever_m, foot.nominal_n = rt * foot.nominal_n;
    WrenchDistributionOptions level = options;
    level.ground = GroundPlane{};
    std::vector<Eigen::Vector3d> forces = distributeWrench(in_ground, turned, level);
    for (Eigen::Vector3d& f : forces) f = r * f;
    return forces;
  }
  Grasp G(6, 3 * n);
  Forces f0(3 * n), share(3 * n);
  for (int i = 0; i < n; ++i) {
    const WrenchFoot& foot = feet[std::size_t(i)];
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) = crossProductMatrix(foot.lever_m);
    share.segment<3>(3 * i).setConstant(foot.weight);
    f0.segment<3>(3 * i) = foot.nominal_n;
  }
  // A foot whose normal force the solve leaves under its least load is held there and the wrench
  // solved again over the rest (an active set, at most once per foot): clipping after the solve
  // instead left the wrench short by the difference. With friction_active_set, a foot outside its
  // cone is then held whole at its clipped force (the worst first) and the solve repeated.
  const double mu = options.friction_coefficient;
  std::vector<bool> held(std::size_t(n), false), pinned(std::size_t(n), false);
  Forces f(3 * n), pinned_force = Forces::Zero(3 * n);
  for (int pass = 0; pass <= 2 * n; ++pass) {
    f = solveOverFreeFeet(wrench, G, f0, share, feet, held, pinned, pinned_force, options.regularisation);
    bool changed = false;
    for (int i = 0; i < n; ++i)
      if (!held[std::size_t(i)] && !pinned[std::size_t(i)] && f(3 * i + 2) < feet[std::size_t(i)].least_normal_n - 1e-9)
        held[std::size_t(i)] = changed = true;
    if (changed) continue;
    const int worst = options.friction_active_set ? worstOutsideItsCone(f, feet, pinned, mu) : -1;
    if (worst < 0) break;
    pinned[std::size_t(worst)] = true;
    pinned_force.segment<3>(3 * worst) = clippedForce(f.segment<3>(3 * worst), feet[std::size_t(worst)], mu);
  }
  std::vector<Eigen::Vector3d> forces(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) forces[std::size_t(i)] = clippedForce(f.segment<3>(3 * i), feet[std::size_t(i)], mu);
  return forces;
}

}  // namespace lw
