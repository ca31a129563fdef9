#include "walk_window.h"

#include <algorithm>

#include "kinematics.h"

namespace lw {
namespace {
// The ramp weight of tick t towards the next stance: 0 while holding (the first `hold` of each
// transition), then linear to 1; the window's last transition, when `end_hold` > 0, finishes
// its ramp that much earlier, so that the walk ends standing on four feet.
double rampWeight(int tick, int ticks_per_transition, double hold, double end_hold) {
  const double tau = double(tick % ticks_per_transition) / ticks_per_transition;
  const double ramp = tick / ticks_per_transition == kTransitionsPerWindow - 1 ? 1.0 - hold - end_hold : 1.0 - hold;
  return std::clamp((tau - hold) / std::max(1e-9, ramp), 0.0, 1.0);
}

double endHold(const WalkSchedule& schedule, const WalkOptions& o) { return schedule.last_window ? o.end_hold_fraction : 0.0; }

// Contact terms of a foot fade in over contact_ramp_ticks after it touches down and out before
// it lifts (a one-tick switch gave 12-14 rad/s spikes, docs/method.md).
void fillContactWeights(WalkWindow& w, int ramp_ticks) {
  const int n = w.ticks;
  w.contact_weight.assign(std::size_t(n), {});
  for (int leg = 0; leg < kLegs; ++leg) {
    int last_change = -1000000;
    for (int t = 0; t < n; ++t) {
      if (t > 0 && (w.swing[std::size_t(t)] == leg) != (w.swing[std::size_t(t - 1)] == leg)) last_change = t;
      w.contact_weight[std::size_t(t)][std::size_t(leg)] = double(t - last_change);
    }
    int next_change = 1000000;
    for (int t = n - 1; t >= 0; --t) {
      if (t + 1 < n && (w.swing[std::size_t(t)] == leg) != (w.swing[std::size_t(t + 1)] == leg)) next_change = t + 1;
      double& weight = w.contact_weight[std::size_t(t)][std::size_t(leg)];
      weight = w.swing[std::size_t(t)] == leg ? 0.0 : std::clamp(std::min(weight, double(next_change - t)) / std::max(1, ramp_ticks), 0.0, 1.0);
    }
  }
}

// The tick at which each foot last landed with its contact terms fully on, or the window start;
// the first tick of each contact phase; the feet in contact.
void fillContactPhases(WalkWindow& w, int ramp_ticks) {
  const int n = w.ticks;
  w.landed.assign(std::size_t(n), {});
  for (int leg = 0; leg < kLegs; ++leg) {
    int since = 0;
    for (int t = 0; t < n; ++t) {
      if (t > 0 && w.swing[std::size_t(t - 1)] == leg && w.swing[std::size_t(t)] != leg) since = t + ramp_ticks;
      w.landed[std::size_t(t)][std::size_t(leg)] = since;
    }
  }
  w.phase_start.assign(std::size_t(n), 0);
  w.contact.assign(std::size_t(n), {});
  int phase_start = 0;
  for (int t = 0; t < n; ++t) {
    if (t > 0 && w.swing[std::size_t(t)] != w.swing[std::size_t(t - 1)]) phase_start = t;
    w.phase_start[std::size_t(t)] = phase_start;
    for (int leg = 0; leg < kLegs; ++leg)
      if (leg != w.swing[std::size_t(t)]) w.contact[std::size_t(t)].push_back(leg);
  }
}
}  // namespace

std::array<Eigen::Vector2d, kLegs> footprintTarget(int first_stance, int tick, int ticks_per_transition, const WalkOptions& o,
                                                   double end_hold) {
  const int k = tick / ticks_per_transition;
  const double w = rampWeight(tick, ticks_per_transition, o.hold_fraction, end_hold);
  const auto a = nominalFootOffsetSteps((first_stance + k) % kStances), b = nominalFootOffsetSteps((first_stance + k + 1) % kStances);
  std::array<Eigen::Vector2d, kLegs> out{};
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int leg = 0; leg < kLegs; ++leg) {
    const double offset = (1 - w) * a[std::size_t(leg)] + w * b[std::size_t(leg)];
    out[std::size_t(leg)] = commandedFootPosition(leg, offset, o.nominal_foot_x, o.nominal_foot_y, o.command);
    mean += out[std::size_t(leg)] / kLegs;
  }
  // A turn moves the four places off their centroid; a straight command keeps it (and its bits).
  if (!o.command.straight())
    for (auto& p : out) p -= mean;
  return out;
}

std::array<double, kStanceOutputs> stanceTarget(int first_stance, int tick, int ticks_per_transition, double hold, double end_hold) {
  const int k = tick / ticks_per_transition;
  const double w = rampWeight(tick, ticks_per_transition, hold, end_hold);
  const StanceBits a = stanceBits((first_stance + k) % kStances), b = stanceBits((first_stance + k + 1) % kStances);
  std::array<double, kStanceOutputs> out{};
  for (int i = 0; i < kStanceOutputs; ++i) out[std::size_t(i)] = (1 - w) * a[std::size_t(i)] + w * b[std::size_t(i)];
  return out;
}

