#include "push_recovery.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "am_session.h"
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
  if (!(o.latency_s >= 0) || o.latency_s > 1) throw std::invalid_argument("the latency must be in [0, 1] s");
  if (!(o.feedback.max_joint_velocity > 0)) throw std::invalid_argument("the joint speed limit must be > 0 rad/s");
}

std::uint64_t mismatchSeed(std::uint64_t randomize_seed, const PushTrial& trial) {
  std::uint64_t x = randomize_seed * 0x9E3779B97F4A7C15ull + std::uint64_t(trial.start) * 1000003ull + std::uint64_t(trial.direction);
  return splitmix64(x);
}

PushTrialResult runPushTrial(const ControllerContext& context, const Snapshot& start, const PushTrial& trial, const PushOptions& o) {
  validatePushOptions(o);
  const RobotModel& model = context.model;
  const RobotConfig& config = context.config;
  PushTrialResult result;
  result.trial = trial;
  if (o.randomize_seed) result.mismatch = drawModelMismatch(mismatchSeed(*o.randomize_seed, trial));
  std::unique_ptr<PhysicsEngine> engine = result.mismatch ? makeMismatchedEngine(trial.engine, model, config, *result.mismatch, o.dt_s)
                                                          : makePhysicsEngine(trial.engine, model, config, o.dt_s);
  engine->setState(start.q, baseOnGround(model, start));
  PostureTracker tracker(model, config, o.gains);
  const int period = std::max(1, int(std::lround(1.0 / (o.control_hz * o.dt_s))));
  const double control_dt = period * o.dt_s;
  ContactTracker contacts(model.foot_radius, config.tracking.contact_on_n, config.tracking.contact_off_n);
  MeasuredState m = engine->state();
  contacts.reset(m);
  LatencyBuffer latency(int(std::lround(o.latency_s / o.dt_s)));
  latency.push(m, engine->appliedTorques());
  const bool delayed = latency.delaySteps() > 0;
  auto step = [&](const Eigen::Vector3d& force) {
    engine->setBaseForce(force);
    engine->stepTorques(tracker.torques(delayed ? latency.delayedWithJointsOf(m) : m));
    m = engine->state();
    latency.push(m, engine->appliedTorques());
  };
  // Settling: the start's own contact set stands (the engine has no force on any foot yet).
  const int settle_steps = int(std::lround(o.settle_s / o.dt_s));
  for (int k = 0; k < settle_steps; ++k) {
    if (k % period == 0) tracker.setTarget(start.q, start.contact, m);
    step(Eigen::Vector3d::Zero());
    contacts.update(m, [](int, double) {});
  }
  Rng noise_rng(o.noise_seed ^ (std::uint64_t(trial.trial) * 0x9E3779B97F4A7C15ull));
  const ContactSet settled_contact = contacts.contact();
  std::unique_ptr<FeedbackController> controller = makeFeedbackController(trial.method, context, o.feedback);
  controller->reset(observeState(model, config, m, engine->appliedTorques(), settled_contact));

  const double push_n = trial.impulse_mps * engine->totalMass() / o.duration_s;
  const Eigen::Vector3d push_force(push_n * std::cos(trial.direction_rad), push_n * std::sin(trial.direction_rad), 0);
  const int push_steps = int(std::lround(o.duration_s / o.dt_s)), total_steps = push_steps + int(std::lround(o.after_s / o.dt_s));
  double last_unsettled_s = -control_dt;  // the last control tick that was not settled
  bool last_stable = false;
  std::array<bool, kLegs> was_contact = contacts.contact();
  try {
    for (int k = 0; k < total_steps; ++k) {
      const double t = k * o.dt_s;
      if (k % period == 0) {
        const ContactSet& contact = contacts.contact();
        const MeasuredState& seen = delayed ? latency.delayed() : m;
        const Snapshot observed =
            observeState(model, config, seen, delayed ? latency.delayedTorque() : engine->appliedTorques(), contact, o.noise, &noise_rng);
        const bool observed_stable = observedStaticallyStable(model, config, observed);
        // The trial is judged on the true state, whatever the controller sees of it.
        last_stable = delayed || o.noise.any()
                          ? observedStaticallyStable(model, config, observeState(model, config, m, engine->appliedTorques(), contact))
                          : observed_stable;
        if (!(last_stable && m.base_velocity_in_world.norm() < o.settled_speed_mps)) last_unsettled_s = t;
        const ControlDecision decision = controller->update(observed, control_dt);
        tracker.setTarget(decision.posture, contact, seen);
        const int tick = k / period;
        if (context.trained && o.calibration_every_ticks > 0 && tick % o.calibration_every_ticks == 0)
          result.calibration.emplace_back(latentStableProbability(*context.trained, features(observed)), observed_stable);
        if (fallen(model, config, m, o.fall_angle_rad)) {
          result.fell = true;
          break;
        }
        if (o.record) {
          SimulationRow row;
          row.tick = tick;
          row.time_s = t;
          row.q_planned = decision.posture;
          row.measured = m;
          row.mean_foot_normal_force_n = m.foot_normal_force_n;
          row.mean_foot_force_in_world = m.foot_force_in_world;
          row.contact = contact;
          row.slip_m = contacts.slip();
          row.plan_standing = tracker.standing();
          row.plan_base_in_world = tracker.baseReference();
          row.push_force_in_world = k < push_steps ? push_force : Eigen::Vector3d::Zero();
          row.p_stable = decision.p_stable;
          result.rows.push_back(row);
        }
      }
      step(k < push_steps ? push_force : Eigen::Vector3d::Zero());
      result.max_joint_velocity_rad_s = std::max(result.max_joint_velocity_rad_s, m.qd.cwiseAbs().maxCoeff());
      if (m.base_in_world.translation().z() < config.tracking.fall_height_m) {
        result.fell = true;
        break;
      }
      contacts.update(m, [&](int, double slip) { result.slip_max_m = std::max(result.slip_max_m, slip); });
      for (int leg = 0; leg < kLegs; ++leg) {
        if (!was_contact[std::size_t(leg)] && contacts.contact()[std::size_t(leg)]) ++result.steps;
        was_contact[std::size_t(leg)] = contacts.contact()[std::size_t(leg)];
      }
    }
  } catch (const std::runtime_error& e) {  // MuJoCo gives up on a diverging state
    result.fell = true;
    result.error = e.what();
  }
  for (int leg = 0; leg < kLegs; ++leg)
    if (contacts.contact()[std::size_t(leg)]) result.slip_max_m = std::max(result.slip_max_m, contacts.slip()[leg]);
  result.stable = !result.fell && last_stable;
  const double end_s = total_steps * o.dt_s;
  if (result.stable && last_unsettled_s + control_dt < end_s) result.time_to_stable_s = std::max(0.0, last_unsettled_s + control_dt);
  return result;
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
