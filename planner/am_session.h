// One activation-maximisation episode advanced one 200 Hz tick at a time (the studio's live
// AM): holds the code z (latent-AM) or the standardised x (input-AM) between ticks, with the
// same update, offset ramp and hold rule as runActivationMaximisation. Not thread-safe.
#pragma once
#include <array>
#include <vector>

#include "activation_maximisation.h"

namespace lw {

struct AmTickResult {
  FeatureVector commanded = FeatureVector::Zero();  // state commanded at this tick (SI units)
  double p_stable = 0;
  std::array<double, kStanceOutputs> stance_probability{};
  std::vector<double> term_values;  // per term, unweighted
  double loss = 0;                  // weighted sum
  bool held = false;                // the code is held (p_stable above options.stop_probability)
};

class AmSession {
 public:
  // Starts at the real state x0 (tick 0 commands x0 itself).
  AmSession(const TrainedModel& model, AmSpace space, const FeatureVector& x0, const AmOptions& options);
  // Evaluates the current tick, then (unless held) takes one gradient step for the next one.
  AmTickResult tick(const std::vector<AmTerm>& terms);
  int ticks() const { return tick_; }
  AmSpace space() const { return space_; }
  // Latent-AM: the current code; input-AM: the encoder mean of the current state.
  Eigen::VectorXd latentCode() const;

 private:
  const TrainedModel& model_;
  AmSpace space_;
  AmOptions options_;
  FeatureVector x0_;
  nn::Matrix<float> v_, offset_, adam_m_, adam_v_;
  int tick_ = 0, adam_t_ = 0;
  bool held_ = false;
};

// p_stable of the latent stability predictor at the encoder mean of x (the studio's indicator).
double latentStableProbability(const TrainedModel& model, const FeatureVector& x);
// Encoder means of many states (rows out), for the latent map.
Eigen::MatrixXd latentCodes(const TrainedModel& model, const std::vector<FeatureVector>& xs);

}  // namespace lw
