#include "stability_predictor.h"

#include <thread>

namespace lw {

StabilityPredictor::StabilityPredictor(const TrainedModel& model) {
  const int latent = model.latent.latent();
  net_ = model.latent.encoder;
  // x_std = (x - mean) / std  =>  W x_std + b = (W diag(1/std)) x + (b - W (mean / std)).
  nn::Dense<float>& first = net_.layers.front();
  const Eigen::VectorXf inv_std = model.standardizer.std_dev.cwiseInverse().cast<float>();
  const Eigen::VectorXf mean = model.standardizer.mean.cast<float>();
  first.bias -= first.weight * mean.cwiseProduct(inv_std);
  first.weight = first.weight * inv_std.asDiagonal();
  nn::Dense<float>& head = net_.layers.back();
  head.weight = Eigen::MatrixXf(head.weight.topRows(latent));
  head.bias = Eigen::VectorXf(head.bias.head(latent));
  for (const auto& layer : model.latent.stability.layers) net_.layers.push_back(layer);
}

Eigen::VectorXf StabilityPredictor::logits(const Eigen::MatrixXf& xs) const {
  // Inference only: blocks of 128 samples keep every activation in cache, and bias and ELU
  // are applied in place instead of through the training workspace.
  constexpr int kBlock = 128;
  const int n = int(xs.cols());
  Eigen::VectorXf out(n);
  Eigen::MatrixXf a, b;
  for (int begin = 0; begin < n; begin += kBlock) {
    const int cols = std::min(kBlock, n - begin);
    a = xs.middleCols(begin, cols);
    for (const auto& layer : net_.layers) {
      b.noalias() = layer.weight * a;
      b.colwise() += layer.bias;
      if (layer.activation == nn::Activation::Elu) b = (b.array().max(0.f) + b.array().min(0.f).exp() - 1.f).matrix();
      a.swap(b);
    }
    out.segment(begin, cols) = a.row(0).transpose();
  }
  return out;
}

float StabilityPredictor::probability(const FeatureVector& x) const {
  Eigen::VectorXf h = x.cast<float>();
  for (const auto& layer : net_.layers) {
    Eigen::VectorXf a = layer.bias;
    a.noalias() += layer.weight * h;
    if (layer.activation == nn::Activation::Elu) a = (a.array().max(0.f) + a.array().min(0.f).exp() - 1.f).matrix();
    h.swap(a);
  }
  return nn::sigmoid(h[0]);
}

Eigen::VectorXf StabilityPredictor::probabilities(const Eigen::MatrixXd& xs, int threads) const {
  WorkerPool pool(std::max(1, std::min(threads, int(xs.cols()) / 64 + 1)));
  return probabilities(xs, pool);
}

Eigen::VectorXf StabilityPredictor::probabilities(const Eigen::MatrixXd& xs, WorkerPool& pool) const {
  const int n = int(xs.cols());
  Eigen::VectorXf out(n);
  const int parts = std::max(1, std::min(pool.threads(), n / 64 + 1));
  pool.run([&](int t) {
    const int begin = n * t / parts, end = n * (t + 1) / parts;
    if (t < parts && end > begin)
      out.segment(begin, end - begin) = logits(xs.middleCols(begin, end - begin).cast<float>()).unaryExpr(
          [](float l) { return nn::sigmoid(l); });
  });
  return out;
}

}  // namespace lw
