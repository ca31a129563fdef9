// The walk's window loss as a sum of named terms (paper Eqs. 5-9 and docs/method.md's foot terms),
// in the manner of Crocoddyl's cost-model sum: each term reads the shared view of one decoded
// window (walk_window.h) and returns its weighted value, adding its weighted gradient with
// respect to q, the feet or the predictors' logits. A user's own goal (a foot target, a base
// height, an obstacle) is one more term in the list; nothing else changes.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "walk_options.h"
#include "walk_window.h"

namespace lw {

struct WalkTerm {
  std::string name;
  std::string description;  // one line, for --help and the docs
  double weight = 0;        // 0 switches the term off
  bool needs_feet = false;  // reads window.feet / jacobians / up
  // Returns the weighted value over the window and adds the weighted gradient into `gradient`.
  std::function<double(const WalkWindow& window, double weight, WalkGradient& gradient)> evaluate;
  // The term's weight in WalkOptions (<name>_weight): walkTerms() reads it, and the front ends
  // make their settings from it, `latentwalk walk --<name>-weight` and Python's
  // plan_walk(<name>_weight=...), in [0, kWalkWeightMax] (walkWeightProblem).
  double WalkOptions::* weight_option = nullptr;
};

inline constexpr double kWalkWeightMax = 1e9;
// "" when `weight` may be a term's weight (finite, in [0, kWalkWeightMax]), else why not.
std::string walkWeightProblem(const std::string& term, double weight);
// The term named `name` of walkTerms(WalkOptions{}), or null.
const WalkTerm* findWalkTerm(const std::string& name);

struct WalkTermValue {
  std::string name;
  double value = 0;  // weighted; 0 for a term switched off
};

// The eleven terms of the walk with the weights (and parameters) of `options`, in the order
// they are summed: velocity, acceleration, stability, stance, ground, clearance, slip,
// footprint, sway, support, overspeed. A new term: its factory here (which names its weight's WalkOptions
// field) and one entry in walkTerms(); the CLI flag, the Python keyword, the --help footer and
// metrics.json's loss_terms follow from the list.
std::vector<WalkTerm> walkTerms(const WalkOptions& options);

// The terms one by one (the weights are the caller's; parameters come from `options`).
WalkTerm walkVelocityTerm();
WalkTerm walkAccelerationTerm();
WalkTerm walkStabilityTerm();
WalkTerm walkStanceTerm();
WalkTerm walkGroundTerm();
WalkTerm walkClearanceTerm(const WalkOptions& options);
WalkTerm walkSlipTerm(const WalkOptions& options);
WalkTerm walkFootprintTerm(const WalkOptions& options);
WalkTerm walkSwayTerm();
WalkTerm walkSupportTerm(const WalkOptions& options);
WalkTerm walkSpeedLimitTerm(const WalkOptions& options);

// Sums the enabled terms (weight > 0) over one window; `values` gets one entry per term (0 for
// the switched-off ones), in the order of `terms`.
double sumWalkTerms(const std::vector<WalkTerm>& terms, const WalkWindow& window, WalkGradient& gradient,
                    std::vector<WalkTermValue>* values = nullptr);

}  // namespace lw
