#include "stability_lp.h"

#include <ClpSimplex.hpp>
#include <CoinPackedMatrix.hpp>

#include <vector>

namespace lw {

bool isStaticallyStable(const StabilityProblem& p) {
  std::array<int, kLegs> legs{};
  int n = 0;
  for (int leg = 0; leg < kLegs; ++leg)
    if (p.contact[leg]) legs[n++] = leg;
  if (n == 0) return false;

  const Eigen::Vector3d normal = p.ground_normal_in_base.normalized();
  Eigen::Vector3d t1 = normal.unitOrthogonal();
  Eigen::Vector3d t2 = normal.cross(t1);
  const double mu = p.friction_coefficient;

  // Rows: 6 wrench equalities, then per foot 5 friction rows and 3 torque rows.
  const int cols = 3 * n, rows = 6 + 8 * n;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, cols);
  std::vector<double> row_lo(rows), row_hi(rows);
  const Eigen::Vector3d gravity = p.gravity_force_in_base;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r = p.feet_in_base.col(legs[i]) - p.com_in_base;
    a.block<3, 3>(0, 3 * i).setIdentity();
    Eigen::Matrix3d skew;
    skew << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    a.block<3, 3>(3, 3 * i) = skew;
  }
  for (int k = 0; k < 3; ++k) row_lo[k] = row_hi[k] = -gravity[k];
  for (int k = 3; k < 6; ++k) row_lo[k] = row_hi[k] = 0.0;
  for (int i = 0; i < n; ++i) {
    const int r0 = 6 + 8 * i;
    a.block<1, 3>(r0, 3 * i) = normal.transpose();  // unilateral contact
    row_lo[r0] = 0.0;
    row_hi[r0] = COIN_DBL_MAX;
    const Eigen::Vector3d tangents[4] = {t1, -t1, t2, -t2};
    for (int k = 0; k < 4; ++k) {  // +-t.f <= mu n.f
      a.block<1, 3>(r0 + 1 + k, 3 * i) = (tangents[k] - mu * normal).transpose();
      row_lo[r0 + 1 + k] = -COIN_DBL_MAX;
      row_hi[r0 + 1 + k] = 0.0;
    }
    const Eigen::Matrix3d torque_map = -p.jacobians_in_base[legs[i]].transpose();
    a.block<3, 3>(r0 + 5, 3 * i) = torque_map;
    for (int k = 0; k < 3; ++k) {
      row_lo[r0 + 5 + k] = -p.torque_limit_nm;
      row_hi[r0 + 5 + k] = p.torque_limit_nm;
    }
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
  std::vector<double> col_lo(cols, -COIN_DBL_MAX), col_hi(cols, COIN_DBL_MAX), objective(cols, 0.0);
  ClpSimplex lp;
  lp.setLogLevel(0);
  lp.loadProblem(cols, rows, starts.data(), indices.data(), values.data(), col_lo.data(), col_hi.data(),
                 objective.data(), row_lo.data(), row_hi.data());
  lp.dual();
  return lp.isProvenOptimal();
}

}  // namespace lw
