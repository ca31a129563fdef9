// Gradients of every layer and of each full loss against central finite differences (double).
#include <gtest/gtest.h>

#include "latent_model.h"

namespace lw {
namespace {
using MatD = nn::Matrix<double>;

MatD randomMatrix(int rows, int cols, Rng& rng, double scale = 1.0) {
  MatD m(rows, cols);
  for (int c = 0; c < cols; ++c)
    for (int r = 0; r < rows; ++r) m(r, c) = scale * rng.normal();
  return m;
}

// L = sum(weights .* output): its gradient w.r.t. the output is `weights`.
double probeLoss(const nn::Mlp<double>& net, const MatD& x, const MatD& weights) {
  nn::MlpWorkspace<double> ws;
  return (nn::forward(net, x, ws).array() * weights.array()).sum();
}

template <typename Loss>
void expectParameterGradients(nn::Mlp<double>& net, const nn::MlpGradient<double>& analytic, Loss loss, Rng& rng,
                              double tol) {
  const double h = 1e-6;
  for (std::size_t l = 0; l < net.layers.size(); ++l) {
    for (int trial = 0; trial < 12; ++trial) {
      auto& w = net.layers[l].weight;
      const int r = rng.index(int(w.rows())), c = rng.index(int(w.cols()));
      const double keep = w(r, c);
      w(r, c) = keep + h;
      const double up = loss();
      w(r, c) = keep - h;
      const double down = loss();
      w(r, c) = keep;
      EXPECT_NEAR(analytic.weight[l](r, c), (up - down) / (2 * h), tol * (1 + std::abs((up - down) / (2 * h))))
          << "layer " << l << " weight " << r << "," << c;
      auto& b = net.layers[l].bias;
      const int k = rng.index(int(b.size()));
      const double keep_b = b[k];
      b[k] = keep_b + h;
      const double up_b = loss();
      b[k] = keep_b - h;
      const double down_b = loss();
      b[k] = keep_b;
      EXPECT_NEAR(analytic.bias[l][k], (up_b - down_b) / (2 * h), tol * (1 + std::abs((up_b - down_b) / (2 * h))))
          << "layer " << l << " bias " << k;
    }
  }
}

template <typename Loss>
void expectInputGradient(MatD& x, const MatD& analytic, Loss loss, Rng& rng, double tol) {
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const int r = rng.index(int(x.rows())), c = rng.index(int(x.cols()));
    const double keep = x(r, c);
    x(r, c) = keep + h;
    const double up = loss();
    x(r, c) = keep - h;
    const double down = loss();
    x(r, c) = keep;
    EXPECT_NEAR(analytic(r, c), (up - down) / (2 * h), tol * (1 + std::abs((up - down) / (2 * h)))) << r << "," << c;
  }
}
}  // namespace

TEST(NeuralNetwork, DenseLayerGradientsMatchFiniteDifferences) {
  for (auto act : {nn::Activation::Linear, nn::Activation::Elu}) {
    Rng rng(11);
    nn::Mlp<double> net;
    net.layers.push_back({randomMatrix(7, 5, rng), randomMatrix(7, 1, rng), act});
    MatD x = randomMatrix(5, 9, rng), probe = randomMatrix(7, 9, rng);
    nn::MlpWorkspace<double> ws;
    nn::forward(net, x, ws);
    nn::MlpGradient<double> grad(net);
    MatD grad_x;
    nn::backward(net, ws, probe, &grad, &grad_x);
    expectParameterGradients(net, grad, [&] { return probeLoss(net, x, probe); }, rng, 1e-6);
    expectInputGradient(x, grad_x, [&] { return probeLoss(net, x, probe); }, rng, 1e-6);
  }
}

TEST(NeuralNetwork, DeepMlpGradientsMatchFiniteDifferences) {
  Rng rng(12);
  nn::Mlp<double> net = nn::makeMlp<double>(6, {16, 16, 16}, 3, rng);
  MatD x = randomMatrix(6, 10, rng), probe = randomMatrix(3, 10, rng);
  nn::MlpWorkspace<double> ws;
  nn::forward(net, x, ws);
  nn::MlpGradient<double> grad(net);
  MatD grad_x;
  nn::backward(net, ws, probe, &grad, &grad_x);
  expectParameterGradients(net, grad, [&] { return probeLoss(net, x, probe); }, rng, 1e-6);
  expectInputGradient(x, grad_x, [&] { return probeLoss(net, x, probe); }, rng, 1e-6);
}

TEST(NeuralNetwork, EluIsContinuousWithUnitSlopeAtZero) {
  MatD pre(1, 3), post;
  pre << -1e-9, 0.0, 1e-9;
  nn::applyActivation(nn::Activation::Elu, pre, post);
  EXPECT_NEAR(post(0, 0), -1e-9, 1e-15);
  EXPECT_NEAR(post(0, 2), 1e-9, 1e-15);
  pre(0, 0) = -50;
  nn::applyActivation(nn::Activation::Elu, pre, post);
  EXPECT_NEAR(post(0, 0), -1.0, 1e-12);
}

