#include "am_session.h"

#include <cmath>

namespace lw {
namespace {
using MatF = nn::Matrix<float>;
}

AmSession::AmSession(const TrainedModel& model, AmSpace space, const FeatureVector& x0, const AmOptions& options)
    : model_(model), space_(space), options_(options), x0_(x0) {
  const MatF x0_std = model.standardizer.apply(x0).cast<float>();
  if (space == AmSpace::Latent) {
    v_ = encodeMean(model.latent, x0_std);
    offset_ = x0_std - decode(model.latent, v_);
  } else {
    v_ = x0_std;
  }
  adam_m_ = MatF::Zero(v_.rows(), 1);
  adam_v_ = MatF::Zero(v_.rows(), 1);
}

AmTickResult AmSession::tick(const std::vector<AmTerm>& terms) {
  AmTickResult r;
  const int t = tick_;
  nn::MlpWorkspace<float> ws_a, ws_b;
  MatF stability, stance;
  if (space_ == AmSpace::Latent) {
    const float ramp =
        options_.offset_ramp_ticks > 0 ? std::max(0.f, 1.f - float(t) / float(options_.offset_ramp_ticks)) : 0.f;
    r.commanded = t == 0 ? x0_ : model_.standardizer.invert((decode(model_.latent, v_) + ramp * offset_).col(0).cast<double>());
    stability = nn::forward(model_.latent.stability, v_, ws_a);
    stance = nn::forward(model_.latent.stance, v_, ws_b);
  } else {
    r.commanded = t == 0 ? x0_ : model_.standardizer.invert(v_.col(0).cast<double>());
    const MatF out = nn::forward(model_.classifier, v_, ws_a);
    stability = out.topRows(1);
    stance = out.bottomRows(kStanceOutputs);
  }
  PredictorOutputs outputs, grad;
  outputs.stability_logit = stability(0, 0);
  for (int k = 0; k < kStanceOutputs; ++k) {
    outputs.stance_logits[k] = stance(k, 0);
    r.stance_probability[k] = nn::sigmoid(outputs.stance_logits[k]);
  }
  r.p_stable = nn::sigmoid(outputs.stability_logit);
  r.loss = evaluateTerms(terms, outputs, grad, &r.term_values);
  if (!held_ && options_.stop_probability > 0 && r.p_stable > options_.stop_probability) held_ = true;
  r.held = held_;
  ++tick_;
  if (held_) return r;
  MatF d_stability(1, 1), d_stance(kStanceOutputs, 1), g;
  d_stability(0, 0) = float(grad.stability_logit);
  for (int k = 0; k < kStanceOutputs; ++k) d_stance(k, 0) = float(grad.stance_logits[k]);
  if (space_ == AmSpace::Latent) {
    MatF g_stance;
    nn::backward(model_.latent.stability, ws_a, d_stability, nullptr, &g);
    nn::backward(model_.latent.stance, ws_b, d_stance, nullptr, &g_stance);
    g += g_stance;
  } else {
    MatF d_out(1 + kStanceOutputs, 1);
    d_out.topRows(1) = d_stability;
    d_out.bottomRows(kStanceOutputs) = d_stance;
    nn::backward(model_.classifier, ws_a, d_out, nullptr, &g);
  }
  switch (options_.optimiser) {
    case AmOptimiser::NormalisedGd: {
      const float norm = g.norm();
      if (norm > 0) v_ -= float(options_.step) * g / norm;
      break;
    }
    case AmOptimiser::PlainGd:
      v_ -= float(options_.step) * g;
      break;
    case AmOptimiser::Adam: {
      const int k = ++adam_t_;
      adam_m_ = 0.9f * adam_m_ + 0.1f * g;
      adam_v_ = 0.999f * adam_v_ + 0.001f * g.cwiseProduct(g);
      const float c1 = 1.f / (1.f - std::pow(0.9f, float(k))), c2 = 1.f / (1.f - std::pow(0.999f, float(k)));
      v_.array() -= float(options_.step) * (adam_m_.array() * c1) / ((adam_v_.array() * c2).sqrt() + 1e-8f);
      break;
    }
  }
  return r;
}

Eigen::VectorXd AmSession::latentCode() const {
  if (space_ == AmSpace::Latent) return v_.col(0).cast<double>();
  return encodeMean(model_.latent, v_).col(0).cast<double>();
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
