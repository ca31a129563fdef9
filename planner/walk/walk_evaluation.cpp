#include "walk_evaluation.h"

#include <algorithm>
#include <cmath>

#include "kinematics.h"
#include "rigid_fit.h"
#include "stance.h"
#include "trajectory_io.h"

namespace lw {

namespace {
// The judge's contacts (hysteresis on each foot's height over the ground of the others), the
// stances visited, swing clearances and each tick's contact spread; each tick's feet and heights.
void judgeContacts(const RobotModel& model, const std::vector<FeatureVector>& states, const ContactHysteresis& hyst,
                   const GroundPlane& ground, WalkGeometry& g, std::vector<FootPositions>& feet,
                   std::vector<std::array<double, kLegs>>& heights) {
  const int n = int(states.size());
  feet.assign(std::size_t(n), FootPositions::Zero());
  heights.assign(std::size_t(n), {});
  ContactSet contact{true, true, true, true};
  int stance = 0;
  g.stances_visited.push_back(0);
  for (int t = 0; t < n; ++t) {
    forwardKinematics(model, states[std::size_t(t)].head<kJoints>(), feet[std::size_t(t)]);
    const Eigen::Vector3d gravity = states[std::size_t(t)].segment<3>(kGroupGravity);
    // Heights along the ground's normal: footHeightsAboveGround reads them against its argument.
    const Eigen::Vector3d down = ground.flat() ? gravity : Eigen::Vector3d(-groundNormalInBase(-gravity.normalized(), ground));
    const auto h = heights[std::size_t(t)] = footHeightsAboveGround(feet[std::size_t(t)], down);
    g.foot_height.push_back(*std::max_element(h.begin(), h.end()));
    for (int leg = 0; leg < kLegs; ++leg) {
      if (contact[leg] && h[std::size_t(leg)] > hyst.lift_height) {
        contact[leg] = false;
        stance = swingStanceOfLeg(leg);
        g.stances_visited.push_back(stance);
        g.swing_clearance.push_back(h[std::size_t(leg)]);
      } else if (!contact[leg] && h[std::size_t(leg)] < hyst.touchdown_height) {
        contact[leg] = true;
        stance = (stance + 1) % kStances;
        g.stances_visited.push_back(stance);
      } else if (!contact[leg] && !g.swing_clearance.empty()) {
        g.swing_clearance.back() = std::max(g.swing_clearance.back(), h[std::size_t(leg)]);
      }
    }
    double lo = 1e9, hi = -1e9;
    for (int leg = 0; leg < kLegs; ++leg)
      if (contact[leg]) lo = std::min(lo, h[std::size_t(leg)]), hi = std::max(hi, h[std::size_t(leg)]);
    g.contact_spread.push_back(hi >= lo ? hi - lo : 0.0);
    g.contact.push_back(contact);
    g.stance_per_tick.push_back(stance);
  }
  // The expected order: 0 1 2 3 4 5 6 7 0 1 ...
  g.stances_in_order = g.stances_visited.size() > 1;
  for (std::size_t i = 0; i < g.stances_visited.size(); ++i)
    if (g.stances_visited[i] != int(i % kStances)) g.stances_in_order = false;

}

std::vector<Eigen::Vector4d> baseFitWeights(const std::vector<ContactSet>& contact, const std::vector<std::array<double, kLegs>>& heights,
                                            const ContactHysteresis& hyst) {
  // Each foot's weight in the base fit: ramps after touch-down and before lift-off (the walk's
  // first and last contact phases count as long), times how far it is from rising to its lift.
  const int n = int(contact.size());
  std::vector<Eigen::Vector4d> fit_weight(static_cast<std::size_t>(n), Eigen::Vector4d::Ones());
  if (hyst.fit_ramp_ticks > 0) {
    const double ramp = hyst.fit_ramp_ticks;
    for (int leg = 0; leg < kLegs; ++leg) {
      int since = 1000000;
      for (int t = 0; t < n; ++t) {
        const bool c = contact[std::size_t(t)][leg];
        since = c ? (t > 0 && !contact[std::size_t(t - 1)][leg] ? 0 : since + 1) : 0;
        const double rise = std::clamp(1.0 - heights[std::size_t(t)][std::size_t(leg)] / hyst.lift_height, 0.0, 1.0);
        fit_weight[std::size_t(t)][leg] = c ? std::min(1.0, (since + 1) / ramp) * rise : 0.0;
      }
      int until = 1000000;
      for (int t = n - 1; t >= 0; --t) {
        const bool c = contact[std::size_t(t)][leg];
        until = c ? (t + 1 < n && !contact[std::size_t(t + 1)][leg] ? 0 : until + 1) : 0;
        fit_weight[std::size_t(t)][leg] *= std::min(1.0, (until + 1) / ramp);
      }
    }
  }

  return fit_weight;
}

// The base in the world, fitted to the anchored standing feet tick by tick; step lengths, the
// standing feet's slips, the LP verdict of each tick and the distance walked.
void judgeWorldMotion(const RobotModel& model, const RobotConfig& config, const std::vector<FeatureVector>& states,
                      const std::vector<FootPositions>& feet, const std::vector<Eigen::Vector4d>& fit_weight, const GroundPlane& ground,
                      WalkGeometry& g) {
  const int n = int(states.size());
  // World motion: level the first pose on the ground, then fit the base to anchored feet.
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  {
    const Eigen::Vector3d gravity = states[0].segment<3>(kGroupGravity);
    base.linear() = Eigen::Quaterniond::FromTwoVectors(gravity.normalized(), -Eigen::Vector3d::UnitZ()).toRotationMatrix();
    double lowest = 0;
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d foot = base.linear() * feet[0].col(leg);
      lowest += (ground.flat() ? foot.z() : ground.normal().dot(foot)) / kLegs;
    }
    base.translation() = ground.flat() ? Eigen::Vector3d(0, 0, config.foot_radius - lowest)
                                       : Eigen::Vector3d((config.foot_radius - lowest) * ground.normal());
  }
  const Eigen::Vector3d forward = ground.rotation().col(0);  // up the slope: the walk's direction
  FootPositions anchors = base * feet[0].colwise().homogeneous();
  ContactSet anchored{true, true, true, true};
  std::vector<double> slips;
  int stable = 0;
  const Eigen::Vector3d start = base.translation();
  for (int t = 0; t < n; ++t) {
    ContactSet use = g.contact[std::size_t(t)];
    for (int leg = 0; leg < kLegs; ++leg) use[leg] = use[leg] && anchored[leg];
    int count = 0;
    for (bool c : use) count += c;
    Eigen::Vector4d weight = Eigen::Vector4d::Zero();
    for (int leg = 0; leg < kLegs; ++leg)
      if (use[leg]) weight[leg] = std::max(fit_weight[std::size_t(t)][leg], 1e-3);  // all 1 without ramps
    if (count >= 3) base = fitRigidTransform(feet[std::size_t(t)], anchors, weight).transform;
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d world = base * feet[std::size_t(t)].col(leg);
      if (g.contact[std::size_t(t)][leg] && !anchored[leg]) {
        g.step_lengths.push_back(ground.flat() ? world.x() - anchors(0, leg) : forward.dot(world - anchors.col(leg)));
        // Touch-down: the foot stays here, on the ground (z = foot radius; on a slope, its plane
        // at the foot's radius). Anchoring it
        // where the plan's world put it chained each fit's small tilt into the next: over 50
        // windows the plan's own world had climbed to a 0.23 rad slope, its feet 0.7 m up,
        // while its feet stayed within 0.016 rad of level in the base frame.
        anchors.col(leg) = world;
        if (ground.flat()) anchors(2, leg) = config.foot_radius;
        else anchors.col(leg) += (config.foot_radius - ground.distanceAbove(world)) * ground.normal();
        anchored[leg] = true;
      } else if (!g.contact[std::size_t(t)][leg]) {
        if (anchored[leg]) anchors.col(leg) = world;  // lift-off: remembered for the step length
        anchored[leg] = false;
      } else {
        slips.push_back((world - anchors.col(leg)).norm());
      }
    }
    g.base_in_world.push_back(base);
    const Snapshot s =
        snapshotFromFeatures(model, config, states[std::size_t(t)], g.contact[std::size_t(t)], g.stance_per_tick[std::size_t(t)], base, ground);
    g.stable_lp.push_back(s.stable);
    stable += s.stable;
  }
  g.stable_fraction_lp = double(stable) / n;
  g.distance = ground.flat() ? g.base_in_world.back().translation().x() - start.x()
                             : forward.dot(g.base_in_world.back().translation() - start);
  if (!slips.empty()) {
    std::sort(slips.begin(), slips.end());
    g.slip_median = slips[slips.size() / 2];
    g.slip_p95 = slips[(slips.size() * 95 + 99) / 100 - 1];  // nearest rank: ceil(0.95 n) - 1
    g.slip_max = slips.back();
  }
}

