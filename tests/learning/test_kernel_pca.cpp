// Kernel PCA map: landmark projection equals the fitted embedding, determinism, centring, eigenvalues,
// and the whole map against kernel PCA recomputed in the test with a dense eigen-decomposition.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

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

// Kernel PCA done from its definition, independently of kernel_pca.cpp: the RBF Gram matrix
// K_ij = exp(-|l_i - l_j|^2 / (2 sigma^2)) of the landmarks with the map's bandwidth, built pair
// by pair; centred as K - 1K - K1 + 1K1 (1 the n x n matrix of 1/n); the top two eigenpairs of
// the centred matrix from Eigen's dense solver (no division by n: the map keeps the eigenvalues
// of the centred Gram matrix itself, and its coefficients are v / sqrt(lambda)). New points x
// project as k_c(x) . v / sqrt(lambda) with k_c(x) = k(x) - mean(k(x)) - colmean(K) + mean(K).
void expectMatchesIndependentKernelPca(const KernelPcaMap& map, const Eigen::MatrixXd& new_points) {
  const Eigen::MatrixXd& land = map.landmarks;
  const int n = int(land.rows());
  const double sigma = map.bandwidth;

  // The bandwidth is the median heuristic: the median pairwise landmark distance (with an even
  // number of pairs, either middle one).
  std::vector<double> dist;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) dist.push_back((land.row(i) - land.row(j)).norm());
  std::sort(dist.begin(), dist.end());
  const std::size_t mid = dist.size() / 2;
  const double lo = dist.size() % 2 ? dist[mid] : dist[mid - 1], hi = dist[mid];
  EXPECT_GE(sigma, lo * (1 - 1e-9));
  EXPECT_LE(sigma, hi * (1 + 1e-9));

  auto rbf = [sigma](const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b) {
    return std::exp(-(a - b).squaredNorm() / (2 * sigma * sigma));
  };
  Eigen::MatrixXd k(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) k(i, j) = rbf(land.row(i), land.row(j));
  const Eigen::MatrixXd ones = Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  const Eigen::MatrixXd centred = k - ones * k - k * ones + ones * k * ones;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(centred);
  ASSERT_EQ(solver.info(), Eigen::Success);
  const Eigen::VectorXd& all = solver.eigenvalues();  // ascending
  // A clear gap below the second eigenvalue, so the two eigenvectors are well defined.
  ASSERT_GT(all[n - 2], 1.05 * all[n - 3]);

  Eigen::MatrixXd alpha(n, 2);  // the reference coefficients v / sqrt(lambda)
  for (int c = 0; c < 2; ++c) {
    const double lambda = all[n - 1 - c];
    EXPECT_NEAR(map.eigenvalues[c], lambda, 1e-8 * lambda) << "eigenvalue " << c;
    alpha.col(c) = solver.eigenvectors().col(n - 1 - c) / std::sqrt(lambda);
  }
  // The landmarks' own coordinates, up to the sign of each component (which the map fixes by
  // its own rule); that sign then holds for the new points too.
  const Eigen::MatrixXd embedding = centred * alpha;
  Eigen::Vector2d sign;
  for (int c = 0; c < 2; ++c) {
    sign[c] = map.embedding.col(c).dot(embedding.col(c)) < 0 ? -1.0 : 1.0;
    const double scale = embedding.col(c).cwiseAbs().maxCoeff();
    EXPECT_LT((map.embedding.col(c) - sign[c] * embedding.col(c)).cwiseAbs().maxCoeff(), 1e-6 * scale) << "component " << c;
  }

  const Eigen::VectorXd col_mean = k.colwise().mean().transpose();
  const double mean = col_mean.mean();
  const Eigen::MatrixXd batched = projectKernelPca(map, new_points);
  ASSERT_EQ(batched.rows(), new_points.rows());
  ASSERT_EQ(batched.cols(), 2);
  for (int p = 0; p < new_points.rows(); ++p) {
    Eigen::VectorXd kx(n);
    for (int j = 0; j < n; ++j) kx[j] = rbf(new_points.row(p), land.row(j));
    const Eigen::VectorXd kc = kx.array() - kx.mean() - col_mean.array() + mean;
    const Eigen::Vector2d expected = sign.cwiseProduct(alpha.transpose() * kc);
    const Eigen::Vector2d single = projectKernelPca(map, Eigen::VectorXd(new_points.row(p).transpose()));
    for (int c = 0; c < 2; ++c) {
      const double scale = embedding.col(c).cwiseAbs().maxCoeff();
      EXPECT_NEAR(single[c], expected[c], 1e-6 * scale) << "point " << p << " component " << c;
      EXPECT_NEAR(batched(p, c), expected[c], 1e-6 * scale) << "point " << p << " component " << c << " (batched)";
    }
  }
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

// The map against kernel PCA recomputed from scratch (see expectMatchesIndependentKernelPca):
// a wrong kernel or bandwidth, a missing centring, eigenvalues of another matrix or a wrong
// projection formula changes the eigenvalues, the embedding or the projections. New points:
// fresh draws of the same distribution (some inside the cloud, some in its tails), points far
// outside it (every kernel value near 0, so the projection is the centring term alone) and,
// for the subset map, the points that were not chosen as landmarks.
TEST(KernelPca, MatchesAnIndependentEigendecomposition) {
  Eigen::MatrixXd fresh(10, 5);
  fresh.topRows(8) = randomPoints(8, 5, 99);
  fresh.bottomRows(2) = 6.0 * randomPoints(2, 5, 100);
  {
    SCOPED_TRACE("all 300 points as landmarks");
    expectMatchesIndependentKernelPca(fullMap(), fresh);
  }
  {
    SCOPED_TRACE("120 landmarks of 300");
    const KernelPcaMap map = fitKernelPca(points(), 120, 5);
    Eigen::MatrixXd others(points().rows() - map.landmarks.rows(), points().cols());
    int m = 0;
    for (int r = 0; r < points().rows(); ++r) {
      bool landmark = false;
      for (int i = 0; i < map.landmarks.rows() && !landmark; ++i) landmark = map.landmarks.row(i) == points().row(r);
      if (!landmark && m < others.rows()) others.row(m++) = points().row(r);
    }
    ASSERT_EQ(m, others.rows());
    Eigen::MatrixXd probe(12 + fresh.rows(), 5);
    probe << others.topRows(12), fresh;
    expectMatchesIndependentKernelPca(map, probe);
  }
}

TEST(KernelPca, TooFewPointsThrow) {
  EXPECT_THROW(fitKernelPca(randomPoints(3, 5, 1), 10, 1), std::invalid_argument);
}

}  // namespace lw
