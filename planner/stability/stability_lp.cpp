#include "stability_lp.h"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <Eigen/SVD>
#include <vector>

#include "kinematics.h"

namespace lw {

namespace {
struct InequalityRows {
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 8 * kLegs, 3 * kLegs> a;  // rows on the forces
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8 * kLegs, 1> lo, hi;
};

}  // namespace

std::array<Eigen::Vector3d, 2> frictionPyramidTangents(const Eigen::Vector3d& normal, const Eigen::Vector3d& gravity) {
  const Eigen::Vector3d downhill = gravity - gravity.dot(normal) * normal;
  const Eigen::Vector3d t1 = downhill.norm() > 1e-9 * gravity.norm() ? Eigen::Vector3d(downhill.normalized()) : normal.unitOrthogonal();
  return {t1, normal.cross(t1)};
}

namespace {
// Per contact foot: unilateral contact n.f >= 0, four pyramid faces +-t.f <= mu n.f, and
// |(-J^T f)_k| <= torque limit for its three joints.
InequalityRows inequalityRows(const StabilityProblem& p, const std::array<int, kLegs>& legs, int n) {
  const Eigen::Vector3d normal = p.ground_normal_in_base.normalized();
  const auto [t1, t2] = frictionPyramidTangents(normal, p.gravity_force_in_base);
  const double mu = p.friction_coefficient, inf = COIN_DBL_MAX;
  InequalityRows rows;
  rows.a.setZero(8 * n, 3 * n);
  rows.lo.resize(8 * n);
  rows.hi.resize(8 * n);
  const Eigen::Vector3d tangents[4] = {t1, -t1, t2, -t2};
  for (int i = 0; i < n; ++i) {
    const int r0 = 8 * i;
    rows.a.block<1, 3>(r0, 3 * i) = normal.transpose();
    rows.lo[r0] = 0.0;
    rows.hi[r0] = inf;
    for (int k = 0; k < 4; ++k) {
      rows.a.block<1, 3>(r0 + 1 + k, 3 * i) = (tangents[k] - mu * normal).transpose();
      rows.lo[r0 + 1 + k] = -inf;
      rows.hi[r0 + 1 + k] = 0.0;
    }
    rows.a.block<3, 3>(r0 + 5, 3 * i) = -p.jacobians_in_base[legs[i]].transpose();
    rows.lo.segment<3>(r0 + 5) = -p.torque_limit_nm;
    rows.hi.segment<3>(r0 + 5) = p.torque_limit_nm;
  }
  return rows;
}
}  // namespace

bool isStaticallyStable(const StabilityProblem& p, StabilityLpPath* path) {
  std::array<int, kLegs> legs{};
  int n = 0;
  for (int leg = 0; leg < kLegs; ++leg)
    if (p.contact[leg]) legs[n++] = leg;
  if (path) *path = StabilityLpPath::Solver;
  if (n == 0) return false;

  // Wrench balance G f = w. Its solutions are f0 + N alpha with f0 the minimum-norm solution
  // and N a basis of the null space of G, so the LP runs on alpha (3n - rank(G) unknowns)
  // with inequality rows only.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3 * kLegs> grasp(6, 3 * n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = p.feet_in_base.col(legs[i]) - p.com_in_base;
    grasp.block<3, 3>(0, 3 * i).setIdentity();
    Eigen::Matrix3d skew;
    skew << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    grasp.block<3, 3>(3, 3 * i) = skew;
  }
  Eigen::Matrix<double, 6, 1> wrench;
  wrench << -p.gravity_force_in_base, Eigen::Vector3d::Zero();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(grasp.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  const double tol = 1e-10 * std::max(1.0, sv[0]);
  int rank = 0;
  while (rank < sv.size() && sv[rank] > tol) ++rank;
  // grasp^T = U S V^T, so grasp = V S U^T: its row space is U's first `rank` columns.
  const Eigen::MatrixXd u = svd.matrixU();
  Eigen::VectorXd f0 = Eigen::VectorXd::Zero(3 * n);
  const Eigen::VectorXd vtw = svd.matrixV().transpose() * wrench;
  for (int k = 0; k < rank; ++k) f0 += u.col(k) * (vtw[k] / sv[k]);
  if ((grasp * f0 - wrench).norm() > 1e-6 * std::max(1.0, wrench.norm())) return false;  // gravity cannot be balanced
  const Eigen::MatrixXd null_space = u.rightCols(3 * n - rank);

  const InequalityRows ineq = inequalityRows(p, legs, n);
  const Eigen::VectorXd base = ineq.a * f0;
  // Fast path: the minimum-norm distribution itself satisfies every inequality.
  constexpr double kSlack = 1e-9;
  if (((base.array() >= ineq.lo.array() - kSlack) && (base.array() <= ineq.hi.array() + kSlack)).all()) {
    if (path) *path = StabilityLpPath::MinimumNormFeasible;
    return true;
  }
  const int cols = int(null_space.cols()), rows = int(ineq.a.rows());
  if (cols == 0) return false;
  const Eigen::MatrixXd a = ineq.a * null_space;
  std::vector<double> row_lo(rows), row_hi(rows);
  for (int r = 0; r < rows; ++r) {
    row_lo[r] = ineq.lo[r] <= -COIN_DBL_MAX ? -COIN_DBL_MAX : ineq.lo[r] - base[r];
    row_hi[r] = ineq.hi[r] >= COIN_DBL_MAX ? COIN_DBL_MAX : ineq.hi[r] - base[r];
  }
  std::vector<int> starts(cols + 1), indices;
  std::vector<double> values;
  for (int c = 0; c < cols; ++c) {
    starts[c] = int(indices.size());
    for (int r = 0; r < rows; ++r)
      if (a(r, c) != 0.0) {
        indices.push_back(r);
        values.push_back(a(r, c));
      }
  }
  starts[cols] = int(indices.size());
  // The null-space coordinates are forces (N, unit directions): +-1e7 never binds a problem a
  // robot poses, and bounded columns keep Clp's dual simplex right. With free columns it
  // reported feasible problems infeasible on slopes near the friction limit (25 degrees at mu
  // 0.5, docs/experiments.md "Slopes"), and was slower (35 against 29 us on the Clp-solved cases).
  constexpr double kForceBound = 1e7;
  std::vector<double> col_lo(cols, -kForceBound), col_hi(cols, kForceBound), objective(cols, 0.0);
  ClpSimplex lp;
  lp.setLogLevel(0);
  lp.loadProblem(cols, rows, starts.data(), indices.data(), values.data(), col_lo.data(), col_hi.data(),
                 objective.data(), row_lo.data(), row_hi.data());
  lp.dual();
  return lp.isProvenOptimal();
}

StabilityProblem stabilityProblemOf(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                    const Eigen::Vector3d& gravity_in_base, const ContactSet& contact) {
  StabilityProblem p;
  forwardKinematics(model, q, p.feet_in_base, &p.jacobians_in_base);
  p.contact = contact;
  p.com_in_base = centerOfMass(model, q);
  p.gravity_force_in_base = gravity_in_base.normalized() * model.total_mass * config.gravity;
  p.ground_normal_in_base = -gravity_in_base.normalized();
  p.friction_coefficient = config.friction_coefficient;
  p.torque_limit_nm = torqueLimits(config);
  return p;
}

StabilityProblem stabilityProblemOf(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                    const Eigen::Vector3d& gravity_in_base, const Eigen::Vector3d& ground_normal_in_base,
                                    const ContactSet& contact) {
  StabilityProblem p = stabilityProblemOf(model, config, q, gravity_in_base, contact);
  p.ground_normal_in_base = ground_normal_in_base.normalized();
  return p;
}

}  // namespace lw