void judgeJointRates(const std::vector<FeatureVector>& states, double dt, WalkGeometry& g) {
  const int n = int(states.size());
  JointVector previous_velocity = JointVector::Zero();
  for (int t = 1; t < n; ++t) {
    const JointVector v = (states[std::size_t(t)].head<kJoints>() - states[std::size_t(t - 1)].head<kJoints>()) / dt;
    g.max_joint_velocity = std::max(g.max_joint_velocity, v.cwiseAbs().maxCoeff());
    if (t > 1) g.max_joint_acceleration = std::max(g.max_joint_acceleration, ((v - previous_velocity) / dt).cwiseAbs().maxCoeff());
    previous_velocity = v;
  }
}

}  // namespace

WalkGeometry judgeWalk(const RobotModel& model, const RobotConfig& config, const std::vector<FeatureVector>& states,
                       double tick_hz, const ContactHysteresis& hyst, const GroundPlane& ground) {
  WalkGeometry g;
  const int n = int(states.size());
  if (n == 0) return g;
  const double dt = 1.0 / tick_hz;
  std::vector<FootPositions> feet;
  std::vector<std::array<double, kLegs>> heights;
  judgeContacts(model, states, hyst, ground, g, feet, heights);
  judgeWorldMotion(model, config, states, feet, baseFitWeights(g.contact, heights, hyst), ground, g);
  judgeJointRates(states, dt, g);
  return g;
}

WalkGeometry judgePlan(const RobotModel& model, const RobotConfig& config, const WalkPlan& plan, double tick_hz, const GroundPlane& ground) {
  std::vector<FeatureVector> states;
  states.reserve(plan.ticks.size());
  for (const auto& t : plan.ticks) states.push_back(t.x);
  return judgeWalk(model, config, states, tick_hz, {}, ground);
}

Trajectory walkTrajectory(const RobotModel& model, const RobotConfig& config, const WalkPlan& plan, const WalkGeometry& g,
                          double tick_hz, const GroundPlane& ground) {
  Trajectory traj;
  traj.has_stance_pred = true;
  for (std::size_t t = 0; t < plan.ticks.size(); ++t) {
    TrajectoryTick tick;
    tick.tick = int(t);
    tick.time = double(t) / tick_hz;
    tick.p_stable = plan.ticks[t].p_stable;
    tick.stance_pred = likeliestStance(plan.ticks[t].stance_probability);
    tick.state = snapshotFromFeatures(model, config, plan.ticks[t].x, g.contact[t], g.stance_per_tick[t], g.base_in_world[t], ground);
    traj.ticks.push_back(std::move(tick));
  }
  return traj;
}

}  // namespace lw
