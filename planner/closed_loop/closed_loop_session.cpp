#include "closed_loop_session.h"

#include <algorithm>
#include <cmath>

#include "kinematics.h"
#include "push_recovery.h"

namespace lw {

ClosedLoopSession::ClosedLoopSession(const ControllerContext& context, PhysicsEngineKind kind, const PushOptions& o,
                                     const std::optional<ModelMismatch>& mismatch, std::uint64_t noise_seed)
    : context_(context), model_(context.model), config_(context.config), o_(o),
      period_(std::max(1, int(std::lround(1.0 / (o.control_hz * o.dt_s))))), dt_(o.dt_s),
      contacts_(model_.foot_radius, config_.tracking.contact_on_n, config_.tracking.contact_off_n),
      estimate_(model_.foot_radius, o.contact_debounce_s, o.lift_height_m), tracker_(model_, config_, o.gains ? *o.gains : postureTrackingGainsFor(config_)),
      latency_(int(std::lround(o.latency_s / o.dt_s))), noise_rng_(noise_seed) {
  engine_ = mismatch ? makeMismatchedEngine(kind, model_, config_, *mismatch, o.dt_s) : makePhysicsEngine(kind, model_, config_, o.dt_s);
}

void ClosedLoopSession::settle(const Snapshot& start, const std::string& method) {
  engine_->setState(start.q, baseOnGround(model_, start));
  m_ = engine_->state();
  contacts_.reset(m_);
  latency_.push(m_, engine_->appliedTorques());
  const int settle_steps = int(std::lround(o_.settle_s / o_.dt_s));
  for (int k = 0; k < settle_steps; ++k) {
    if (k % period_ == 0) tracker_.setTarget(start.q, start.contact, m_);
    stepEngine(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    contacts_.update(m_, [](int, double) {});
  }
  estimate_.reset(contacts_.contact());
  k_ = 0;
  setController(method);
}

void ClosedLoopSession::setController(const std::string& method) {
  if (method == "off") {
    controller_.reset();
  } else {
    std::unique_ptr<FeedbackController> next = makeFeedbackController(method, context_, o_.feedback);
    next->reset(observeState(model_, config_, m_, engine_->appliedTorques(), contacts_.contact()));
    controller_ = std::move(next);
  }
  limp_ = method == "off";
  method_ = method;
}

bool ClosedLoopSession::fallenNow() const {
  const Eigen::Matrix3d& r = m_.base_in_world.linear();
  const double roll = std::atan2(r(2, 1), r(2, 2)), pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  if (m_.base_in_world.translation().z() < config_.tracking.fall_height_m) return true;
  if (std::abs(roll) > o_.fall_angle_rad || std::abs(pitch) > o_.fall_angle_rad) return true;
  BodyPoses poses;
  bodyPoses(model_, m_.q, poses);
  for (int leg = 0; leg < kLegs; ++leg)
    if ((m_.base_in_world * kneePosition(poses, leg)).z() < 0) return true;  // only the feet may touch the ground
  return false;
}

void ClosedLoopSession::controlTick() {
  const bool delayed = latency_.delaySteps() > 0;
  const double t = time();
  const ContactSet contact = estimate_.contact();
  const MeasuredState& seen = delayed ? latency_.delayed() : m_;
  tick_.time_s = t;
  tick_.contact = contact;
  tick_.observed = observeState(model_, config_, seen, delayed ? latency_.delayedTorque() : engine_->appliedTorques(), contact, o_.noise, &noise_rng_);
  tick_.observed_stable = observedStaticallyStable(model_, config_, tick_.observed);
  // The trial is judged on the true state, whatever the controller sees of it.
  tick_.judged_stable = delayed || o_.noise.any()
                            ? observedStaticallyStable(model_, config_, observeState(model_, config_, m_, engine_->appliedTorques(), contact))
                            : tick_.observed_stable;
  tick_.decision = ControlDecision{};
  if (controller_) {
    tick_.decision = controller_->update(tick_.observed, controlPeriod());
    const ControlDecision& d = tick_.decision;
    if (d.lift_leg >= 0 && tracker_.startSwing(d.lift_leg, t, seen.base_in_world * d.landing_in_base)) ++swings_;
    tracker_.setTarget(d.posture, contact, seen, t);
  }
  if (fallenNow()) fell_ = true;
}

void ClosedLoopSession::stepEngine(const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  engine_->setBaseForce(force, torque);
  if (limp_) engine_->stepTorques(JointVector::Zero());
  else engine_->stepTorques(tracker_.torques(latency_.delaySteps() > 0 ? latency_.delayedWithJointsOf(m_) : m_));
  m_ = engine_->state();
  latency_.push(m_, engine_->appliedTorques());
}

void ClosedLoopSession::physicsStep(const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  stepEngine(force, torque);
  ++k_;
  if (m_.base_in_world.translation().z() < config_.tracking.fall_height_m) {
    fell_ = true;
    return;
  }
  contacts_.update(m_, [&](int, double slip) { slip_max_ = std::max(slip_max_, slip); });
  touch_downs_ += estimate_.update(contacts_.contact(), m_.feet_in_world, o_.dt_s);
}

bool ClosedLoopSession::step(const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
  const bool ticked = controlDue();  // a fallen robot is still observed and controlled (the studio shows it)
  if (ticked) controlTick();
  physicsStep(force, torque);
  return ticked;
}

}  // namespace lw
