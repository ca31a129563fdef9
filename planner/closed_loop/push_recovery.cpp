#include "push_recovery.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "am_session.h"
#include "closed_loop_session.h"
#include "kinematics.h"
#include "sampling.h"
#include "self_collision.h"
#include "worker_pool.h"

namespace lw {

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
  if (!(o.contact_debounce_s >= 0) || !(o.lift_height_m >= 0)) throw std::invalid_argument("the contact debounce and lift height must be >= 0");
  if (!(o.latency_s >= 0) || o.latency_s > 1) throw std::invalid_argument("the latency must be in [0, 1] s");
  checkSettings(feedbackSettings(), o.feedback, "push controller");
}

std::uint64_t mismatchSeed(std::uint64_t randomize_seed, const PushTrial& trial) {
  std::uint64_t x = randomize_seed * 0x9E3779B97F4A7C15ull + std::uint64_t(trial.start) * 1000003ull + std::uint64_t(trial.direction);
  return splitmix64(x);
}

namespace {

// One trial: its closed-loop session, the push and the records, stepped by runPushTrial.
class PushRun {
 public:
  PushRun(const ControllerContext& context, const PushTrial& trial, const PushOptions& o)
      : context_(context), o_(o), mismatch_(o.randomize_seed ? std::optional(drawModelMismatch(mismatchSeed(*o.randomize_seed, trial))) : std::nullopt),
        session_(context, trial.engine, o, mismatch_, o.noise_seed ^ (std::uint64_t(trial.trial) * 0x9E3779B97F4A7C15ull)) {
    result_.trial = trial;
    result_.mismatch = mismatch_;
  }

  // Standing on the start pose; then the controller holds what the engine settled to.
  void settle(const Snapshot& start) {
    session_.settle(start, result_.trial.method);
    last_unsettled_s_ = -session_.controlPeriod();
    const double push_n = result_.trial.impulse_mps * session_.totalMass() / o_.duration_s;
    push_force_ = Eigen::Vector3d(push_n * std::cos(result_.trial.direction_rad), push_n * std::sin(result_.trial.direction_rad), 0);
  }

  // The push and the time after it; returns the result.
  PushTrialResult run() {
    const int push_steps = int(std::lround(o_.duration_s / o_.dt_s)), total_steps = push_steps + int(std::lround(o_.after_s / o_.dt_s));
    try {
      for (int k = 0; k < total_steps; ++k) {
        const Eigen::Vector3d force = k < push_steps ? push_force_ : Eigen::Vector3d::Zero();
        if (session_.controlDue() && !controlTick(force)) break;
        session_.physicsStep(force);
        result_.max_joint_velocity_rad_s = std::max(result_.max_joint_velocity_rad_s, session_.measured().qd.cwiseAbs().maxCoeff());
        if (session_.fell()) break;
      }
    } catch (const std::runtime_error& e) {  // MuJoCo gives up on a diverging state
      result_.fell = true;
      result_.error = e.what();
    }
    result_.fell = result_.fell || session_.fell();
    result_.steps = session_.touchDowns();
    result_.swings = session_.swings();
    result_.slip_max_m = session_.slipMax();
    for (int leg = 0; leg < kLegs; ++leg)
      if (session_.contacts().contact()[std::size_t(leg)]) result_.slip_max_m = std::max(result_.slip_max_m, session_.contacts().slip()[leg]);
    result_.stable = !result_.fell && last_stable_;
    const double end_s = total_steps * o_.dt_s, control_dt = session_.controlPeriod();
    if (result_.stable && last_unsettled_s_ + control_dt < end_s) result_.time_to_stable_s = std::max(0.0, last_unsettled_s_ + control_dt);
    return std::move(result_);
  }

 private:
  // One control tick: the session observes and decides; the run judges and records. False once fallen.
  bool controlTick(const Eigen::Vector3d& force) {
    session_.controlTick();
    const ClosedLoopTick& tick = session_.lastTick();
    last_stable_ = tick.judged_stable;
    if (!(last_stable_ && session_.measured().base_velocity_in_world.norm() < o_.settled_speed_mps)) last_unsettled_s_ = tick.time_s;
    const int index = int(std::lround(tick.time_s / session_.controlPeriod()));
    const bool calibrate = context_.trained && o_.calibration_every_ticks > 0 && index % o_.calibration_every_ticks == 0;
    // The latent predictor's p_stable of the observed state, whatever the controller (hold has
    // none), once for the calibration and the record.
    const double p_stable = context_.trained && (calibrate || o_.record) ? latentStableProbability(*context_.trained, features(tick.observed))
                                                                         : tick.decision.p_stable;
    if (calibrate) result_.calibration.emplace_back(p_stable, tick.observed_stable);
    if (session_.fell()) return false;
    if (o_.record) record(index, tick.time_s, tick.decision.posture, p_stable, tick.contact, force);
    return true;
  }

  void record(int tick, double t, const JointVector& posture, double p_stable, const ContactSet& contact, const Eigen::Vector3d& force) {
    const MeasuredState& m = session_.measured();
    SimulationRow row;
    row.tick = tick;
    row.time_s = t;
    row.q_planned = posture;
    row.measured = m;
    row.mean_foot_normal_force_n = m.foot_normal_force_n;
    row.mean_foot_force_in_world = m.foot_force_in_world;
    row.contact = contact;
    row.slip_m = session_.contacts().slip();
    row.plan_standing = session_.tracker().standing();
    row.plan_base_in_world = session_.tracker().baseReference();
    row.push_force_in_world = force;
    row.p_stable = p_stable;
    result_.rows.push_back(row);
  }

  const ControllerContext& context_;
  const PushOptions& o_;
  std::optional<ModelMismatch> mismatch_;
  ClosedLoopSession session_;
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
