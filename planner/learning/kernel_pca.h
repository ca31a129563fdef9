// Kernel PCA of latent codes (the paper's Figs. 3 and 6): RBF kernel on a landmark subset
// (bandwidth by the median heuristic), centred kernel, top two eigenvectors with Spectra, and
// the centred out-of-sample projection so that a live trajectory can be drawn on the map.
#pragma once
#include <Eigen/Core>
#include <cstdint>

namespace lw {

struct KernelPcaMap {
  Eigen::MatrixXd landmarks;        // n x d, one landmark per row
  double bandwidth = 1.0;           // sigma of exp(-|a - b|^2 / (2 sigma^2))
  Eigen::MatrixXd coefficients;     // n x 2: eigenvectors scaled by 1 / sqrt(eigenvalue)
  Eigen::VectorXd kernel_col_mean;  // mean of each landmark's kernel column
  double kernel_mean = 0;
  Eigen::Vector2d eigenvalues = Eigen::Vector2d::Zero();
  Eigen::MatrixXd embedding;        // n x 2: the fitted coordinates of the landmarks
};

// Fits the map on the rows of `points`, using at most `max_landmarks` of them (a seeded choice).
KernelPcaMap fitKernelPca(const Eigen::MatrixXd& points, int max_landmarks, std::uint64_t seed);
Eigen::Vector2d projectKernelPca(const KernelPcaMap& map, const Eigen::VectorXd& point);
Eigen::MatrixXd projectKernelPca(const KernelPcaMap& map, const Eigen::MatrixXd& points);  // rows in, rows out

}  // namespace lw
