#include "am_terms.h"

namespace lw {

AmTerm stabilityTerm(double weight) {
  return {"stability", weight, [](const PredictorOutputs& out, PredictorOutputs& grad) {
            grad.stability_logit += nn::sigmoid(out.stability_logit) - 1.0;
            return nn::bceWithLogit(out.stability_logit, 1.0);
          }};
}

AmTerm stanceTerm(int stance, double weight) {
  const StanceBits bits = stanceBits(stance);
  return {"stance " + std::to_string(stance), weight, [bits](const PredictorOutputs& out, PredictorOutputs& grad) {
            double value = 0;
            for (int k = 0; k < kStanceOutputs; ++k) {
              value += nn::bceWithLogit(out.stance_logits[k], bits[k]) / kStanceOutputs;
              grad.stance_logits[k] += (nn::sigmoid(out.stance_logits[k]) - bits[k]) / kStanceOutputs;
            }
            return value;
          }};
}

double evaluateTerms(const std::vector<AmTerm>& terms, const PredictorOutputs& out, PredictorOutputs& grad,
                     std::vector<double>* values) {
  double total = 0;
  grad = PredictorOutputs{};
  if (values) values->clear();
  for (const AmTerm& term : terms) {
    PredictorOutputs g;
    const double v = term.evaluate(out, g);
    total += term.weight * v;
    grad.stability_logit += term.weight * g.stability_logit;
    for (int k = 0; k < kStanceOutputs; ++k) grad.stance_logits[k] += term.weight * g.stance_logits[k];
    if (values) values->push_back(v);
  }
  return total;
}

}  // namespace lw