TEST(NeuralNetwork, BceWithLogitIsStableForLargeLogits) {
  EXPECT_NEAR(nn::bceWithLogit(100.0, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(nn::bceWithLogit(-100.0, 1.0), 100.0, 1e-9);
  EXPECT_NEAR(nn::bceWithLogit(0.0, 0.5), std::log(2.0), 1e-12);
  EXPECT_NEAR(nn::sigmoid(-800.0), 0.0, 1e-300);
  EXPECT_NEAR(nn::sigmoid(800.0), 1.0, 1e-15);
}

class FullLoss : public ::testing::Test {
 protected:
  void SetUp() override {
    Rng rng(21);
    NetworkSizes sizes{8, {32, 32}, {16, 16, 16}};
    model = makeLatentModel<double>(sizes, rng);
    classifier = makeInputClassifier<double>(sizes, rng);
    const int n = 12;
    x = randomMatrix(kFeatureDim, n, rng);
    y = MatD(1, n);
    s = MatD(kStanceOutputs, n);
    for (int c = 0; c < n; ++c) {
      y(0, c) = c % 2;
      const auto bits = stanceBits(c % kStances);
      for (int k = 0; k < 4; ++k) s(k, c) = bits[k];
    }
    eps = randomMatrix(8, n, rng);
  }
  LatentModel<double> model;
  nn::Mlp<double> classifier;
  MatD x, y, s, eps;
  LossWeights weights{0.3, 1.5, 0.7};
};

TEST_F(FullLoss, LatentModelLossGradientsMatchFiniteDifferences) {
  const int batch = int(x.cols());
  LatentModelGradient<double> grad(model);
  MatD grad_x;
  const LatentLoss loss = latentModelLoss<double>(model, x, y, s, eps, weights, batch, &grad, &grad_x);
  EXPECT_NEAR(loss.total, loss.mse + 0.3 * loss.kl + 1.5 * loss.bce_stability + 0.7 * loss.bce_stance, 1e-12);
  auto value = [&] { return latentModelLoss<double>(model, x, y, s, eps, weights, batch, nullptr).total; };
  Rng rng(5);
  expectParameterGradients(model.encoder, grad.encoder, value, rng, 1e-5);
  expectParameterGradients(model.decoder, grad.decoder, value, rng, 1e-5);
  expectParameterGradients(model.stability, grad.stability, value, rng, 1e-5);
  expectParameterGradients(model.stance, grad.stance, value, rng, 1e-5);
  expectInputGradient(x, grad_x, value, rng, 1e-5);
}

TEST_F(FullLoss, ChunkedGradientsSumToTheFullBatchGradient) {
  const int batch = int(x.cols());
  LatentModelGradient<double> full(model), parts(model), part(model);
  latentModelLoss<double>(model, x, y, s, eps, weights, batch, &full);
  for (int c0 = 0; c0 < batch; c0 += 5) {
    const int cn = std::min(5, batch - c0);
    latentModelLoss<double>(model, x.middleCols(c0, cn), y.middleCols(c0, cn), s.middleCols(c0, cn),
                            eps.middleCols(c0, cn), weights, batch, &parts);
  }
  for (std::size_t l = 0; l < full.encoder.weight.size(); ++l)
    EXPECT_LT((full.encoder.weight[l] - parts.encoder.weight[l]).norm(), 1e-12 * (1 + full.encoder.weight[l].norm()));
  for (std::size_t l = 0; l < full.decoder.weight.size(); ++l)
    EXPECT_LT((full.decoder.weight[l] - parts.decoder.weight[l]).norm(), 1e-12 * (1 + full.decoder.weight[l].norm()));
}

TEST_F(FullLoss, InputClassifierLossGradientsMatchFiniteDifferences) {
  const int batch = int(x.cols());
  nn::MlpGradient<double> grad(classifier);
  MatD grad_x;
  inputClassifierLoss<double>(classifier, x, y, s, batch, &grad, &grad_x);
  auto value = [&] { return inputClassifierLoss<double>(classifier, x, y, s, batch, nullptr).total; };
  Rng rng(6);
  expectParameterGradients(classifier, grad, value, rng, 1e-5);
  expectInputGradient(x, grad_x, value, rng, 1e-5);
}

TEST(NeuralNetwork, AdamReducesAQuadratic) {
  Rng rng(3);
  nn::Mlp<double> net = nn::makeMlp<double>(3, {}, 2, rng);
  MatD x = randomMatrix(3, 20, rng), target = randomMatrix(2, 20, rng);
  nn::Adam<double> adam(net, 1e-2);
  auto loss = [&] {
    nn::MlpWorkspace<double> ws;
    return (nn::forward(net, x, ws) - target).squaredNorm();
  };
  const double before = loss();
  for (int it = 0; it < 500; ++it) {
    nn::MlpWorkspace<double> ws;
    const MatD out = nn::forward(net, x, ws);
    nn::MlpGradient<double> g(net);
    nn::backward(net, ws, MatD(2.0 * (out - target)), &g, nullptr);
    adam.step(net, g);
  }
  EXPECT_LT(loss(), 0.7 * before);
}

}  // namespace lw
