#include "activation_maximisation.h"

#include <cmath>
#include <thread>

namespace lw {
namespace {
using MatF = nn::Matrix<float>;

struct PredictorPass {
  MatF stability, stance;  // logits: 1 x n and 4 x n
  nn::MlpWorkspace<float> ws_stability, ws_stance, ws_classifier;
};

// Predictor outputs at the current variable (z or standardised x), kept for the backward pass.
void predict(const TrainedModel& m, AmSpace space, const MatF& v, PredictorPass& p) {
  if (space == AmSpace::Latent) {
    p.stability = nn::forward(m.latent.stability, v, p.ws_stability);
    p.stance = nn::forward(m.latent.stance, v, p.ws_stance);
  } else {
    const MatF& out = nn::forward(m.classifier, v, p.ws_classifier);
    p.stability = out.topRows(1);
    p.stance = out.bottomRows(kStanceOutputs);
  }
}

MatF backpropagate(const TrainedModel& m, AmSpace space, PredictorPass& p, const MatF& d_stability, const MatF& d_stance) {
  MatF grad;
  if (space == AmSpace::Latent) {
    MatF g_stance;
    nn::backward(m.latent.stability, p.ws_stability, d_stability, nullptr, &grad);
    nn::backward(m.latent.stance, p.ws_stance, d_stance, nullptr, &g_stance);
    grad += g_stance;
  } else {
    MatF d_out(1 + kStanceOutputs, d_stability.cols());
    d_out.topRows(1) = d_stability;
    d_out.bottomRows(kStanceOutputs) = d_stance;
    nn::backward(m.classifier, p.ws_classifier, d_out, nullptr, &grad);
  }
  return grad;
}

void runBlock(const TrainedModel& m, AmSpace space, const std::vector<FeatureVector>& x0, const std::vector<AmTerm>& terms,
              const AmOptions& o, int begin, int end, std::vector<AmEpisode>& out) {
  const int n = end - begin;
  if (n <= 0) return;
  const Standardizer& st = m.standardizer;
  MatF x0_std(kFeatureDim, n);
  for (int c = 0; c < n; ++c) x0_std.col(c) = st.apply(x0[std::size_t(begin + c)]).cast<float>();
  MatF v, offset;
  if (space == AmSpace::Latent) {
    v = encodeMean(m.latent, x0_std);
    offset = x0_std - decode(m.latent, v);
  } else {
    v = x0_std;
  }
  const int dim = int(v.rows());
  MatF adam_m = MatF::Zero(dim, n), adam_v = MatF::Zero(dim, n);
  std::vector<int> adam_t(n, 0);
  std::vector<bool> held(n, false);
  for (int c = 0; c < n; ++c) {
    AmEpisode& e = out[std::size_t(begin + c)];
    e.commanded.reserve(std::size_t(o.ticks) + 1);
    if (space == AmSpace::Latent) e.z0 = v.col(c).cast<double>();
  }
  PredictorPass pass;
  for (int t = 0; t <= o.ticks; ++t) {
    // The state commanded at this tick.
    MatF state_std;
    if (space == AmSpace::Latent) {
      const float ramp = o.offset_ramp_ticks > 0 ? std::max(0.f, 1.f - float(t) / float(o.offset_ramp_ticks)) : 0.f;
      state_std = decode(m.latent, v) + ramp * offset;
    } else {
      state_std = v;
    }
    predict(m, space, v, pass);
    MatF d_stability = MatF::Zero(1, n), d_stance = MatF::Zero(kStanceOutputs, n);
    for (int c = 0; c < n; ++c) {
      AmEpisode& e = out[std::size_t(begin + c)];
      e.commanded.push_back(t == 0 ? x0[std::size_t(begin + c)] : st.invert(state_std.col(c).cast<double>()));
      PredictorOutputs outputs;
      outputs.stability_logit = pass.stability(0, c);
      std::array<double, kStanceOutputs> probs{};
      for (int k = 0; k < kStanceOutputs; ++k) {
        outputs.stance_logits[k] = pass.stance(k, c);
        probs[k] = nn::sigmoid(outputs.stance_logits[k]);
      }
      const double p = nn::sigmoid(outputs.stability_logit);
      e.p_stable.push_back(p);
      e.stance_probability.push_back(probs);
      PredictorOutputs grad;
      std::vector<double> values;
      evaluateTerms(terms, outputs, grad, &values);
      e.term_values.push_back(values);
      if (!held[c] && o.stop_probability > 0 && p > o.stop_probability) {
        held[c] = true;
        e.hold_tick = t;
      }
      if (held[c] || t == o.ticks) continue;
      d_stability(0, c) = float(grad.stability_logit);
      for (int k = 0; k < kStanceOutputs; ++k) d_stance(k, c) = float(grad.stance_logits[k]);
    }
    if (t == o.ticks) break;
    const MatF g = backpropagate(m, space, pass, d_stability, d_stance);
    for (int c = 0; c < n; ++c) {
      if (held[c]) continue;
      const auto gc = g.col(c);
      switch (o.optimiser) {
        case AmOptimiser::NormalisedGd: {
          const float norm = gc.norm();
          if (norm > 0) v.col(c) -= float(o.step) * gc / norm;
          break;
        }
        case AmOptimiser::PlainGd:
          v.col(c) -= float(o.step) * gc;
          break;
        case AmOptimiser::Adam: {
          const int k = ++adam_t[c];
          adam_m.col(c) = 0.9f * adam_m.col(c) + 0.1f * gc;
          adam_v.col(c) = 0.999f * adam_v.col(c) + 0.001f * gc.cwiseProduct(gc);
          const float c1 = 1.f / (1.f - std::pow(0.9f, float(k))), c2 = 1.f / (1.f - std::pow(0.999f, float(k)));
          v.col(c).array() -= float(o.step) * (adam_m.col(c).array() * c1) / ((adam_v.col(c).array() * c2).sqrt() + 1e-8f);
          break;
        }
      }
    }
  }
  if (space == AmSpace::Latent)
    for (int c = 0; c < n; ++c) out[std::size_t(begin + c)].z_final = v.col(c).cast<double>();
}
}  // namespace

std::vector<AmEpisode> runActivationMaximisation(const TrainedModel& model, AmSpace space,
                                                 const std::vector<FeatureVector>& x0, const std::vector<AmTerm>& terms,
                                                 const AmOptions& options) {
  std::vector<AmEpisode> episodes(x0.size());
  const int n = int(x0.size());
  const int threads = std::max(1, std::min(options.threads, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(runBlock, std::cref(model), space, std::cref(x0), std::cref(terms), std::cref(options), n * t / threads,
                      n * (t + 1) / threads, std::ref(episodes));
  runBlock(model, space, x0, terms, options, 0, n / threads, episodes);
  for (auto& th : pool) th.join();
  return episodes;
}

}  // namespace lw
