#include "feedback_controllers.h"

#include <algorithm>
#include <climits>
#include <stdexcept>

#include "am_session.h"
#include "observation.h"
#include "rate_limited_motion.h"
#include "stance.h"
#include "support_polygon.h"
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
// to (the offset of AmSession held at its full value: the observation is the anchor). A target
// that raises a standing foot far enough is a step (FeedbackOptions::steps); with `step_goal` the
// AM also asks for the walk stance that lifts the least-loaded foot.
class AmController final : public FeedbackController {
 public:
  AmController(const ControllerContext& context, AmSpace space, const FeedbackOptions& options, bool step_goal = false)
      : context_(context), model_(*context.trained), space_(space), options_(options), step_goal_(step_goal) {
    am_.step = options.am_step;
    am_.stop_probability = options.stop_probability;
    am_.offset_ramp_ticks = INT_MAX / 2;  // the ramp stays at 1: commanded = x_obs + decode(z) - decode(z_obs)
    am_.threads = 1;
  }
  void reset(const Snapshot& held) override {
    posture_ = postureOf(held);
    raise_.setZero();
  }
  ControlDecision update(const Snapshot& observed, double) override {
    const int standing = int(std::count(observed.contact.begin(), observed.contact.end(), true));
    const FeatureVector x = options_.static_forces && standing > 0
                                ? staticFeatures(context_.model, context_.config, observed.q, observed.gravity_force_in_base, observed.contact)
                                : features(observed);
    AmSession session(model_, space_, {x}, am_);
    std::vector<AmTerm> terms{stabilityTerm()};
    if (step_goal_ && standing == kLegs) terms.push_back(stanceTerm(swingStanceOfLeg(leastLoadedLeg(observed)), options_.step_goal_weight));
    const AmTickResult first = session.tick(terms).front();
    ControlDecision d{posture_, first.p_stable, !first.held};
    if (first.held) {
      raise_.setZero();
      return d;
    }
    AmTickResult last = first;
    for (int step = 1; step <= options_.am_steps_per_tick; ++step) last = session.tick(terms, step < options_.am_steps_per_tick).front();
    posture_ = last.commanded.segment<kJoints>(kGroupQ);
    d.posture = posture_;
    if (options_.steps) decideStep(observed, x, last.commanded, standing, d);
    return d;
  }

 private:
  // The foot the weight rests on least: the smallest observed force along gravity.
  static int leastLoadedLeg(const Snapshot& observed) {
    const Eigen::Vector3d down = observed.gravity_force_in_base.normalized();
    int best = 0;
    for (int leg = 1; leg < kLegs; ++leg)
      if (-observed.lambda_in_base.col(leg).dot(down) < -observed.lambda_in_base.col(best).dot(down)) best = leg;
    return best;
  }

  // Sums the target's change of each standing foot; lifts the one raised past step_lift_m.
  void decideStep(const Snapshot& observed, const FeatureVector& x, const FeatureVector& commanded, int standing, ControlDecision& d) {
    const Eigen::Vector3d up = -observed.gravity_force_in_base.normalized();
    int lift = -1;
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!observed.contact[std::size_t(leg)]) {
        raise_.col(leg).setZero();
        continue;
      }
      raise_.col(leg) += commanded.segment<3>(kGroupFeet + 3 * leg) - x.segment<3>(kGroupFeet + 3 * leg);
      if (raise_.col(leg).dot(up) > options_.step_lift_m && (lift < 0 || raise_.col(leg).dot(up) > raise_.col(lift).dot(up))) lift = leg;
    }
    if (lift < 0 || standing < kLegs) return;
    const Eigen::Vector3d move = raise_.col(lift) - raise_.col(lift).dot(up) * up;
    d.lift_leg = lift;
    d.landing_in_base = observed.feet_in_base.col(lift) + move;
    raise_.col(lift).setZero();
  }

  ControllerContext context_;
  const TrainedModel& model_;
  AmSpace space_;
  FeedbackOptions options_;
  bool step_goal_ = false;
  AmOptions am_;
  JointVector posture_ = JointVector::Zero();
  FootPositions raise_ = FootPositions::Zero();  // base frame, per standing foot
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

