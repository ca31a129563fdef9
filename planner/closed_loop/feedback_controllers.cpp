#include "feedback_controllers.h"

#include <algorithm>
#include <climits>
#include <stdexcept>

#include "am_session.h"
#include "observation.h"
#include "rate_limited_motion.h"
#include "static_features.h"

namespace lw {
namespace {

JointVector postureOf(const Snapshot& s) { return s.q; }

// The pose before the push, whatever happens: the simple, strong answer.
class HoldController final : public FeedbackController {
 public:
  void reset(const Snapshot& held) override { posture_ = postureOf(held); }
  ControlDecision update(const Snapshot&, double) override { return {posture_, -1, false}; }

 private:
  JointVector posture_ = JointVector::Zero();
};

// Activation maximisation re-encoded at every control tick: the observed x is the start, the
// controller takes am_steps_per_tick gradient steps of the stability term on z (latent) or on the
// standardised x (input), and the posture is the observed q plus the change those steps decode
// to (the offset of AmSession held at its full value: the observation is the anchor).
class AmController final : public FeedbackController {
 public:
  AmController(const ControllerContext& context, AmSpace space, const FeedbackOptions& options)
      : context_(context), model_(*context.trained), space_(space), options_(options) {
    am_.step = options.am_step;
    am_.stop_probability = options.stop_probability;
    am_.offset_ramp_ticks = INT_MAX / 2;  // the ramp stays at 1: commanded = x_obs + decode(z) - decode(z_obs)
    am_.threads = 1;
  }
  void reset(const Snapshot& held) override { posture_ = postureOf(held); }
  ControlDecision update(const Snapshot& observed, double) override {
    const bool on_the_ground = std::any_of(observed.contact.begin(), observed.contact.end(), [](bool c) { return c; });
    const FeatureVector x = options_.static_forces && on_the_ground ? staticFeatures(context_.model, context_.config, observed.q, observed.gravity_force_in_base,
                                                                    observed.contact)
                                                   : features(observed);
    AmSession session(model_, space_, {x}, am_);
    const std::vector<AmTerm> terms{stabilityTerm()};
    const AmTickResult first = session.tick(terms).front();
    ControlDecision d{posture_, first.p_stable, !first.held};
    if (first.held) return d;
    AmTickResult last = first;
    for (int step = 1; step <= options_.am_steps_per_tick; ++step) last = session.tick(terms, step < options_.am_steps_per_tick).front();
    posture_ = last.commanded.segment<kJoints>(kGroupQ);
    d.posture = posture_;
    return d;
  }

 private:
  ControllerContext context_;
  const TrainedModel& model_;
  AmSpace space_;
  FeedbackOptions options_;
  AmOptions am_;
  JointVector posture_ = JointVector::Zero();
};

// While the LP calls the observed state unstable: the nearest stable training pose with the
// observed contact set, reached at the joint speed limit.
class NearestStableController final : public FeedbackController {
 public:
  NearestStableController(const ControllerContext& context, const FeedbackOptions& options) : context_(context), options_(options) {}
  void reset(const Snapshot& held) override { posture_ = postureOf(held); }
  ControlDecision update(const Snapshot& observed, double dt_s) override {
    ControlDecision d{posture_, -1, false};
    if (observedStaticallyStable(context_.model, context_.config, observed)) return d;
    const int row = nearestStableRows(*context_.data, {features(observed)}, {observed.contact}, 1).front();
    if (row < 0) return d;
    const JointVector goal = context_.data->features(row).segment<kJoints>(kGroupQ);
    const double step = options_.max_joint_velocity * dt_s;
    posture_ += (goal - posture_).cwiseMax(-step).cwiseMin(step);
    d.posture = posture_;
    d.correcting = true;
    return d;
  }

 private:
  ControllerContext context_;
  FeedbackOptions options_;
  JointVector posture_ = JointVector::Zero();
};

}  // namespace

const std::vector<FeedbackControllerEntry>& feedbackControllers() {
  static const std::vector<FeedbackControllerEntry> entries{
      {"latent_am", "latent-AM on the observed state, re-encoded every tick (the paper's method in the loop)", true, false,
       [](const ControllerContext& c, const FeedbackOptions& o) { return std::make_unique<AmController>(c, AmSpace::Latent, o); }},
      {"hold", "the stance-aware tracker holding the pose it had before the push", false, false,
       [](const ControllerContext&, const FeedbackOptions&) { return std::make_unique<HoldController>(); }},
      {"input_am", "input-AM on the observed state (the input classifier's gradient on x)", true, false,
       [](const ControllerContext& c, const FeedbackOptions& o) { return std::make_unique<AmController>(c, AmSpace::Input, o); }},
      {"nearest_stable", "the nearest stable training pose with the observed contacts, at the joint speed limit", false, true,
       [](const ControllerContext& c, const FeedbackOptions& o) { return std::make_unique<NearestStableController>(c, o); }},
  };
  return entries;
}

const FeedbackControllerEntry* findFeedbackController(const std::string& name) {
  for (const FeedbackControllerEntry& e : feedbackControllers())
    if (e.name == name) return &e;
  return nullptr;
}

std::unique_ptr<FeedbackController> makeFeedbackController(const std::string& name, const ControllerContext& context,
                                                           const FeedbackOptions& options) {
  const FeedbackControllerEntry* entry = findFeedbackController(name);
  if (!entry) {
    std::string known;
    for (const FeedbackControllerEntry& e : feedbackControllers()) known += (known.empty() ? "" : ", ") + e.name;
    throw std::invalid_argument("unknown controller '" + name + "' (known: " + known + ")");
  }
  if (entry->needs_model && !context.trained) throw std::invalid_argument("controller " + name + " needs a trained model");
  if (entry->needs_dataset && !context.data) throw std::invalid_argument("controller " + name + " needs a dataset");
  return entry->make(context, options);
}

}  // namespace lw
