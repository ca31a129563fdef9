#include "push_recovery.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "am_session.h"
#include "contact_estimate.h"
#include "contact_tracker.h"
#include "kinematics.h"
#include "sampling.h"
#include "self_collision.h"
#include "worker_pool.h"

namespace lw {
namespace {

bool fallen(const RobotModel& model, const RobotConfig& config, const MeasuredState& m, double fall_angle_rad) {
  const Eigen::Matrix3d& r = m.base_in_world.linear();
  const double roll = std::atan2(r(2, 1), r(2, 2)), pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  if (m.base_in_world.translation().z() < config.tracking.fall_height_m) return true;
  if (std::abs(roll) > fall_angle_rad || std::abs(pitch) > fall_angle_rad) return true;
  BodyPoses poses;
  bodyPoses(model, m.q, poses);
  for (int leg = 0; leg < kLegs; ++leg)
    if ((m.base_in_world * kneePosition(poses, leg)).z() < 0) return true;  // only the feet may touch the ground
  return false;
}

}  // namespace

std::vector<Snapshot> pushStartPoses(const RobotModel& model, const RobotConfig& config, const Dataset* data, int count,
                                     std::uint64_t seed) {
  std::vector<Snapshot> starts;
  if (count <= 0) return starts;
  SelfCollisionChecker collisions(model, config.self_collision_excluded_pairs);
  SamplingContext ctx{model, config, collisions};
  if (auto nominal = nominalSnapshot(ctx)) starts.push_back(*nominal);
  if (!data) return starts;
  std::vector<int> rows;
  for (int i = 0; i < data->rows; ++i) {
    const double* r = data->row(i);
    bool four = true;
    for (int leg = 0; leg < kLegs; ++leg) four = four && r[kColContact + leg] != 0.0;
    if (data->isTest(i) && data->stable(i) && four) rows.push_back(i);
  }
  Rng rng(seed);
  for (std::size_t i = rows.size(); i > 1; --i) std::swap(rows[i - 1], rows[std::size_t(rng.index(int(i)))]);
  for (std::size_t i = 0; i < rows.size() && int(starts.size()) < count; ++i) starts.push_back(loadSnapshot(data->row(rows[i])));
  return starts;
}

std::vector<PushTrial> pushTrials(int starts, int directions, const std::vector<double>& impulses_mps,
                                  const std::vector<std::string>& methods, const std::vector<PhysicsEngineKind>& engines) {
  std::vector<PushTrial> trials;
  for (PhysicsEngineKind engine : engines)
    for (const std::string& method : methods)
      for (double impulse : impulses_mps)
        for (int start = 0; start < starts; ++start)
          for (int d = 0; d < directions; ++d) {
            PushTrial t;
            t.trial = int(trials.size());
            t.start = start;
            t.direction = d;
            t.direction_rad = 2 * M_PI * d / directions;
            t.impulse_mps = impulse;
            t.method = method;
            t.engine = engine;
            trials.push_back(t);
          }
  return trials;
}

void validatePushOptions(const PushOptions& o) {
  if (!(o.dt_s > 0)) throw std::invalid_argument("the physics step must be > 0 s");
  if (!(o.duration_s > 0)) throw std::invalid_argument("the push duration must be > 0 s");
  if (!(o.after_s >= 0)) throw std::invalid_argument("the time after the push must be >= 0 s");
  if (!(o.settle_s >= 0)) throw std::invalid_argument("the settle time must be >= 0 s");
  if (!(o.control_hz > 0)) throw std::invalid_argument("the control rate must be > 0 Hz");
  if (o.control_hz * o.dt_s > 1 + 1e-9)
    throw std::invalid_argument("the control rate (" + std::to_string(o.control_hz) + " Hz) is above the physics rate (" +
                                std::to_string(1 / o.dt_s) + " Hz)");
  if (o.feedback.am_steps_per_tick < 1) throw std::invalid_argument("the AM steps per tick must be >= 1");
  if (!(o.feedback.am_step > 0)) throw std::invalid_argument("the AM step must be > 0");
  if (!(o.contact_debounce_s >= 0) || !(o.lift_height_m >= 0)) throw std::invalid_argument("the contact debounce and lift height must be >= 0");
  if (!(o.latency_s >= 0) || o.latency_s > 1) throw std::invalid_argument("the latency must be in [0, 1] s");
  if (!(o.feedback.max_joint_velocity > 0)) throw std::invalid_argument("the joint speed limit must be > 0 rad/s");
}

std::uint64_t mismatchSeed(std::uint64_t randomize_seed, const PushTrial& trial) {
  std::uint64_t x = randomize_seed * 0x9E3779B97F4A7C15ull + std::uint64_t(trial.start) * 1000003ull + std::uint64_t(trial.direction);
  return splitmix64(x);
}

namespace {

// One trial's engine, tracker, controller and records, stepped by runPushTrial.
class PushRun {
 public:
  PushRun(const ControllerContext& context, const PushTrial& trial, const PushOptions& o)
      : context_(context), model_(context.model), config_(context.config), o_(o),
        period_(std::max(1, int(std::lround(1.0 / (o.control_hz * o.dt_s))))), control_dt_(period_ * o.dt_s),
        contacts_(model_.foot_radius, config_.tracking.contact_on_n, config_.tracking.contact_off_n),
        estimate_(model_.foot_radius, o.contact_debounce_s, o.lift_height_m), tracker_(model_, config_, o.gains ? *o.gains : postureTrackingGainsFor(config_)),
        latency_(int(std::lround(o.latency_s / o.dt_s))), noise_rng_(o.noise_seed ^ (std::uint64_t(trial.trial) * 0x9E3779B97F4A7C15ull)) {
    result_.trial = trial;
    if (o.randomize_seed) result_.mismatch = drawModelMismatch(mismatchSeed(*o.randomize_seed, trial));
    engine_ = result_.mismatch ? makeMismatchedEngine(trial.engine, model_, config_, *result_.mismatch, o.dt_s)
                               : makePhysicsEngine(trial.engine, model_, config_, o.dt_s);
  }

