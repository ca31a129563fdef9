#include "physics_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "contact_tracker.h"
#include "kinematics.h"

namespace lw {
namespace {

void rollPitchYaw(const Eigen::Matrix3d& r, double& roll, double& pitch, double& yaw) {
  roll = std::atan2(r(2, 1), r(2, 2));
  pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  yaw = std::atan2(r(1, 0), r(0, 0));
}

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = p * double(v.size() - 1);
  const std::size_t lo = std::size_t(std::floor(at)), hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (at - double(lo)) * (v[hi] - v[lo]);
}

void summarise(SimulationResult& r, const Trajectory& trajectory) {
  const auto& rows = r.rows;
  double squared = 0;
  for (const SimulationRow& row : rows) squared += (row.measured.q - row.q_planned).squaredNorm();
  r.tracking_rms_rad = std::sqrt(squared / double(rows.size() * kJoints));
  const Eigen::Isometry3d& first = r.start_base_in_world;
  const Eigen::Isometry3d& last = r.rest_base_in_world;
  const Eigen::Isometry3d& plan_first = rows.front().plan_base_in_world;
  const Eigen::Isometry3d& plan_last = rows.back().plan_base_in_world;
  r.distance_m = last.translation().x() - first.translation().x();
  r.distance_at_last_tick_m = rows.back().measured.base_in_world.translation().x() - first.translation().x();
  r.plan_distance_m = plan_last.translation().x() - plan_first.translation().x();
  r.lateral_drift_m = (last.translation().y() - first.translation().y()) - (plan_last.translation().y() - plan_first.translation().y());
  double roll, pitch, yaw0, yaw1, pyaw0, pyaw1;
  rollPitchYaw(first.linear(), roll, pitch, yaw0);
  rollPitchYaw(last.linear(), roll, pitch, yaw1);
  rollPitchYaw(plan_first.linear(), roll, pitch, pyaw0);
  rollPitchYaw(plan_last.linear(), roll, pitch, pyaw1);
  r.heading_change_rad = wrapAngle(wrapAngle(yaw1 - yaw0) - wrapAngle(pyaw1 - pyaw0));

  double force_squared = 0;
  int force_samples = 0;
  std::array<bool, kLegs> was_contact = rows.front().contact;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SimulationRow& row = rows[k];
    double er, ep, ey, pr, pp, py;
    rollPitchYaw(row.measured.base_in_world.linear(), er, ep, ey);
    rollPitchYaw(row.plan_base_in_world.linear(), pr, pp, py);
    r.attitude_error_max_rad = std::max({r.attitude_error_max_rad, std::abs(er - pr), std::abs(ep - pp)});
    const Snapshot& plan = trajectory.ticks[k].state;
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!row.plan_standing[std::size_t(leg)]) {
        was_contact[std::size_t(leg)] = row.contact[std::size_t(leg)];
        continue;
      }
      if (was_contact[std::size_t(leg)] && !row.contact[std::size_t(leg)]) ++r.contact_breaks;
      was_contact[std::size_t(leg)] = row.contact[std::size_t(leg)];
      const Eigen::Vector3d plan_force = row.plan_base_in_world.linear() * Eigen::Vector3d(plan.lambda_in_base.col(leg));
      force_squared += (row.mean_foot_force_in_world.col(leg) - plan_force).squaredNorm();
      ++force_samples;
    }
  }
  r.force_rms_error_n = force_samples > 0 ? std::sqrt(force_squared / force_samples) : 0;
  std::vector<double> slips;
  for (const StancePhase& phase : r.stance_phases) slips.push_back(phase.slip_m);
  r.foot_slip_m = 0;
  for (double s : slips) r.foot_slip_m += s;
  r.slip_median_m = percentile(slips, 0.5);
  r.slip_p95_m = percentile(slips, 0.95);
  r.slip_max_m = slips.empty() ? 0 : *std::max_element(slips.begin(), slips.end());
}

