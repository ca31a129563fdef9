#include "walk_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "kinematics.h"

namespace lw {
namespace {
using MatF = nn::Matrix<float>;
constexpr int kTransitionsPerWindow = 4;

// The swing leg planned at tick t: the odd stance of the current transition pair once its
// target weight passes one half.
int plannedSwingLeg(int first_stance, int tick, int ticks_per_transition, double hold, double end_hold) {
  const auto target = stanceTarget(first_stance, tick, ticks_per_transition, hold, end_hold);
  for (int stance = 1; stance < kStances; stance += 2) {
    const StanceBits bits = stanceBits(stance);
    // An odd stance's two bits are both above one half only while it dominates.
    int k0 = -1, k1 = -1;
    for (int k = 0; k < 4; ++k)
      if (bits[k] > 0.5) (k0 < 0 ? k0 : k1) = k;
    if (target[std::size_t(k0)] > 0.5 && target[std::size_t(k1)] > 0.5) return swingLeg(stance);
  }
  return -1;
}

}  // namespace

namespace {
// The ramp weight of tick t towards the next stance: 0 while holding (the first `hold` of each
// transition), then linear to 1; the window's last transition, when `end_hold` > 0, finishes
// its ramp that much earlier, so that the walk ends standing on four feet.
double rampWeight(int tick, int ticks_per_transition, double hold, double end_hold) {
  const double tau = double(tick % ticks_per_transition) / ticks_per_transition;
  const double ramp = tick / ticks_per_transition == kTransitionsPerWindow - 1 ? 1.0 - hold - end_hold : 1.0 - hold;
  return std::clamp((tau - hold) / std::max(1e-9, ramp), 0.0, 1.0);
}
}  // namespace

std::array<double, kLegs> footprintTarget(int first_stance, int tick, int ticks_per_transition, const WalkOptions& o, double end_hold) {
  const int k = tick / ticks_per_transition;
  const double w = rampWeight(tick, ticks_per_transition, o.hold_fraction, end_hold);
  const auto a = nominalFootOffsetSteps((first_stance + k) % kStances), b = nominalFootOffsetSteps((first_stance + k + 1) % kStances);
  std::array<double, kLegs> out{};
  for (int leg = 0; leg < kLegs; ++leg)
    out[std::size_t(leg)] = (isFrontLeg(leg) ? 1.0 : -1.0) * o.nominal_foot_x +
                            ((1 - w) * a[std::size_t(leg)] + w * b[std::size_t(leg)]) * o.step_length;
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

FeatureVector walkStartPose(const Dataset& data) {
  FeatureVector sum = FeatureVector::Zero();
  int n = 0;
  for (int i = 0; i < data.rows; ++i)
    if (!data.isTest(i) && data.stable(i) && data.stance(i) == 0) {
      sum += data.features(i);
      ++n;
    }
  if (n == 0) throw DatasetError("the dataset has no stable stance-0 training rows to start a walk from");
  return sum / n;
}

double walkWindowLoss(const TrainedModel& model, const RobotModel& robot, const MatF& z, const JointVector& q_before_1,
                      const JointVector& q_before_2, int first_stance, const WalkOptions& o, MatF* grad_z, bool last_window,
                      WalkWorkspace* workspace) {
  std::optional<WalkWorkspace> own;
  WalkWorkspace& ws = workspace ? *workspace : own.emplace(o.threads);
  const int n = int(z.cols());
  const double end_hold = last_window ? o.end_hold_fraction : 0.0;
  const int per_transition = std::max(1, n / kTransitionsPerWindow);
  const Standardizer& st = model.standardizer;
  // Forward passes (decoder and predictors), column blocks in parallel.
  const int blocks = std::max(1, std::min(ws.pool.threads(), n / 32 + 1));
  MatF x(kFeatureDim, n), stab(1, n), stance(kStanceOutputs, n);
  std::vector<std::pair<int, int>> ranges(static_cast<std::size_t>(blocks));
  for (int b = 0; b < blocks; ++b) ranges[std::size_t(b)] = {n * b / blocks, n * (b + 1) / blocks};
  auto forEachBlock = [&](const std::function<void(int, int, int)>& fn) {
    ws.pool.run([&](int b) {
      if (b >= blocks) return;
      const auto [c0, c1] = ranges[std::size_t(b)];
      if (c1 > c0) fn(b, c0, c1 - c0);
    });
  };
  forEachBlock([&](int b, int c0, int cols) {
    const MatF zb = z.middleCols(c0, cols);
    x.middleCols(c0, cols) = nn::forward(model.latent.decoder, zb, ws.decoder[std::size_t(b)]);
    stab.middleCols(c0, cols) = nn::forward(model.latent.stability, zb, ws.stability[std::size_t(b)]);
    stance.middleCols(c0, cols) = nn::forward(model.latent.stance, zb, ws.stance[std::size_t(b)]);
  });

  std::vector<JointVector> q(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t)
    q[std::size_t(t)] = x.col(t).head<kJoints>().cast<double>().cwiseProduct(st.std_dev.head<kJoints>()) + st.mean.head<kJoints>();
  std::vector<JointVector> dq(std::size_t(n), JointVector::Zero());
  MatF d_stab = MatF::Zero(1, n), d_stance = MatF::Zero(kStanceOutputs, n);
  double loss = 0;
  auto qAt = [&](int t) -> const JointVector& { return t >= 0 ? q[std::size_t(t)] : (t == -1 ? q_before_1 : q_before_2); };
  for (int t = 0; t < n; ++t) {
    const JointVector v = q[std::size_t(t)] - qAt(t - 1);
    const JointVector a = q[std::size_t(t)] - 2 * qAt(t - 1) + qAt(t - 2);
    loss += o.velocity_weight * v.squaredNorm() + o.acceleration_weight * a.squaredNorm();
    dq[std::size_t(t)] += 2 * o.velocity_weight * v + 2 * o.acceleration_weight * a;
    if (t >= 1) dq[std::size_t(t - 1)] += -2 * o.velocity_weight * v - 4 * o.acceleration_weight * a;
    if (t >= 2) dq[std::size_t(t - 2)] += 2 * o.acceleration_weight * a;
    loss += o.stability_weight * nn::bceWithLogit(double(stab(0, t)), 1.0);
    d_stab(0, t) = float(o.stability_weight * (nn::sigmoid(double(stab(0, t))) - 1.0));
    const auto target = stanceTarget(first_stance, t, per_transition, o.hold_fraction, end_hold);
    for (int k = 0; k < kStanceOutputs; ++k) {
      loss += o.stance_weight * nn::bceWithLogit(double(stance(k, t)), target[std::size_t(k)]);
      d_stance(k, t) = float(o.stance_weight * (nn::sigmoid(double(stance(k, t))) - target[std::size_t(k)]));
    }
  }
  // Foot terms on the feet of the decoded joint angles (forward kinematics and Jacobians).
  const bool feet_terms = o.ground_weight > 0 || o.slip_weight > 0 || o.clearance_weight > 0 || o.footprint_weight > 0 || o.sway_weight > 0;
  if (feet_terms) {
    std::vector<FootPositions> feet(static_cast<std::size_t>(n));
    std::vector<LegJacobians> jac(static_cast<std::size_t>(n));
    std::vector<int> swing(static_cast<std::size_t>(n));
    for (int t = 0; t < n; ++t) {
      forwardKinematics(robot, q[std::size_t(t)], feet[std::size_t(t)], &jac[std::size_t(t)]);
      swing[std::size_t(t)] = plannedSwingLeg(first_stance, t, per_transition, o.hold_fraction, end_hold);
    }
    // Contact terms of a foot fade in over contact_ramp_ticks after it touches down and out
    // before it lifts (a one-tick switch gave 12-14 rad/s spikes, METHOD.md).
    std::vector<std::array<double, kLegs>> contact_weight(static_cast<std::size_t>(n));
    for (int leg = 0; leg < kLegs; ++leg) {
      int last_change = -1000000;
      for (int t = 0; t < n; ++t) {
        if (t > 0 && (swing[std::size_t(t)] == leg) != (swing[std::size_t(t - 1)] == leg)) last_change = t;
        contact_weight[std::size_t(t)][std::size_t(leg)] = double(t - last_change);
      }
      int next_change = 1000000;
      for (int t = n - 1; t >= 0; --t) {
        if (t + 1 < n && (swing[std::size_t(t)] == leg) != (swing[std::size_t(t + 1)] == leg)) next_change = t + 1;
        double& w = contact_weight[std::size_t(t)][std::size_t(leg)];
        w = swing[std::size_t(t)] == leg ? 0.0
                                         : std::clamp(std::min(w, double(next_change - t)) / std::max(1, o.contact_ramp_ticks), 0.0, 1.0);
      }
    }
    // The tick at which each foot last landed (its contact terms fully on), or the window start.
    std::vector<std::array<int, kLegs>> landed(static_cast<std::size_t>(n));
    for (int leg = 0; leg < kLegs; ++leg) {
      int since = 0;
      for (int t = 0; t < n; ++t) {
        if (t > 0 && swing[std::size_t(t - 1)] == leg && swing[std::size_t(t)] != leg) since = t + o.contact_ramp_ticks;
        landed[std::size_t(t)][std::size_t(leg)] = since;
      }
    }
    int phase_start = 0;
    for (int t = 0; t < n; ++t) {
      if (t > 0 && swing[std::size_t(t)] != swing[std::size_t(t - 1)]) phase_start = t;
      const Eigen::Vector3d up = -(x.col(t).segment<3>(kGroupGravity).cast<double>().cwiseProduct(st.std_dev.segment<3>(kGroupGravity)) +
                                   st.mean.segment<3>(kGroupGravity))
                                      .normalized();
      const FootPositions& p = feet[std::size_t(t)];
      std::array<Eigen::Vector3d, kLegs> dp{};
      for (auto& v : dp) v.setZero();
      std::vector<int> contact;
      for (int leg = 0; leg < kLegs; ++leg)
        if (leg != swing[std::size_t(t)]) contact.push_back(leg);
      double mean_h = 0;
      for (int leg : contact) mean_h += up.dot(p.col(leg)) / double(contact.size());
      const auto& cw = contact_weight[std::size_t(t)];
      if (o.ground_weight > 0)
        for (int leg : contact) {
          const double d = up.dot(p.col(leg)) - mean_h, w = o.ground_weight * cw[std::size_t(leg)];
          loss += w * d * d;
          dp[std::size_t(leg)] += 2 * w * d * up;
        }
      if (o.clearance_weight > 0 && swing[std::size_t(t)] >= 0) {
        // Middle half of this swing: the swing lasts one transition's worth of ticks.
        const int into = t - phase_start;
        if (into >= per_transition / 4 && into < 3 * per_transition / 4) {
          const int s = swing[std::size_t(t)];
          const double deficit = o.clearance - (up.dot(p.col(s)) - mean_h);
          if (deficit > 0) {
            loss += o.clearance_weight * deficit * deficit;
            dp[std::size_t(s)] += -2 * o.clearance_weight * deficit * up;
            for (int leg : contact) dp[std::size_t(leg)] += 2 * o.clearance_weight * deficit * up / double(contact.size());
          }
        }
      }
      if (o.slip_weight > 0) {
        for (std::size_t i = 0; i < contact.size(); ++i)
          for (std::size_t j = i + 1; j < contact.size(); ++j) {
            const int a = contact[i], b = contact[j];
            const int r = o.slip_from_touchdown ? std::max(landed[std::size_t(t)][std::size_t(a)], landed[std::size_t(t)][std::size_t(b)]) : phase_start;
            if (r >= t) continue;
            const FootPositions& anchor = feet[std::size_t(r)];
            const Eigen::Vector3d d = p.col(a) - p.col(b);
            const double len = d.norm(), ref = (anchor.col(a) - anchor.col(b)).norm();
            if (len < 1e-9) continue;
            const double e = len - ref, w = o.slip_weight * std::min(cw[std::size_t(a)], cw[std::size_t(b)]);
            loss += w * e * e;
            dp[std::size_t(a)] += 2 * w * e * d / len;
            dp[std::size_t(b)] -= 2 * w * e * d / len;
          }
      }
      if (o.footprint_weight > 0) {
        // Offsets from the centroid sum to zero on both sides, so each foot's gradient is its own error.
        const auto target = footprintTarget(first_stance, t, per_transition, o, end_hold);
        const double centroid = p.row(0).mean();
        for (int leg = 0; leg < kLegs; ++leg) {
          const double e = p(0, leg) - centroid - target[std::size_t(leg)];
          loss += o.footprint_weight * e * e;
          dp[std::size_t(leg)].x() += 2 * o.footprint_weight * e;
        }
      }
      if (o.sway_weight > 0 && t >= 2) {
        // The base's acceleration over the ground: the second difference of the contact feet's
        // centroid in the base frame (the feet stand still in the world), each foot weighted by
        // its contact ramp over the three ticks, so a landing foot fades in.
        Eigen::Vector3d a = Eigen::Vector3d::Zero();
        std::array<double, kLegs> w{};
        double total = 0;
        for (int leg : contact) {
          w[std::size_t(leg)] = std::min({cw[std::size_t(leg)], contact_weight[std::size_t(t - 1)][std::size_t(leg)],
                                          contact_weight[std::size_t(t - 2)][std::size_t(leg)]});
          total += w[std::size_t(leg)];
        }
        if (total > 1e-9) {
          for (int leg : contact)
            a += w[std::size_t(leg)] / total * (p.col(leg) - 2 * feet[std::size_t(t - 1)].col(leg) + feet[std::size_t(t - 2)].col(leg));
          loss += o.sway_weight * a.squaredNorm();
          for (int leg : contact) {
            const Eigen::Vector3d g = 2 * o.sway_weight * a * (w[std::size_t(leg)] / total);
            dp[std::size_t(leg)] += g;
            dq[std::size_t(t - 1)].segment<3>(kJointsPerLeg * leg) += jac[std::size_t(t - 1)][std::size_t(leg)].transpose() * (-2 * g);
            dq[std::size_t(t - 2)].segment<3>(kJointsPerLeg * leg) += jac[std::size_t(t - 2)][std::size_t(leg)].transpose() * g;
          }
        }
      }
      for (int leg = 0; leg < kLegs; ++leg)
        dq[std::size_t(t)].segment<3>(kJointsPerLeg * leg) += jac[std::size_t(t)][std::size_t(leg)].transpose() * dp[std::size_t(leg)];
    }
  }
  if (!grad_z) return loss;
  MatF d_x = MatF::Zero(kFeatureDim, n);
  for (int t = 0; t < n; ++t) d_x.col(t).head<kJoints>() = dq[std::size_t(t)].cwiseProduct(st.std_dev.head<kJoints>()).cast<float>();
  grad_z->resize(z.rows(), n);
  forEachBlock([&](int b, int c0, int cols) {
    MatF g_dec, g_stab, g_stance;
    nn::backward(model.latent.decoder, ws.decoder[std::size_t(b)], MatF(d_x.middleCols(c0, cols)), nullptr, &g_dec);
    nn::backward(model.latent.stability, ws.stability[std::size_t(b)], MatF(d_stab.middleCols(c0, cols)), nullptr, &g_stab);
    nn::backward(model.latent.stance, ws.stance[std::size_t(b)], MatF(d_stance.middleCols(c0, cols)), nullptr, &g_stance);
    grad_z->middleCols(c0, cols) = g_dec + g_stab + g_stance;
  });
  return loss;
}

WalkPlan planWalk(const TrainedModel& model, const RobotModel& robot, const FeatureVector& start, const WalkOptions& o,
                  const std::function<void(int, int)>& progress) {
  if (o.windows < 1 || o.windows > 100) throw std::invalid_argument("the number of windows must be 1..100");
  if (o.ticks_per_window < 8) throw std::invalid_argument("a window needs at least 8 ticks");
  if (o.hold_fraction < 0 || o.end_hold_fraction < 0 || o.hold_fraction + o.end_hold_fraction > 0.9)
    throw std::invalid_argument("the hold and the end hold must be non-negative and add up to at most 0.9 of a transition");
  const auto t0 = std::chrono::steady_clock::now();
  WalkPlan plan;
  const Standardizer& st = model.standardizer;
  const MatF start_std = st.apply(start).cast<float>();
  Eigen::VectorXf z_last = encodeMean(model.latent, start_std).col(0);
  // The first window's derivatives start from the plan's own first pose, decode(z0); the
  // offset to the real start is ramped out afterwards (as for latent-AM), so the optimiser
  // does not bend the first ticks towards a pose the decoder cannot reach.
  const FeatureVector decoded_start = st.invert(decode(model.latent, MatF(z_last)).col(0).cast<double>());
  const FeatureVector start_offset = start - decoded_start;
  JointVector q1 = decoded_start.head<kJoints>(), q2 = decoded_start.head<kJoints>();
  const int per_transition = o.ticks_per_window / kTransitionsPerWindow;
  WalkWorkspace workspace(o.threads);
  for (int w = 0; w < o.windows; ++w) {
    const int first_stance = (kTransitionsPerWindow * w) % kStances;
    const bool last_window = w + 1 == o.windows;
    const double end_hold = last_window ? o.end_hold_fraction : 0.0;
    MatF z = z_last.replicate(1, o.ticks_per_window);
    MatF grad, velocity = MatF::Zero(z.rows(), z.cols());
    double loss = 0;
    for (int it = 0; it < o.iterations; ++it) {
      loss = walkWindowLoss(model, robot, z, q1, q2, first_stance, o, &grad, last_window, &workspace);
      if (o.optimiser == WalkOptions::Optimiser::PlainGd) {
        z -= float(o.step) * grad;
      } else {
        const float norm = grad.norm();
        const double step = o.step * (1.0 - double(it) / o.iterations);
        if (norm > 0) velocity = float(o.momentum) * velocity + grad / norm;
        z -= float(step * std::sqrt(double(z.cols()))) * velocity;
      }
      if (!z.allFinite()) throw std::runtime_error("the walk optimisation diverged in window " + std::to_string(w + 1) + "; lower --step");
      if (progress) progress(w, it + 1);
    }
    plan.loss_per_window.push_back(walkWindowLoss(model, robot, z, q1, q2, first_stance, o, nullptr, last_window, &workspace));
    plan.iterations_per_window.push_back(o.iterations);
    (void)loss;
    const MatF x = decode(model.latent, z);
    const MatF stab = predictorLogits(model.latent.stability, z), stance = predictorLogits(model.latent.stance, z);
    for (int t = 0; t < o.ticks_per_window; ++t) {
      WalkTick tick;
      tick.x = st.invert(x.col(t).cast<double>());
      const int global_tick = w * o.ticks_per_window + t;
      if (o.start_ramp_ticks > 0 && global_tick < o.start_ramp_ticks)
        tick.x += start_offset * (1.0 - double(global_tick) / o.start_ramp_ticks);
      tick.p_stable = nn::sigmoid(double(stab(0, t)));
      for (int k = 0; k < kStanceOutputs; ++k) tick.stance_probability[std::size_t(k)] = nn::sigmoid(double(stance(k, t)));
      tick.stance_target = stanceTarget(first_stance, t, per_transition, o.hold_fraction, end_hold);
      tick.planned_swing_leg = plannedSwingLeg(first_stance, t, per_transition, o.hold_fraction, end_hold);
      plan.ticks.push_back(tick);
    }
    z_last = z.col(o.ticks_per_window - 1);
    q1 = st.invert(x.col(o.ticks_per_window - 1).cast<double>()).head<kJoints>();
    q2 = st.invert(x.col(o.ticks_per_window - 2).cast<double>()).head<kJoints>();
  }
  plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace lw
