// A small dense-network module on Eigen: fully connected layers with ELU, batched forward and
// backward passes (gradients for parameters and for inputs), seeded initialisation and Adam.
// Templated on the scalar: training and inference use float, the gradient tests use double.
// Batches are column-major: one column per sample (features x batch).
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <type_traits>
#include <vector>

#include "random.h"

namespace lw::nn {

enum class Activation { Linear, Elu };

template <typename S>
using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

template <typename S>
struct Dense {
  Matrix<S> weight;  // out x in
  Vector<S> bias;    // out
  Activation activation = Activation::Linear;
  int inputs() const { return int(weight.cols()); }
  int outputs() const { return int(weight.rows()); }
};

// A stack of dense layers; the network's parameters. Immutable while it is evaluated.
template <typename S>
struct Mlp {
  std::vector<Dense<S>> layers;
  int inputs() const { return layers.front().inputs(); }
  int outputs() const { return layers.back().outputs(); }
  std::size_t parameterCount() const {
    std::size_t n = 0;
    for (const auto& l : layers) n += std::size_t(l.weight.size() + l.bias.size());
    return n;
  }
};

// Hidden sizes with ELU, then a linear output layer; He-style init scaled for ELU, zero bias.
template <typename S>
Mlp<S> makeMlp(int inputs, const std::vector<int>& hidden, int outputs, Rng& rng) {
  Mlp<S> net;
  int in = inputs;
  auto add = [&](int out, Activation act) {
    Dense<S> d;
    d.weight.resize(out, in);
    const double scale = std::sqrt((act == Activation::Elu ? 2.0 : 1.0) / double(in));
    for (int c = 0; c < in; ++c)
      for (int r = 0; r < out; ++r) d.weight(r, c) = S(rng.normal() * scale);
    d.bias = Vector<S>::Zero(out);
    d.activation = act;
    net.layers.push_back(std::move(d));
    in = out;
  };
  for (int h : hidden) add(h, Activation::Elu);
  add(outputs, Activation::Linear);
  return net;
}

// What a forward pass keeps for the backward pass: each layer's input and pre-activation.
template <typename S>
struct MlpWorkspace {
  std::vector<Matrix<S>> inputs;  // inputs[l] is the input of layer l
  std::vector<Matrix<S>> pre;     // pre[l] = W_l inputs[l] + b_l
  Matrix<S> output;
};

template <typename S>
void applyActivation(Activation act, const Matrix<S>& pre, Matrix<S>& post) {
  if (act == Activation::Linear) {
    post = pre;
    return;
  }
  // ELU as max(v, 0) + exp(min(v, 0)) - 1: every operation vectorises (a select() or expm1
  // falls back to scalar code, 13x slower); the error near zero is one ulp of 1.
  post = (pre.array().max(S(0)) + pre.array().min(S(0)).exp() - S(1)).matrix();
}

template <typename S>
const Matrix<S>& forward(const Mlp<S>& net, const Matrix<S>& input, MlpWorkspace<S>& ws) {
  const std::size_t n = net.layers.size();
  ws.inputs.resize(n);
  ws.pre.resize(n);
  ws.inputs[0] = input;
  for (std::size_t l = 0; l < n; ++l) {
    const Dense<S>& d = net.layers[l];
    ws.pre[l].noalias() = d.weight * ws.inputs[l];
    ws.pre[l].colwise() += d.bias;
    applyActivation(d.activation, ws.pre[l], l + 1 < n ? ws.inputs[l + 1] : ws.output);
  }
  return ws.output;
}

// Gradients of a loss with respect to every parameter, laid out like the network.
template <typename S>
struct MlpGradient {
  std::vector<Matrix<S>> weight;
  std::vector<Vector<S>> bias;
  explicit MlpGradient(const Mlp<S>& net = {}) { reset(net); }
  void reset(const Mlp<S>& net) {
    weight.resize(net.layers.size());
    bias.resize(net.layers.size());
    for (std::size_t l = 0; l < net.layers.size(); ++l) {
      weight[l] = Matrix<S>::Zero(net.layers[l].outputs(), net.layers[l].inputs());
      bias[l] = Vector<S>::Zero(net.layers[l].outputs());
    }
  }
  void setZero() {
    for (auto& w : weight) w.setZero();
    for (auto& b : bias) b.setZero();
  }
  MlpGradient& operator+=(const MlpGradient& o) {
    for (std::size_t l = 0; l < weight.size(); ++l) {
      weight[l] += o.weight[l];
      bias[l] += o.bias[l];
    }
    return *this;
  }
};

// Back-propagates d loss / d output. Adds parameter gradients into `grad` (if given) and
// writes d loss / d input into `grad_input` (if given).
template <typename S>
void backward(const Mlp<S>& net, const MlpWorkspace<S>& ws, const std::type_identity_t<Matrix<S>>& grad_output,
              std::type_identity_t<MlpGradient<S>>* grad, std::type_identity_t<Matrix<S>>* grad_input) {
  Matrix<S> delta = grad_output;
  for (std::size_t l = net.layers.size(); l-- > 0;) {
    const Dense<S>& d = net.layers[l];
    if (d.activation == Activation::Elu)
      delta.array() *= ws.pre[l].array().min(S(0)).exp();  // ELU'(v) = exp(min(v, 0))
    if (grad) {
      grad->weight[l].noalias() += delta * ws.inputs[l].transpose();
      grad->bias[l] += delta.rowwise().sum();
    }
    if (l > 0 || grad_input) {
      Matrix<S> next = d.weight.transpose() * delta;
      delta.swap(next);
    }
  }
  if (grad_input) *grad_input = std::move(delta);
}

// Adam (Kingma and Ba 2015) with bias correction, over one network's parameters.
template <typename S>
class Adam {
 public:
  explicit Adam(const Mlp<S>& net, double lr = 1e-3, double beta1 = 0.9, double beta2 = 0.999, double eps = 1e-8)
      : m_(net), v_(net), lr_(lr), beta1_(beta1), beta2_(beta2), eps_(eps) {}
  void step(Mlp<S>& net, const MlpGradient<S>& g) {
    ++t_;
    const S c1 = S(1.0 / (1.0 - std::pow(beta1_, t_))), c2 = S(1.0 / (1.0 - std::pow(beta2_, t_)));
    const S b1 = S(beta1_), b2 = S(beta2_), lr = S(lr_), eps = S(eps_);
    auto update = [&](auto& param, auto& m, auto& v, const auto& grad) {
      m.array() = b1 * m.array() + (S(1) - b1) * grad.array();
      v.array() = b2 * v.array() + (S(1) - b2) * grad.array().square();
      param.array() -= lr * (m.array() * c1) / ((v.array() * c2).sqrt() + eps);
    };
    for (std::size_t l = 0; l < net.layers.size(); ++l) {
      update(net.layers[l].weight, m_.weight[l], v_.weight[l], g.weight[l]);
      update(net.layers[l].bias, m_.bias[l], v_.bias[l], g.bias[l]);
    }
  }
  void setLearningRate(double lr) { lr_ = lr; }

 private:
  MlpGradient<S> m_, v_;
  double lr_, beta1_, beta2_, eps_;
  int t_ = 0;
};

// Numerically stable pieces of the losses.
template <typename S>
S sigmoid(S x) {
  return x >= S(0) ? S(1) / (S(1) + std::exp(-x)) : std::exp(x) / (S(1) + std::exp(x));
}
// BCE of a logit against a target in [0, 1]: softplus(l) - t l.
template <typename S>
S bceWithLogit(S logit, S target) {
  const S softplus = logit > S(0) ? logit + std::log1p(std::exp(-logit)) : std::log1p(std::exp(logit));
  return softplus - target * logit;
}

template <typename S, typename T>
Mlp<T> castMlp(const Mlp<S>& net) {
  Mlp<T> out;
  for (const auto& l : net.layers) out.layers.push_back({l.weight.template cast<T>(), l.bias.template cast<T>(), l.activation});
  return out;
}

}  // namespace lw::nn
