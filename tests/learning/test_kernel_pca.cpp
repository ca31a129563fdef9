// Kernel PCA map: landmark projection equals the fitted embedding, determinism, centring, eigenvalues.
#include <gtest/gtest.h>

#include <stdexcept>

#include "kernel_pca.h"
#include "random.h"

namespace lw {
namespace {
Eigen::MatrixXd randomPoints(int n, int d, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd p(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) p(i, j) = rng.normal() * (1.0 + j);  // anisotropic, so the top two differ
  return p;
}

const Eigen::MatrixXd& points() {
  static const Eigen::MatrixXd p = randomPoints(300, 5, 11);
  return p;
}

const KernelPcaMap& fullMap() {
  static const KernelPcaMap map = fitKernelPca(points(), 300, 3);
  return map;
}
}  // namespace

TEST(KernelPca, ProjectingALandmarkGivesItsEmbeddingRow) {
  const KernelPcaMap& map = fullMap();
  ASSERT_EQ(map.landmarks.rows(), 300);
  ASSERT_EQ(map.embedding.rows(), 300);
  ASSERT_EQ(map.embedding.cols(), 2);
  for (int i = 0; i < map.landmarks.rows(); ++i) {
    const Eigen::Vector2d p = projectKernelPca(map, Eigen::VectorXd(map.landmarks.row(i).transpose()));
    EXPECT_LT((p - map.embedding.row(i).transpose()).cwiseAbs().maxCoeff(), 1e-9) << "landmark " << i;
  }
  EXPECT_LT((projectKernelPca(map, map.landmarks) - map.embedding).cwiseAbs().maxCoeff(), 1e-9);  // batched
}

TEST(KernelPca, LandmarkSubsetIsTakenFromThePointsAndProjectsToo) {
  const KernelPcaMap map = fitKernelPca(points(), 120, 5);
  ASSERT_EQ(map.landmarks.rows(), 120);
  for (int i = 0; i < map.landmarks.rows(); ++i) {
    bool found = false;
    for (int r = 0; r < points().rows() && !found; ++r) found = map.landmarks.row(i) == points().row(r);
    EXPECT_TRUE(found) << "landmark " << i << " is not one of the points";
  }
  EXPECT_LT((projectKernelPca(map, map.landmarks) - map.embedding).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(KernelPca, FittingTwiceGivesTheSameMap) {
  const KernelPcaMap a = fitKernelPca(points(), 300, 3);
  const KernelPcaMap& b = fullMap();
  EXPECT_EQ(a.landmarks, b.landmarks);
  EXPECT_EQ(a.bandwidth, b.bandwidth);
  EXPECT_EQ(a.coefficients, b.coefficients);
  EXPECT_EQ(a.kernel_col_mean, b.kernel_col_mean);
  EXPECT_EQ(a.kernel_mean, b.kernel_mean);
  EXPECT_EQ(a.eigenvalues, b.eigenvalues);
  EXPECT_EQ(a.embedding, b.embedding);
  const KernelPcaMap c = fitKernelPca(points(), 120, 5), d = fitKernelPca(points(), 120, 5);
  EXPECT_EQ(c.embedding, d.embedding);
  EXPECT_NE(c.landmarks, fitKernelPca(points(), 120, 6).landmarks);  // the seed picks the subset
}

TEST(KernelPca, EmbeddingIsCentred) {
  const Eigen::Vector2d mean = fullMap().embedding.colwise().mean().transpose();
  EXPECT_LT(mean.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(fullMap().embedding.col(0).norm(), 1e-3);  // and not trivially zero
  EXPECT_GT(fullMap().embedding.col(1).norm(), 1e-3);
}

TEST(KernelPca, EigenvaluesSortedDescendingAndPositive) {
  const Eigen::Vector2d ev = fullMap().eigenvalues;
  EXPECT_GT(ev[1], 0.0);
  EXPECT_GE(ev[0], ev[1]);
  // Each embedding column has squared norm equal to its eigenvalue (unit eigenvectors).
  EXPECT_NEAR(fullMap().embedding.col(0).squaredNorm(), ev[0], 1e-8 * ev[0]);
  EXPECT_NEAR(fullMap().embedding.col(1).squaredNorm(), ev[1], 1e-8 * ev[1]);
  EXPECT_GT(fullMap().bandwidth, 0.0);
}

TEST(KernelPca, TooFewPointsThrow) {
  EXPECT_THROW(fitKernelPca(randomPoints(3, 5, 1), 10, 1), std::invalid_argument);
}

}  // namespace lw
