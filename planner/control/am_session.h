// Activation maximisation advanced one 200 Hz tick at a time for a batch of episodes (one
// column each): the engine behind runActivationMaximisation and the studio's live AM. Holds
// the codes z (latent-AM) or the standardised inputs x (input-AM) between ticks, with the
// offset ramp from the real state and the hold rule of AmOptions. Not thread-safe.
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
  bool held = false;                // the code is held from this tick on
};

class AmSession {
 public:
  // Starts every episode at its real state x0 (tick 0 commands x0 itself).
  AmSession(const TrainedModel& model, AmSpace space, const std::vector<FeatureVector>& x0, const AmOptions& options);
  // Evaluates the current tick of every episode, then (unless held, or `advance` is false
  // for the last tick of an episode) takes one step each.
  std::vector<AmTickResult> tick(const std::vector<AmTerm>& terms, bool advance = true);
  int ticks() const { return tick_; }
  int episodes() const { return int(v_.cols()); }
  AmSpace space() const { return space_; }
  // Latent-AM: the current code; input-AM: the encoder mean of the current state.
  Eigen::VectorXd latentCode(int episode = 0) const;

 private:
  const TrainedModel& model_;
  AmSpace space_;
  AmOptions options_;
  std::vector<FeatureVector> x0_;
  nn::Matrix<float> v_, offset_, adam_m_, adam_v_;
  std::vector<int> adam_t_;
  std::vector<bool> held_;
  int tick_ = 0;
};

// p_stable of the latent stability predictor at the encoder mean of x (the studio's indicator).
double latentStableProbability(const TrainedModel& model, const FeatureVector& x);
// Encoder means of many states (rows out), for the latent map.
Eigen::MatrixXd latentCodes(const TrainedModel& model, const std::vector<FeatureVector>& xs);

}  // namespace lw
