// Fast inference of "is this snapshot stable?" with the latent model: encoder mean and the
// stability predictor only, in float, with the standardisation folded into the first layer.
// This is what the paper's timing claim (IV-C) measures against the LP.
#pragma once
#include <Eigen/Core>

#include "training.h"
#include "worker_pool.h"

namespace lw {

class StabilityPredictor {
 public:
  explicit StabilityPredictor(const TrainedModel& model);
  // p(stable) of one snapshot (unstandardised features, SI units).
  float probability(const FeatureVector& x) const;
  // p(stable) of every column of `xs` (51 x n), split over `threads` threads.
  Eigen::VectorXf probabilities(const Eigen::MatrixXd& xs, int threads = 1) const;
  // The same on a pool's threads: callers that check batch after batch keep one pool, since
  // starting threads per batch costs about a sixth of a 1,000-sample batch.
  Eigen::VectorXf probabilities(const Eigen::MatrixXd& xs, WorkerPool& pool) const;

 private:
  Eigen::VectorXf logits(const Eigen::MatrixXf& xs) const;
  nn::Mlp<float> net_;  // folded encoder (mean rows only) followed by the stability predictor
};

}  // namespace lw