void checkSimulationInput(const Trajectory& trajectory, const SimulationOptions& options) {
  const auto& ticks = trajectory.ticks;
  if (ticks.empty()) throw std::invalid_argument("the trajectory has no ticks");
  for (std::size_t k = 1; k < ticks.size(); ++k)
    if (!(ticks[k].time > ticks[k - 1].time))
      throw std::invalid_argument("trajectory times must increase (tick " + std::to_string(ticks[k].tick) + ")");
  if (!(options.settle_seconds >= 0)) throw std::invalid_argument("settle time must not be negative");
  if (!(options.end_hold_seconds >= 0) || options.end_hold_seconds > 60) throw std::invalid_argument("the end hold must be in [0, 60] s");
  if (!(options.contact_on_n > options.contact_off_n) || options.contact_off_n < 0)
    throw std::invalid_argument("the contact hysteresis needs on > off >= 0 N");
  if (!(options.contact_bridge_s >= 0) || options.contact_bridge_s > 1) throw std::invalid_argument("the contact dropout bridge must be in [0, 1] s");
  if (!(options.latency_s >= 0) || options.latency_s > 1) throw std::invalid_argument("the latency must be in [0, 1] s");
}

// The base's lowest height and largest roll and pitch so far; a fall below the height or beyond the angle.
void watchBase(SimulationResult& result, const MeasuredState& m, const SimulationOptions& options) {
  double roll = 0, pitch = 0, yaw = 0;
  rollPitchYaw(m.base_in_world.linear(), roll, pitch, yaw);
  const double height = options.ground.flat() ? m.base_in_world.translation().z() : options.ground.distanceAbove(m.base_in_world.translation());
  result.min_base_height_m = std::min(result.min_base_height_m, height);
  result.max_roll_rad = std::max(result.max_roll_rad, std::abs(roll));
  result.max_pitch_rad = std::max(result.max_pitch_rad, std::abs(pitch));
  if (height < options.fall_height_m || std::abs(roll) > options.fall_angle_rad || std::abs(pitch) > options.fall_angle_rad)
    result.fell = true;
}

// One tick of sim.csv: the plan, the measured state, the tick's mean foot forces, the contacts.
SimulationRow simulationRow(const TrajectoryTick& tick, int k, const MeasuredState& m, const Eigen::Vector4d& normal,
                            const FootPositions& force, const ContactTracker& contacts, const PlanTracker& controller) {
  SimulationRow row;
  row.tick = tick.tick;
  row.time_s = tick.time;
  row.q_planned = tick.state.q;
  row.measured = m;
  row.mean_foot_normal_force_n = normal;
  row.mean_foot_force_in_world = force;
  row.contact = contacts.contact();
  for (int leg = 0; leg < kLegs; ++leg) {
    row.slip_m[leg] = row.contact[std::size_t(leg)] ? contacts.slip()[leg] : 0.0;
    row.plan_standing[std::size_t(leg)] = controller.planStanding(k, leg);
  }
  row.plan_base_in_world = controller.planBase(k);
  return row;
}

// What the tracker sees: the state itself, or (with latency) its base and feet some steps late.
struct TrackerView {
  LatencyBuffer latency;
  MeasuredState seen;
  bool delayed() const { return latency.delaySteps() > 0; }
  void observe(const MeasuredState& m, const PhysicsEngine& engine) {
    if (!delayed()) return;
    latency.push(m, engine.appliedTorques());
    seen = latency.delayedWithJointsOf(m);
  }
  const MeasuredState& of(const MeasuredState& m) const { return delayed() ? seen : m; }
};

std::unique_ptr<PhysicsEngine> simulationEngine(const RobotModel& model, const RobotConfig& config, const SimulationOptions& options) {
  return options.mismatch ? makeMismatchedEngine(options.engine, model, config, *options.mismatch, options.dt_s, options.ground)
                          : makePhysicsEngine(options.engine, model, config, options.dt_s, options.ground);
}

}  // namespace

