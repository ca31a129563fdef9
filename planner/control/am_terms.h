// Loss terms of activation maximisation (the paper's Eq. 3): each term maps the predictors'
// outputs (a stability logit and four stance logits) to a weighted value and its gradient,
// so a stance or any new goal is one more term beside the stability one.
#pragma once
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "latent_model.h"

namespace lw {

struct PredictorOutputs {
  double stability_logit = 0;
  std::array<double, kStanceOutputs> stance_logits{};
};

struct AmTerm {
  std::string name;
  double weight = 1.0;
  // Returns the unweighted value and adds d value / d outputs into `grad`.
  std::function<double(const PredictorOutputs& out, PredictorOutputs& grad)> evaluate;
};

// BCE(1, p_stable): drives the robot to a pose the predictor calls stable (Eq. 4).
AmTerm stabilityTerm(double weight = 1.0);
// Mean BCE of the four stance bits against the bits of `stance`: drives towards that stance.
AmTerm stanceTerm(int stance, double weight = 1.0);

// Sum of weighted terms and the weighted gradient with respect to the outputs.
double evaluateTerms(const std::vector<AmTerm>& terms, const PredictorOutputs& out, PredictorOutputs& grad,
                     std::vector<double>* values = nullptr);

}  // namespace lw