  // Standing on the start pose, its own contact set standing (the engine has no force on any foot
  // yet); then the controller holds what the engine settled to.
  void settle(const Snapshot& start) {
    engine_->setState(start.q, baseOnGround(model_, start));
    m_ = engine_->state();
    contacts_.reset(m_);
    latency_.push(m_, engine_->appliedTorques());
    const int settle_steps = int(std::lround(o_.settle_s / o_.dt_s));
    for (int k = 0; k < settle_steps; ++k) {
      if (k % period_ == 0) tracker_.setTarget(start.q, start.contact, m_);
      step(Eigen::Vector3d::Zero());
      contacts_.update(m_, [](int, double) {});
    }
    controller_ = makeFeedbackController(result_.trial.method, context_, o_.feedback);
    controller_->reset(observeState(model_, config_, m_, engine_->appliedTorques(), contacts_.contact()));
    estimate_.reset(contacts_.contact());
    last_unsettled_s_ = -control_dt_;
    const double push_n = result_.trial.impulse_mps * engine_->totalMass() / o_.duration_s;
    push_force_ = Eigen::Vector3d(push_n * std::cos(result_.trial.direction_rad), push_n * std::sin(result_.trial.direction_rad), 0);
  }

  // The push and the time after it; returns the result.
  PushTrialResult run() {
    const int push_steps = int(std::lround(o_.duration_s / o_.dt_s)), total_steps = push_steps + int(std::lround(o_.after_s / o_.dt_s));
    try {
      for (int k = 0; k < total_steps; ++k) {
        const Eigen::Vector3d force = k < push_steps ? push_force_ : Eigen::Vector3d::Zero();
        if (k % period_ == 0 && !controlTick(k, force)) break;
        step(force);
        result_.max_joint_velocity_rad_s = std::max(result_.max_joint_velocity_rad_s, m_.qd.cwiseAbs().maxCoeff());
        if (m_.base_in_world.translation().z() < config_.tracking.fall_height_m) {
          result_.fell = true;
          break;
        }
        contacts_.update(m_, [&](int, double slip) { result_.slip_max_m = std::max(result_.slip_max_m, slip); });
        result_.steps += estimate_.update(contacts_.contact(), m_.feet_in_world, o_.dt_s);
      }
    } catch (const std::runtime_error& e) {  // MuJoCo gives up on a diverging state
      result_.fell = true;
      result_.error = e.what();
    }
    for (int leg = 0; leg < kLegs; ++leg)
      if (contacts_.contact()[std::size_t(leg)]) result_.slip_max_m = std::max(result_.slip_max_m, contacts_.slip()[leg]);
    result_.stable = !result_.fell && last_stable_;
    const double end_s = total_steps * o_.dt_s;
    if (result_.stable && last_unsettled_s_ + control_dt_ < end_s) result_.time_to_stable_s = std::max(0.0, last_unsettled_s_ + control_dt_);
    return std::move(result_);
  }

 private:
  bool delayed() const { return latency_.delaySteps() > 0; }

  void step(const Eigen::Vector3d& force) {
    engine_->setBaseForce(force);
    engine_->stepTorques(tracker_.torques(delayed() ? latency_.delayedWithJointsOf(m_) : m_));
    m_ = engine_->state();
    latency_.push(m_, engine_->appliedTorques());
  }