double contactPointSlide(const MeasuredState& before, const MeasuredState& after, int leg, double radius, const GroundPlane& ground) {
  const double dt = after.time_s - before.time_s;
  if (!(dt > 0)) return 0;
  const Eigen::Vector3d v_centre = (after.feet_in_world.col(leg) - before.feet_in_world.col(leg)) / dt;
  const Eigen::AngleAxisd turn(after.shank_rotation_in_world[std::size_t(leg)] * before.shank_rotation_in_world[std::size_t(leg)].transpose());
  const Eigen::Vector3d omega = turn.angle() * turn.axis() / dt;
  if (!ground.flat()) {
    const Eigen::Vector3d n = ground.normal();
    const Eigen::Vector3d v_contact = v_centre + omega.cross(Eigen::Vector3d(-radius * n));
    return (v_contact - v_contact.dot(n) * n).norm() * dt;
  }
  const Eigen::Vector3d v_contact = v_centre + omega.cross(Eigen::Vector3d(0, 0, -radius));
  return v_contact.head<2>().norm() * dt;
}

Eigen::Isometry3d baseOnGround(const RobotModel& model, const Snapshot& state, const GroundPlane& ground) {
  FootPositions feet;
  forwardKinematics(model, state.q, feet);
  const Eigen::Matrix3d rotation = state.base_orientation_in_world.normalized().toRotationMatrix();
  const bool any_contact = std::any_of(state.contact.begin(), state.contact.end(), [](bool c) { return c; });
  double lowest = 1e300;
  if (!ground.flat()) {
    // The feet's heights above the plane with the base at height 0 over (x, y); moving the base
    // up by dz lifts each by dz n.z.
    const Eigen::Vector3d at(state.base_position_in_world.x(), state.base_position_in_world.y(), 0.0);
    for (int leg = 0; leg < kLegs; ++leg)
      if (state.contact[std::size_t(leg)] || !any_contact) lowest = std::min(lowest, ground.distanceAbove(at + rotation * feet.col(leg)));
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = rotation;
    base.translation() = at + Eigen::Vector3d(0, 0, (model.foot_radius - lowest) / ground.normal().z());
    return base;
  }
  for (int leg = 0; leg < kLegs; ++leg)
    if (state.contact[std::size_t(leg)] || !any_contact) lowest = std::min(lowest, (rotation * feet.col(leg)).z());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = rotation;
  base.translation() = Eigen::Vector3d(state.base_position_in_world.x(), state.base_position_in_world.y(), model.foot_radius - lowest);
  return base;
}

void applyTrackingConfig(SimulationOptions& o, const TrackingConfig& t) {
  o.gains = {t.swing_kp, t.swing_kd};
  o.stance.joint = o.gains;
  o.stance.standing_joint = {t.standing_kp, t.standing_kd};
  o.contact_on_n = t.contact_on_n;
  o.contact_off_n = t.contact_off_n;
  o.fall_height_m = t.fall_height_m;
  for (const auto& [key, value] : t.stance_settings)
    setSetting(stanceTrackingSettings(), o.stance, key, value, "tracking.stance_settings");
}

SimulationOptions simulationOptionsFor(const RobotConfig& config) {
  SimulationOptions o;
  applyTrackingConfig(o, config.tracking);
  return o;
}

Trajectory withEndHold(const Trajectory& trajectory, double hold_seconds, double min_spacing_s) {
  Trajectory held = trajectory;
  const auto& ticks = trajectory.ticks;
  if (ticks.empty() || !(hold_seconds > 0)) return held;
  const double last_spacing = ticks.size() > 1 ? ticks.back().time - ticks[ticks.size() - 2].time : hold_seconds;
  // As many ticks as fit at about the last spacing (at least min_spacing_s apart), spread evenly
  // over exactly hold_seconds.
  const long count = std::max(1L, std::lround(hold_seconds / std::max({last_spacing, min_spacing_s, 1e-9})));
  for (long i = 1; i <= count; ++i) {
    TrajectoryTick tick = ticks.back();
    tick.tick += int(i);
    tick.time += hold_seconds * double(i) / double(count);
    held.ticks.push_back(tick);
  }
  return held;
}

