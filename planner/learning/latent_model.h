// The networks of the paper (III-A, IV-B): a VAE on x with a stability predictor and a stance
// predictor on z, trained jointly with Eq. 2; and the input-space classifier used by input-AM.
// Loss functions return values and fill gradients; they hold no state.
#pragma once
#include <vector>

#include "neural_network.h"
#include "snapshot.h"

namespace lw {

constexpr int kStanceOutputs = 4;

struct NetworkSizes {
  int latent = 64;                             // paper IV-B
  std::vector<int> vae_hidden{256, 256};       // encoder and decoder, ELU
  std::vector<int> predictor_hidden{64, 64, 64};  // stability, stance and input classifier, ELU
};

template <typename S>
struct LatentModel {
  nn::Mlp<S> encoder;    // x -> [mean; log-variance] of q(z|x)
  nn::Mlp<S> decoder;    // z -> x'
  nn::Mlp<S> stability;  // z -> logit of p(stable)
  nn::Mlp<S> stance;     // z -> 4 logits of the stance bits
  int latent() const { return decoder.inputs(); }
};

template <typename S>
LatentModel<S> makeLatentModel(const NetworkSizes& sizes, Rng& rng) {
  LatentModel<S> m;
  m.encoder = nn::makeMlp<S>(kFeatureDim, sizes.vae_hidden, 2 * sizes.latent, rng);
  m.decoder = nn::makeMlp<S>(sizes.latent, sizes.vae_hidden, kFeatureDim, rng);
  m.stability = nn::makeMlp<S>(sizes.latent, sizes.predictor_hidden, 1, rng);
  m.stance = nn::makeMlp<S>(sizes.latent, sizes.predictor_hidden, kStanceOutputs, rng);
  return m;
}

// The input classifier: x -> [stability logit; 4 stance logits].
template <typename S>
nn::Mlp<S> makeInputClassifier(const NetworkSizes& sizes, Rng& rng) {
  return nn::makeMlp<S>(kFeatureDim, sizes.predictor_hidden, 1 + kStanceOutputs, rng);
}

struct LossWeights {
  double beta = 0.2;  // KL weight (docs/method.md: 0.2 gives the paper's 3-4 active units)
  double mu1 = 1.0;   // stability BCE
  double mu2 = 1.0;   // stance BCE
};

struct LatentLoss {
  double total = 0, mse = 0, kl = 0, bce_stability = 0, bce_stance = 0;
};

template <typename S>
struct LatentModelGradient {
  nn::MlpGradient<S> encoder, decoder, stability, stance;
  explicit LatentModelGradient(const LatentModel<S>& m)
      : encoder(m.encoder), decoder(m.decoder), stability(m.stability), stance(m.stance) {}
  void setZero() {
    encoder.setZero();
    decoder.setZero();
    stability.setZero();
    stance.setZero();
  }
  LatentModelGradient& operator+=(const LatentModelGradient& o) {
    encoder += o.encoder;
    decoder += o.decoder;
    stability += o.stability;
    stance += o.stance;
    return *this;
  }
};

// Eq. 2 on a batch (one column per sample): MSE over standardised features and batch,
// beta * KL summed over latent units and averaged over the batch, mu1 * BCE(y), mu2 * BCE(s)
// averaged over outputs and batch. `eps` is the reparameterisation noise (latent x batch).
// Averages divide by `batch_size` (the full batch when this is one chunk of it).
// Gradients are added to `grad`; `grad_x` receives d loss / d x.
template <typename S>
LatentLoss latentModelLoss(const LatentModel<S>& m, const nn::Matrix<S>& x, const nn::Matrix<S>& y,
                           const nn::Matrix<S>& s, const nn::Matrix<S>& eps, const LossWeights& w, int batch_size,
                           LatentModelGradient<S>* grad, nn::Matrix<S>* grad_x = nullptr) {
  using M = nn::Matrix<S>;
  const int n = int(x.cols()), latent = m.latent();
  const S inv_b = S(1.0 / batch_size);
  nn::MlpWorkspace<S> enc_ws, dec_ws, stab_ws, stance_ws;
  const M& enc = nn::forward(m.encoder, x, enc_ws);
  const M mean = enc.topRows(latent);
  const M logvar = enc.bottomRows(latent);
  const M std_dev = (S(0.5) * logvar.array()).exp().matrix();
  const M z = mean + (std_dev.array() * eps.array()).matrix();
  const M& recon = nn::forward(m.decoder, z, dec_ws);
  const M& stab_logit = nn::forward(m.stability, z, stab_ws);
  const M& stance_logit = nn::forward(m.stance, z, stance_ws);

  LatentLoss loss;
  const M diff = recon - x;
  loss.mse = double(diff.squaredNorm()) / (double(kFeatureDim) * batch_size);
  loss.kl = 0.5 * double((mean.array().square() + logvar.array().exp() - logvar.array() - S(1)).sum()) / batch_size;
  for (int b = 0; b < n; ++b) {
    loss.bce_stability += double(nn::bceWithLogit(stab_logit(0, b), y(0, b))) / batch_size;
    for (int k = 0; k < kStanceOutputs; ++k)
      loss.bce_stance += double(nn::bceWithLogit(stance_logit(k, b), s(k, b))) / (double(kStanceOutputs) * batch_size);
  }
  loss.total = loss.mse + w.beta * loss.kl + w.mu1 * loss.bce_stability + w.mu2 * loss.bce_stance;
  if (!grad && !grad_x) return loss;

  const M d_recon = diff * S(2.0 / (double(kFeatureDim) * batch_size));
  const M d_stab = (stab_logit.unaryExpr([](S l) { return nn::sigmoid(l); }) - y) * S(w.mu1 * inv_b);
  const M d_stance = (stance_logit.unaryExpr([](S l) { return nn::sigmoid(l); }) - s) * S(w.mu2 * inv_b / kStanceOutputs);
  M dz_dec, dz_stab, dz_stance;
  nn::backward(m.decoder, dec_ws, d_recon, grad ? &grad->decoder : nullptr, &dz_dec);
  nn::backward(m.stability, stab_ws, d_stab, grad ? &grad->stability : nullptr, &dz_stab);
  nn::backward(m.stance, stance_ws, d_stance, grad ? &grad->stance : nullptr, &dz_stance);
  const M dz = dz_dec + dz_stab + dz_stance;
  M d_enc(2 * latent, n);
  const S beta = S(w.beta);
  d_enc.topRows(latent) = dz + beta * inv_b * mean;
  d_enc.bottomRows(latent) = (dz.array() * eps.array() * S(0.5) * std_dev.array() +
                              beta * inv_b * S(0.5) * (logvar.array().exp() - S(1)))
                                 .matrix();
  nn::backward(m.encoder, enc_ws, d_enc, grad ? &grad->encoder : nullptr, grad_x);
  if (grad_x) *grad_x -= d_recon;  // x also enters the MSE directly
  return loss;
}

struct ClassifierLoss {
  double total = 0, bce_stability = 0, bce_stance = 0;
};

// BCE of the input classifier: stability output plus the mean over the 4 stance outputs.
template <typename S>
ClassifierLoss inputClassifierLoss(const nn::Mlp<S>& net, const nn::Matrix<S>& x, const nn::Matrix<S>& y,
                                   const nn::Matrix<S>& s, int batch_size, nn::MlpGradient<S>* grad,
                                   nn::Matrix<S>* grad_x = nullptr) {
  nn::MlpWorkspace<S> ws;
  const nn::Matrix<S>& out = nn::forward(net, x, ws);
  ClassifierLoss loss;
  nn::Matrix<S> d_out(out.rows(), out.cols());
  for (int b = 0; b < int(x.cols()); ++b) {
    loss.bce_stability += double(nn::bceWithLogit(out(0, b), y(0, b))) / batch_size;
    d_out(0, b) = (nn::sigmoid(out(0, b)) - y(0, b)) / S(batch_size);
    for (int k = 0; k < kStanceOutputs; ++k) {
      loss.bce_stance += double(nn::bceWithLogit(out(1 + k, b), s(k, b))) / (double(kStanceOutputs) * batch_size);
      d_out(1 + k, b) = (nn::sigmoid(out(1 + k, b)) - s(k, b)) / S(double(kStanceOutputs) * batch_size);
    }
  }
  loss.total = loss.bce_stability + loss.bce_stance;
  if (grad || grad_x) nn::backward(net, ws, d_out, grad, grad_x);
  return loss;
}

// Inference helpers (batched, one column per sample).
template <typename S>
nn::Matrix<S> encodeMean(const LatentModel<S>& m, const nn::Matrix<S>& x) {
  nn::MlpWorkspace<S> ws;
  return nn::forward(m.encoder, x, ws).topRows(m.latent());
}
template <typename S>
nn::Matrix<S> encodeVariance(const LatentModel<S>& m, const nn::Matrix<S>& x) {
  nn::MlpWorkspace<S> ws;
  return nn::forward(m.encoder, x, ws).bottomRows(m.latent()).array().exp().matrix();
}
template <typename S>
nn::Matrix<S> decode(const LatentModel<S>& m, const nn::Matrix<S>& z) {
  nn::MlpWorkspace<S> ws;
  return nn::forward(m.decoder, z, ws);
}
template <typename S>
nn::Matrix<S> predictorLogits(const nn::Mlp<S>& predictor, const nn::Matrix<S>& z) {
  nn::MlpWorkspace<S> ws;
  return nn::forward(predictor, z, ws);
}

}  // namespace lw
