// StabilityPredictor (folded standardisation, float) against latent_model.h, single and batched.
#include <gtest/gtest.h>

#include <algorithm>

#include "stability_predictor.h"
#include "test_support.h"

namespace lw {
namespace {
// sigmoid(stability(encodeMean(standardise(x)))) the long way, with the training-time helpers.
Eigen::VectorXd reference(const TrainedModel& m, const Eigen::MatrixXd& xs) {
  nn::Matrix<float> x_std(kFeatureDim, xs.cols());
  for (int c = 0; c < xs.cols(); ++c) x_std.col(c) = m.standardizer.apply(xs.col(c)).cast<float>();
  const nn::Matrix<float> logits = predictorLogits(m.latent.stability, encodeMean(m.latent, x_std));
  Eigen::VectorXd p(xs.cols());
  for (int c = 0; c < xs.cols(); ++c) p[c] = nn::sigmoid(double(logits(0, c)));
  return p;
}

// 300 dataset rows (both splits, stable and not), one per column.
Eigen::MatrixXd batch() {
  const Dataset& d = test::smallDataset();
  Eigen::MatrixXd xs(kFeatureDim, 300);
  for (int c = 0; c < 300; ++c) xs.col(c) = d.features(c * (d.rows / 300));
  return xs;
}
}  // namespace

TEST(StabilityPredictor, MatchesTheLatentModel) {
  const TrainedModel& m = test::smallModel();
  const StabilityPredictor predictor(m);
  const Eigen::MatrixXd xs = batch();
  const Eigen::VectorXd expected = reference(m, xs);
  int confident = 0;
  for (int c = 0; c < xs.cols(); ++c) {
    const FeatureVector x = xs.col(c);
    EXPECT_NEAR(predictor.probability(x), expected[c], 1e-5) << "sample " << c;
    confident += expected[c] < 0.2 || expected[c] > 0.8;
  }
  EXPECT_GT(confident, 30);  // the comparison is not only around p = 0.5
}

TEST(StabilityPredictor, BatchEqualsSingleWhateverTheThreadCount) {
  const StabilityPredictor predictor(test::smallModel());
  const Eigen::MatrixXd xs = batch();
  const Eigen::VectorXf one = predictor.probabilities(xs, 1), two = predictor.probabilities(xs, 2);
  ASSERT_EQ(one.size(), 300);
  ASSERT_EQ(two.size(), 300);
  for (int c = 0; c < xs.cols(); ++c) {
    const float single = predictor.probability(FeatureVector(xs.col(c)));
    EXPECT_NEAR(one[c], single, 1e-5) << "sample " << c;
    EXPECT_NEAR(two[c], single, 1e-5) << "sample " << c;
  }
  // Odd sizes around the 128-sample inference block and the per-thread split.
  for (int n : {1, 127, 129, 257}) {
    const Eigen::VectorXf p = predictor.probabilities(xs.leftCols(n), 2);
    ASSERT_EQ(p.size(), n);
    EXPECT_LT((p - one.head(n)).cwiseAbs().maxCoeff(), 1e-6f) << n;
  }
  EXPECT_EQ(predictor.probabilities(Eigen::MatrixXd(kFeatureDim, 0), 2).size(), 0);
  // A pool kept across batches gives the same numbers, batch after batch.
  WorkerPool pool(2);
  for (int n : {300, 1, 129, 300}) {
    const Eigen::VectorXf p = predictor.probabilities(xs.leftCols(n), pool);
    ASSERT_EQ(p.size(), n);
    EXPECT_LT((p - one.head(n)).cwiseAbs().maxCoeff(), 1e-6f) << n;
    if (n == 300) {
      EXPECT_EQ(p, two);  // the same split as two threads
    }
  }
}

TEST(StabilityPredictor, AgreesWithTheLabelsMostOfTheTime) {
  const Dataset& d = test::smallDataset();
  const StabilityPredictor predictor(test::smallModel());
  int right = 0, n = 0, stable = 0;
  for (int i = 0; i < d.rows; ++i)
    if (d.isTest(i)) {
      right += (predictor.probability(d.features(i)) > 0.5f) == d.stable(i);
      stable += d.stable(i);
      ++n;
    }
  // Above the majority rate (about 79 % of the samples are stable) by a margin: a predictor
  // that always answers "stable" fails.
  const double majority = std::max(double(stable), double(n - stable)) / n;
  EXPECT_GT(double(right) / n, majority + 0.05) << "majority rate " << majority;
}

}  // namespace lw