  // One control tick at physics step k: observe, judge, decide, record. False once fallen.
  bool controlTick(int k, const Eigen::Vector3d& force) {
    const double t = k * o_.dt_s;
    const ContactSet contact = estimate_.contact();
    const MeasuredState& seen = delayed() ? latency_.delayed() : m_;
    const Snapshot observed =
        observeState(model_, config_, seen, delayed() ? latency_.delayedTorque() : engine_->appliedTorques(), contact, o_.noise, &noise_rng_);
    const bool observed_stable = observedStaticallyStable(model_, config_, observed);
    // The trial is judged on the true state, whatever the controller sees of it.
    last_stable_ = delayed() || o_.noise.any()
                       ? observedStaticallyStable(model_, config_, observeState(model_, config_, m_, engine_->appliedTorques(), contact))
                       : observed_stable;
    if (!(last_stable_ && m_.base_velocity_in_world.norm() < o_.settled_speed_mps)) last_unsettled_s_ = t;
    const ControlDecision decision = controller_->update(observed, control_dt_);
    if (decision.lift_leg >= 0 && tracker_.startSwing(decision.lift_leg, t, seen.base_in_world * decision.landing_in_base)) ++result_.swings;
    tracker_.setTarget(decision.posture, contact, seen, t);
    const int tick = k / period_;
    if (context_.trained && o_.calibration_every_ticks > 0 && tick % o_.calibration_every_ticks == 0)
      result_.calibration.emplace_back(latentStableProbability(*context_.trained, features(observed)), observed_stable);
    if (fallen(model_, config_, m_, o_.fall_angle_rad)) {
      result_.fell = true;
      return false;
    }
    if (o_.record) {
      // The latent predictor's p_stable of the observed state, whatever the controller (hold has none).
      const double p_stable = context_.trained ? latentStableProbability(*context_.trained, features(observed)) : decision.p_stable;
      record(tick, t, decision.posture, p_stable, contact, force);
    }
    return true;
  }

  void record(int tick, double t, const JointVector& posture, double p_stable, const ContactSet& contact, const Eigen::Vector3d& force) {
    SimulationRow row;
    row.tick = tick;
    row.time_s = t;
    row.q_planned = posture;
    row.measured = m_;
    row.mean_foot_normal_force_n = m_.foot_normal_force_n;
    row.mean_foot_force_in_world = m_.foot_force_in_world;
    row.contact = contact;
    row.slip_m = contacts_.slip();
    row.plan_standing = tracker_.standing();
    row.plan_base_in_world = tracker_.baseReference();
    row.push_force_in_world = force;
    row.p_stable = p_stable;
    result_.rows.push_back(row);
  }

  const ControllerContext& context_;
  const RobotModel& model_;
  const RobotConfig& config_;
  const PushOptions& o_;
  const int period_;
  const double control_dt_;
  ContactTracker contacts_;
  ContactEstimate estimate_;
  PostureTracker tracker_;
  LatencyBuffer latency_;
  Rng noise_rng_;
  std::unique_ptr<PhysicsEngine> engine_;
  std::unique_ptr<FeedbackController> controller_;
  MeasuredState m_;
  PushTrialResult result_;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  double last_unsettled_s_ = 0;  // the time of the last control tick that was not settled
  bool last_stable_ = false;
};

}  // namespace

PushTrialResult runPushTrial(const ControllerContext& context, const Snapshot& start, const PushTrial& trial, const PushOptions& o) {
  validatePushOptions(o);
  PushRun run(context, trial, o);
  run.settle(start);
  return run.run();
}

std::vector<PushTrialResult> runPushTrials(const ControllerContext& context, const std::vector<Snapshot>& starts,
                                           const std::vector<PushTrial>& trials, const PushOptions& options, int threads,
                                           const std::function<void(int, int)>& progress, const std::atomic<bool>* cancel) {
  validatePushOptions(options);
  for (const PushTrial& t : trials)
    if (t.start < 0 || t.start >= int(starts.size())) throw std::invalid_argument("a push trial names a start pose that is not there");
  std::vector<PushTrialResult> results(trials.size());
  std::vector<char> done(trials.size(), 0);
  std::atomic<int> next{0}, finished{0};
  std::mutex progress_mutex;
  WorkerPool pool(std::max(1, threads));
  pool.run([&](int) {
    for (int i = next++; i < int(trials.size()); i = next++) {
      if (cancel && cancel->load()) return;
      results[std::size_t(i)] = runPushTrial(context, starts[std::size_t(trials[std::size_t(i)].start)], trials[std::size_t(i)], options);
      done[std::size_t(i)] = 1;
      const int n = ++finished;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(n, int(trials.size()));
      }
    }
  });
  std::vector<PushTrialResult> kept;
  for (std::size_t i = 0; i < trials.size(); ++i)
    if (done[i]) kept.push_back(std::move(results[i]));
  return kept;
}

}  // namespace lw