SimulationResult simulateTrajectory(const RobotModel& model, const RobotConfig& config, const Trajectory& trajectory,
                                    const SimulationOptions& options) {
  const auto& ticks = trajectory.ticks;
  checkSimulationInput(trajectory, options);
  const auto wall_start = std::chrono::steady_clock::now();
  const std::unique_ptr<PhysicsEngine> engine = simulationEngine(model, config, options);
  const Trajectory tracked = withEndHold(trajectory, options.end_hold_seconds, options.dt_s);  // its ramps finish, shifts settle
  const std::unique_ptr<PlanTracker> tracker = makePlanTracker(model, config, tracked, options.tracking, options.stance, options.gains,
                                                               options.gravity_feedforward, options.ground);
  PlanTracker& controller = *tracker;
  SimulationResult result;
  result.engine = engineName(options.engine);
  result.min_base_height_m = 1e300;
  auto watch = [&](const MeasuredState& state) { watchBase(result, state, options); };

  const Snapshot& first = ticks.front().state;
  engine->setState(first.q, baseOnGround(model, first, options.ground));
  MeasuredState m = engine->state();
  result.start_base_in_world = m.base_in_world;
  watch(m);
  TrackerView view{LatencyBuffer(int(std::lround(options.latency_s / options.dt_s))), m};
  view.observe(m, *engine);
  controller.start(view.of(m));
  // One engine step under the tracker's torques at tick k, fraction alpha of the way there.
  auto step = [&](int k, double alpha) {
    if (options.cancel && *options.cancel) throw SimulationCancelled();
    engine->stepTorques(controller.torques(k, alpha, view.of(m)));
    m = engine->state();
    view.observe(m, *engine);
    watch(m);
  };
  const long settle_steps = std::lround(options.settle_seconds / options.dt_s);
  for (long s = 0; s < settle_steps; ++s) step(0, 1.0);
  result.settle_drift_m = (m.base_in_world.translation() - result.start_base_in_world.translation()).norm();

  ContactTracker contacts(model.foot_radius, options.contact_on_n, options.contact_off_n, options.ground,
                          int(std::lround(options.contact_bridge_s / options.dt_s)));
  contacts.reset(m);
  std::array<int, kLegs> phase_first{};
  auto endPhase = [&](int leg, double slip, int last_tick) {
    result.stance_phases.push_back({leg, phase_first[std::size_t(leg)], std::max(phase_first[std::size_t(leg)], last_tick), slip});
  };
  // The contacts after a step: a phase that ends closes at end_tick, one that begins opens at begin_tick.
  auto updateContacts = [&](int begin_tick, int end_tick) {
    const std::array<bool, kLegs> before = contacts.contact();
    contacts.update(m, [&](int leg, double slip) { endPhase(leg, slip, end_tick); });
    for (int leg = 0; leg < kLegs; ++leg)
      if (!before[std::size_t(leg)] && contacts.contact()[std::size_t(leg)]) phase_first[std::size_t(leg)] = begin_tick;
  };
  auto record = [&](std::size_t k, const Eigen::Vector4d& normal, const FootPositions& force) {
    result.rows.push_back(simulationRow(ticks[k], int(k), m, normal, force, contacts, controller));
  };
  record(0, m.foot_normal_force_n, m.foot_force_in_world);

  // The plan's ticks (recorded), then the held ones to rest: feet watched (slip of the last phases), base measured.
  const int last_tick = int(ticks.size()) - 1;
  long hold_steps = 0;
  for (std::size_t k = 1; k < tracked.ticks.size(); ++k) {
    const bool held = k >= ticks.size();
    const long steps = std::max(1L, std::lround((tracked.ticks[k].time - tracked.ticks[k - 1].time) / options.dt_s));
    Eigen::Vector4d normal_sum = Eigen::Vector4d::Zero();
    FootPositions force_sum = FootPositions::Zero();
    for (long s = 1; s <= steps; ++s) {
      step(int(k), double(s) / double(steps));
      normal_sum += m.foot_normal_force_n;
      force_sum += m.foot_force_in_world;
      updateContacts(held ? last_tick : int(k), held ? last_tick : int(k) - 1);
    }
    if (held) hold_steps += steps;
    else record(k, normal_sum / double(steps), force_sum / double(steps));
  }
  result.rest_base_in_world = m.base_in_world;
  for (int leg = 0; leg < kLegs; ++leg)
    if (contacts.contact()[std::size_t(leg)]) endPhase(leg, contacts.slip()[leg], last_tick);
  result.simulated_seconds = double(settle_steps + hold_steps) * options.dt_s + (ticks.back().time - ticks.front().time);
  summarise(result, trajectory);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace lw
