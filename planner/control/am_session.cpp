#include "am_session.h"

#include <cmath>

namespace lw {
namespace {
using MatF = nn::Matrix<float>;
}

AmSession::AmSession(const TrainedModel& model, AmSpace space, const std::vector<FeatureVector>& x0, const AmOptions& options)
    : model_(model), space_(space), options_(options), x0_(x0) {
  checkSettings(amSettings(), options, "AM");
  const int n = int(x0.size());
  MatF x0_std(kFeatureDim, n);
  for (int c = 0; c < n; ++c) x0_std.col(c) = model.standardizer.apply(x0[std::size_t(c)]).cast<float>();
  if (space == AmSpace::Latent) {
    v_ = encodeMean(model.latent, x0_std);
    offset_ = x0_std - decode(model.latent, v_);
  } else {
    v_ = x0_std;
  }
  adam_m_ = MatF::Zero(v_.rows(), n);
  adam_v_ = MatF::Zero(v_.rows(), n);
  adam_t_.assign(std::size_t(n), 0);
  held_.assign(std::size_t(n), false);
}

std::vector<AmTickResult> AmSession::tick(const std::vector<AmTerm>& terms, bool advance) {
  const int n = episodes(), t = tick_;
  std::vector<AmTickResult> results(static_cast<std::size_t>(n));
  nn::MlpWorkspace<float> ws_a, ws_b;
  MatF stability, stance, state_std;
  if (space_ == AmSpace::Latent) {
    const float ramp = options_.offset_ramp_ticks > 0 ? std::max(0.f, 1.f - float(t) / float(options_.offset_ramp_ticks)) : 0.f;
    state_std = decode(model_.latent, v_) + ramp * offset_;
    stability = nn::forward(model_.latent.stability, v_, ws_a);
    stance = nn::forward(model_.latent.stance, v_, ws_b);
  } else {
    state_std = v_;
    const MatF out = nn::forward(model_.classifier, v_, ws_a);
    stability = out.topRows(1);
    stance = out.bottomRows(kStanceOutputs);
  }
  MatF d_stability = MatF::Zero(1, n), d_stance = MatF::Zero(kStanceOutputs, n);
  bool any_active = false;
  for (int c = 0; c < n; ++c) {
    AmTickResult& r = results[std::size_t(c)];
    r.commanded = t == 0 ? x0_[std::size_t(c)] : model_.standardizer.invert(state_std.col(c).cast<double>());
    PredictorOutputs outputs, grad;
    outputs.stability_logit = stability(0, c);
    for (int k = 0; k < kStanceOutputs; ++k) {
      outputs.stance_logits[std::size_t(k)] = stance(k, c);
      r.stance_probability[std::size_t(k)] = nn::sigmoid(outputs.stance_logits[std::size_t(k)]);
    }
    r.p_stable = nn::sigmoid(outputs.stability_logit);
    r.loss = evaluateTerms(terms, outputs, grad, &r.term_values);
    // Hold once the robot is predicted stable and every other goal (a stance term) is met.
    bool goals_met = true;
    for (std::size_t k = 0; k < terms.size(); ++k)
      if (terms[k].name != "stability" && r.term_values[k] > options_.stop_term_value) goals_met = false;
    if (!held_[std::size_t(c)] && options_.stop_probability > 0 && r.p_stable > options_.stop_probability && goals_met)
      held_[std::size_t(c)] = true;
    r.held = held_[std::size_t(c)];
    if (r.held) continue;
    any_active = true;
    d_stability(0, c) = float(grad.stability_logit);
    for (int k = 0; k < kStanceOutputs; ++k) d_stance(k, c) = float(grad.stance_logits[std::size_t(k)]);
  }
  ++tick_;
  if (!any_active || !advance) return results;
  MatF g;
  if (space_ == AmSpace::Latent) {
    MatF g_stance;
    nn::backward(model_.latent.stability, ws_a, d_stability, nullptr, &g);
    nn::backward(model_.latent.stance, ws_b, d_stance, nullptr, &g_stance);
    g += g_stance;
  } else {
    MatF d_out(1 + kStanceOutputs, n);
    d_out.topRows(1) = d_stability;
    d_out.bottomRows(kStanceOutputs) = d_stance;
    nn::backward(model_.classifier, ws_a, d_out, nullptr, &g);
  }
  for (int c = 0; c < n; ++c) {
    if (held_[std::size_t(c)]) continue;
    const auto gc = g.col(c);
    switch (options_.optimiser) {
      case AmOptimiser::NormalisedGd: {
        const float norm = gc.norm();
        if (norm > 0) v_.col(c) -= float(options_.step) * gc / norm;
        break;
      }
      case AmOptimiser::PlainGd:
        v_.col(c) -= float(options_.step) * gc;
        break;
      case AmOptimiser::Adam: {
        const int k = ++adam_t_[std::size_t(c)];
        adam_m_.col(c) = 0.9f * adam_m_.col(c) + 0.1f * gc;
        adam_v_.col(c) = 0.999f * adam_v_.col(c) + 0.001f * gc.cwiseProduct(gc);
        const float c1 = 1.f / (1.f - std::pow(0.9f, float(k))), c2 = 1.f / (1.f - std::pow(0.999f, float(k)));
        v_.col(c).array() -= float(options_.step) * (adam_m_.col(c).array() * c1) / ((adam_v_.col(c).array() * c2).sqrt() + 1e-8f);
        break;
      }
    }
  }
  return results;
}

Eigen::VectorXd AmSession::latentCode(int episode) const {
  if (space_ == AmSpace::Latent) return v_.col(episode).cast<double>();
  return encodeMean(model_.latent, MatF(v_.col(episode))).col(0).cast<double>();
}

double latentStableProbability(const TrainedModel& model, const FeatureVector& x) {
  const MatF z = encodeMean(model.latent, MatF(model.standardizer.apply(x).cast<float>()));
  return nn::sigmoid(double(predictorLogits(model.latent.stability, z)(0, 0)));
}

Eigen::MatrixXd latentCodes(const TrainedModel& model, const std::vector<FeatureVector>& xs) {
  MatF x(kFeatureDim, Eigen::Index(xs.size()));
  for (std::size_t c = 0; c < xs.size(); ++c) x.col(Eigen::Index(c)) = model.standardizer.apply(xs[c]).cast<float>();
  return encodeMean(model.latent, x).transpose().cast<double>();
}

}  // namespace lw