int plannedSwingLeg(const WalkSchedule& schedule, int tick, const WalkOptions& o) {
  const auto target = stanceTarget(schedule.first_stance, tick, schedule.ticksPerTransition(), o.hold_fraction, endHold(schedule, o));
  for (int stance = 1; stance < kStances; stance += 2) {
    const StanceBits bits = stanceBits(stance);
    // An odd stance's two bits are both above one half only while it dominates.
    int k0 = -1, k1 = -1;
    for (int k = 0; k < 4; ++k)
      if (bits[std::size_t(k)] > 0.5) (k0 < 0 ? k0 : k1) = k;
    if (target[std::size_t(k0)] > 0.5 && target[std::size_t(k1)] > 0.5) return swingLeg(stance);
  }
  return -1;
}

double WalkWindow::meanContactHeight(int t) const {
  const auto& legs = contact[std::size_t(t)];
  double mean_h = 0;
  for (int leg : legs) mean_h += normal[std::size_t(t)].dot(feet[std::size_t(t)].col(leg)) / double(legs.size());
  return mean_h;
}

WalkGradient::WalkGradient(int ticks)
    : q(std::size_t(ticks), JointVector::Zero()),
      feet(std::size_t(ticks)),
      com(std::size_t(ticks), Eigen::Vector3d::Zero()),
      stability_logit(std::size_t(ticks), 0.0),
      stance_logits(std::size_t(ticks), std::array<double, kStanceOutputs>{}) {
  for (auto& per_tick : feet)
    for (auto& v : per_tick) v.setZero();
}

void WalkGradient::applyFootGradients(const WalkWindow& window) {
  if (!window.has_feet) return;
  for (std::size_t t = 0; t < feet.size(); ++t)
    for (int leg = 0; leg < kLegs; ++leg) {
      q[t].segment<3>(kJointsPerLeg * leg) += window.jacobians[t][std::size_t(leg)].transpose() * feet[t][std::size_t(leg)];
      feet[t][std::size_t(leg)].setZero();
    }
  for (std::size_t t = 0; t < com.size(); ++t)
    if (!com[t].isZero()) {
      q[t] += window.com_jacobian[t].transpose() * com[t];
      com[t].setZero();
    }
}

WalkWindow makeWalkWindow(const RobotModel& robot, WalkWindowInputs in, const WalkOptions& o, bool with_feet, WorkerPool* pool) {
  WalkWindow w;
  w.schedule = in.schedule;
  w.ticks = in.schedule.ticks;
  w.per_transition = in.schedule.ticksPerTransition();
  w.end_hold = endHold(in.schedule, o);
  w.q = std::move(in.q);
  w.q_before_1 = in.q_before_1;
  w.q_before_2 = in.q_before_2;
  w.stability_logit = std::move(in.stability_logit);
  w.stance_logits = std::move(in.stance_logits);
  w.up = std::move(in.up);
  w.level = o.ground.flat();
  w.normal.resize(w.up.size());
  for (std::size_t t = 0; t < w.up.size(); ++t) w.normal[t] = groundNormalInBase(w.up[t], o.ground);
  const int n = w.ticks;
  w.stance_target.resize(std::size_t(n));
  w.swing.resize(std::size_t(n));
  for (int t = 0; t < n; ++t) {
    w.stance_target[std::size_t(t)] = stanceTarget(w.schedule.first_stance, t, w.per_transition, o.hold_fraction, w.end_hold);
    w.swing[std::size_t(t)] = plannedSwingLeg(w.schedule, t, o);
  }
  fillContactWeights(w, o.contact_ramp_ticks);
  fillContactPhases(w, o.contact_ramp_ticks);
  w.has_feet = with_feet;
  if (with_feet) {
    w.feet.resize(std::size_t(n));
    w.jacobians.resize(std::size_t(n));
    w.com.resize(std::size_t(n));
    w.com_jacobian.resize(std::size_t(n));
    const int blocks = pool ? pool->threads() : 1;
    const auto kinematics = [&](int b) {
      BodyPoses poses;
      for (int t = n * b / blocks; t < n * (b + 1) / blocks; ++t) {
        forwardKinematics(robot, w.q[std::size_t(t)], w.feet[std::size_t(t)], &w.jacobians[std::size_t(t)]);
        bodyPoses(robot, w.q[std::size_t(t)], poses);
        w.com[std::size_t(t)] = centerOfMass(robot, poses);
        w.com_jacobian[std::size_t(t)] = centerOfMassJacobian(robot, poses);
      }
    };
    if (pool)
      pool->run(kinematics);
    else
      kinematics(0);
  }
  return w;
}

}  // namespace lw