// The classical answer to a push that stepping can catch: hold the pose, and once the
// instantaneous capture point (the CoM plus its velocity times sqrt(height / g): where the base
// would have to stand to come to rest over it) leaves the standing feet's polygon by more than
// capture_margin_m, step the foot furthest towards it by the capture point's distance from the
// CoM (at most max_step_m). The velocity is the observed base position's finite difference.
class CaptureStepController final : public FeedbackController {
 public:
  explicit CaptureStepController(const ControllerContext& context) : context_(context) {}
  void reset(const Snapshot& held) override {
    posture_ = postureOf(held);
    has_previous_ = false;
  }
  ControlDecision update(const Snapshot& observed, double dt_s) override {
    ControlDecision d{posture_, -1, false};
    const Eigen::Vector3d com = observed.base_position_in_world + observed.base_orientation_in_world * observed.com_in_base;
    const Eigen::Vector3d velocity = has_previous_ && dt_s > 0 ? Eigen::Vector3d((com - previous_com_) / dt_s) : Eigen::Vector3d::Zero();
    previous_com_ = com;
    has_previous_ = true;
    Polygon2d support;
    FootPositions feet;
    for (int leg = 0; leg < kLegs; ++leg) {
      feet.col(leg) = observed.base_position_in_world + observed.base_orientation_in_world * Eigen::Vector3d(observed.feet_in_base.col(leg));
      if (observed.contact[std::size_t(leg)]) support.emplace_back(feet.col(leg).head<2>());
    }
    if (support.size() < kLegs) return d;  // a step in progress, or a foot lost
    support = convexHull(support);
    const double height = std::max(0.05, com.z() - feet.row(2).minCoeff());
    const Eigen::Vector2d capture = com.head<2>() + velocity.head<2>() * std::sqrt(height / context_.config.gravity);
    if ((pullInsidePolygon(support, capture, -kCaptureMarginM) - capture).norm() < 1e-12) return d;  // inside or near enough
    Eigen::Vector2d reach = capture - com.head<2>();
    if (reach.norm() > kMaxStepM) reach *= kMaxStepM / reach.norm();
    int leg = 0;
    for (int l = 1; l < kLegs; ++l)
      if (feet.col(l).head<2>().dot(reach) > feet.col(leg).head<2>().dot(reach)) leg = l;
    Eigen::Vector3d landing = feet.col(leg);
    landing.head<2>() += reach;
    d.correcting = true;
    d.lift_leg = leg;
    d.landing_in_base = observed.base_orientation_in_world.inverse() * (landing - observed.base_position_in_world);
    return d;
  }

 private:
  static constexpr double kCaptureMarginM = 0.02, kMaxStepM = 0.25;
  ControllerContext context_;
  JointVector posture_ = JointVector::Zero();
  Eigen::Vector3d previous_com_ = Eigen::Vector3d::Zero();
  bool has_previous_ = false;
};

}  // namespace

const std::vector<FeedbackSetting>& feedbackSettings() {
  using F = FeedbackOptions;
  static const std::vector<FeedbackSetting> table = {
      {"am_steps_per_tick", "--am-steps", &F::am_steps_per_tick, 1, 1000, "latent_am / input_am: gradient steps per control tick"},
      {"am_step", "--am-step", &F::am_step, 1e-9, 100, "latent_am / input_am: normalised step size"},
      {"stop_probability", "--stop", &F::stop_probability, 0, 1, "latent_am / input_am: correct while p_stable is at or below this"},
      {"static_forces", "--static-forces,!--no-static-forces", &F::static_forces, 0, 0,
       "latent_am / input_am: encode the observed pose with its statics (minimum-norm lambda, tau = -J^T lambda) instead of the "
       "measured lambda and tau"},
      {"steps", "--steps,!--no-steps", &F::steps, 0, 0,
       "latent_am / input_am: a target that raises a standing foot is executed as a step (a swing); --no-steps keeps every foot down"},
      {"step_lift_m", "--step-lift", &F::step_lift_m, 0.001, 0.5, "latent_am / input_am: the target's raise of a standing foot that makes a step, m"},
      {"step_goal_weight", "--step-goal-weight", &F::step_goal_weight, 0, 100, "latent_am_step: weight of the stance goal that steps"},
      {"max_joint_velocity", "--max-joint-velocity", &F::max_joint_velocity, 1e-3, 1000, "nearest_stable: joint speed to its pose, rad/s"},
  };
  return table;
}

const std::vector<FeedbackControllerEntry>& feedbackControllers() {
  static const std::vector<FeedbackControllerEntry> entries{
      {"latent_am", "latent-AM on the observed state, re-encoded every tick (the paper's method in the loop)", true, false, true,
       [](const ControllerContext& c, const FeedbackOptions& o) { return std::make_unique<AmController>(c, AmSpace::Latent, o); }},
      {"hold", "the stance-aware tracker holding the pose it had before the push", false, false, true,
       [](const ControllerContext&, const FeedbackOptions&) { return std::make_unique<HoldController>(); }},
      {"input_am", "input-AM on the observed state (the input classifier's gradient on x)", true, false, true,
       [](const ControllerContext& c, const FeedbackOptions& o) { return std::make_unique<AmController>(c, AmSpace::Input, o); }},
      {"nearest_stable", "the nearest stable training pose with the observed contacts, at the joint speed limit", false, true, true,
       [](const ControllerContext& c, const FeedbackOptions& o) { return std::make_unique<NearestStableController>(c, o); }},
      {"latent_am_step", "latent-AM with a stance goal that steps: the walk stance lifting the least-loaded foot", true, false, false,
       [](const ControllerContext& c, const FeedbackOptions& o) { return std::make_unique<AmController>(c, AmSpace::Latent, o, true); }},
      {"capture_step", "hold, and step towards the capture point once it leaves the feet (the classical stepping answer)", false, false, false,
       [](const ControllerContext& c, const FeedbackOptions&) { return std::make_unique<CaptureStepController>(c); }},
  };
  return entries;
}

std::vector<std::string> defaultPushMethods() {
  std::vector<std::string> names;
  for (const FeedbackControllerEntry& e : feedbackControllers())
    if (e.in_default_sweep) names.push_back(e.name);
  return names;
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
