#include "kernel_pca.h"

#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "random.h"

namespace lw {

KernelPcaMap fitKernelPca(const Eigen::MatrixXd& points, int max_landmarks, std::uint64_t seed) {
  const int total = int(points.rows());
  if (total < 4) throw std::invalid_argument("kernel PCA needs at least 4 points");
  std::vector<int> order(total);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  for (int i = total - 1; i > 0; --i) std::swap(order[i], order[rng.index(i + 1)]);
  const int n = std::min(total, max_landmarks);
  KernelPcaMap map;
  map.landmarks.resize(n, points.cols());
  for (int i = 0; i < n; ++i) map.landmarks.row(i) = points.row(order[i]);

  Eigen::MatrixXd sq(n, n);
  const Eigen::VectorXd norms = map.landmarks.rowwise().squaredNorm();
  sq = (norms.replicate(1, n) + norms.transpose().replicate(n, 1) - 2.0 * map.landmarks * map.landmarks.transpose())
           .cwiseMax(0.0);
  // Median heuristic: sigma is the median pairwise distance.
  std::vector<double> pairs;
  pairs.reserve(std::size_t(n) * (n - 1) / 2);
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) pairs.push_back(sq(i, j));
  std::nth_element(pairs.begin(), pairs.begin() + long(pairs.size() / 2), pairs.end());
  map.bandwidth = std::sqrt(std::max(pairs[pairs.size() / 2], 1e-12));
  const Eigen::MatrixXd kernel = (-sq / (2 * map.bandwidth * map.bandwidth)).array().exp().matrix();
  map.kernel_col_mean = kernel.colwise().mean().transpose();
  map.kernel_mean = map.kernel_col_mean.mean();
  Eigen::MatrixXd centred = kernel;
  centred.rowwise() -= map.kernel_col_mean.transpose();
  centred.colwise() -= map.kernel_col_mean;
  centred.array() += map.kernel_mean;

  Spectra::DenseSymMatProd<double> op(centred);
  Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> eigs(op, 2, std::min(n, 40));
  eigs.init();
  eigs.compute(Spectra::SortRule::LargestAlge, 2000, 1e-10);
  if (eigs.info() != Spectra::CompInfo::Successful) throw std::runtime_error("kernel PCA eigen-decomposition did not converge");
  map.eigenvalues = eigs.eigenvalues().head<2>();
  Eigen::MatrixXd vectors = eigs.eigenvectors().leftCols(2);
  // Fix each eigenvector's sign so the same data always gives the same picture.
  for (int k = 0; k < 2; ++k) {
    Eigen::Index arg;
    vectors.col(k).cwiseAbs().maxCoeff(&arg);
    if (vectors(arg, k) < 0) vectors.col(k) *= -1;
  }
  map.coefficients.resize(n, 2);
  for (int k = 0; k < 2; ++k) map.coefficients.col(k) = vectors.col(k) / std::sqrt(std::max(map.eigenvalues[k], 1e-300));
  map.embedding = centred * map.coefficients;
  return map;
}

Eigen::MatrixXd projectKernelPca(const KernelPcaMap& map, const Eigen::MatrixXd& points) {
  const Eigen::VectorXd land_norms = map.landmarks.rowwise().squaredNorm();
  const Eigen::VectorXd point_norms = points.rowwise().squaredNorm();
  Eigen::MatrixXd sq = (point_norms.replicate(1, map.landmarks.rows()) + land_norms.transpose().replicate(points.rows(), 1) -
                        2.0 * points * map.landmarks.transpose())
                           .cwiseMax(0.0);
  Eigen::MatrixXd k = (-sq / (2 * map.bandwidth * map.bandwidth)).array().exp().matrix();
  const Eigen::VectorXd row_mean = k.rowwise().mean();
  k.rowwise() -= map.kernel_col_mean.transpose();
  k.colwise() -= row_mean;
  k.array() += map.kernel_mean;
  return k * map.coefficients;
}

Eigen::Vector2d projectKernelPca(const KernelPcaMap& map, const Eigen::VectorXd& point) {
  return projectKernelPca(map, Eigen::MatrixXd(point.transpose())).row(0).transpose();
}

}  // namespace lw
