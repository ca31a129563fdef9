#include "am_evaluation.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "stance.h"
#include "rigid_fit.h"
#include "stability_lp.h"
#include "support_polygon.h"
#include "trajectory_io.h"

namespace lw {
namespace {

JointVector jointsOf(const FeatureVector& x) { return x.segment<kJoints>(kGroupQ); }
Eigen::Vector3d gravityOf(const FeatureVector& x) { return x.segment<3>(kGroupGravity); }

// CoM minus the centroid of the contact feet, in the plane perpendicular to gravity.
Eigen::Vector2d comRelativeToFeet(const FootPositions& feet, const ContactSet& contact, const Eigen::Vector3d& com,
                                  const Eigen::Vector3d& gravity) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int n = 0;
  for (int leg = 0; leg < kLegs; ++leg)
    if (contact[leg]) {
      centroid += feet.col(leg);
      ++n;
    }
  if (n) centroid /= n;
  return projectAlongGravity(com, gravity) - projectAlongGravity(centroid, gravity);
}


bool stableByLp(const EvaluationContext& ctx, const JointVector& q, const Eigen::Vector3d& gravity, const ContactSet& contact) {
  return isStaticallyStable(stabilityProblemOf(ctx.model, ctx.config, q, gravity, contact));
}
}  // namespace

ContactSet groundedContacts(const ContactSet& predicted, const FootPositions& feet, const Eigen::Vector3d& gravity) {
  ContactSet out = predicted;
  int n = 0;
  for (bool c : predicted) n += c;
  if (n < 4) return out;  // three points always define their own plane
  const auto heights = footHeightsAboveGround(feet, gravity);
  const auto highest = std::max_element(heights.begin(), heights.end());
  if (*highest > kPredictedContactTolerance) out[std::size_t(highest - heights.begin())] = false;
  return out;
}

WilsonInterval wilsonInterval(int successes, int n, double z) {
  WilsonInterval w;
  w.successes = successes;
  w.n = n;
  if (n <= 0) return w;
  const double p = double(successes) / n, z2 = z * z;
  const double denom = 1 + z2 / n;
  const double centre = (p + z2 / (2 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / denom;
  w.p = p;
  // Clamped so that lo <= p <= hi holds exactly, also where rounding would break it at 0 and 1.
  w.lo = successes == 0 ? 0.0 : std::min(p, std::max(0.0, centre - half));
  w.hi = successes == n ? 1.0 : std::max(p, std::min(1.0, centre + half));
  return w;
}

ContactSet predictedContacts(const std::array<double, kStanceOutputs>& prob) { return stanceContacts(likeliestStance(prob)); }

EpisodeOutcome evaluateTrajectory(EvaluationContext& ctx, const std::vector<FeatureVector>& commanded,
                                  const ContactSet& contact0, const std::optional<ContactSet>& predicted) {
  EpisodeOutcome o;
  if (commanded.empty()) return o;
  const double dt = 1.0 / ctx.tick_hz;
  FootPositions feet0;
  forwardKinematics(ctx.model, jointsOf(commanded.front()), feet0);
  BodyPoses poses;
  JointVector previous_velocity = JointVector::Zero();
  for (std::size_t t = 0; t < commanded.size(); ++t) {
    const JointVector q = jointsOf(commanded[t]);
    if (!q.allFinite()) {
      o.within_joint_limits = false;
      o.max_joint_velocity = o.max_joint_acceleration = std::numeric_limits<double>::infinity();
      return o;
    }
    o.within_joint_limits &= withinJointLimits(ctx.model, q);
    bodyPoses(ctx.model, q, poses);
    if (o.collision_free && ctx.collisions.inCollision(poses)) o.collision_free = false;
    FootPositions feet;
    forwardKinematics(ctx.model, q, feet);
    o.stance_foot_drift = std::max(o.stance_foot_drift, fitRigidTransform(feet, feet0, contact0).rms_residual);
    if (t > 0) {
      const JointVector velocity = (q - jointsOf(commanded[t - 1])) / dt;
      o.max_joint_velocity = std::max(o.max_joint_velocity, velocity.cwiseAbs().maxCoeff());
      if (t > 1) o.max_joint_acceleration = std::max(o.max_joint_acceleration, ((velocity - previous_velocity) / dt).cwiseAbs().maxCoeff());
      previous_velocity = velocity;
    }
  }
  const FeatureVector& x0 = commanded.front();
  const FeatureVector& xf = commanded.back();
  const JointVector qf = jointsOf(xf);
  const Eigen::Vector3d gravity = gravityOf(xf);
  FootPositions feet;
  forwardKinematics(ctx.model, qf, feet);
  const Eigen::Vector3d com = centerOfMass(ctx.model, qf);
  for (std::size_t m = 0; m < kSuccessMargins.size(); ++m)
    o.success_by_margin[m] = comInSupportPolygon(feet, contact0, com, gravity, kSuccessMargins[m]);
  o.success_lp = stableByLp(ctx, qf, gravity, contact0);
  // Time to stable: back from the end to the last tick outside (a held state repeats: judged once).
  bool inside = false;
  for (std::size_t t = commanded.size(); t-- > 0;) {
    const bool same = t + 1 < commanded.size() && jointsOf(commanded[t]) == jointsOf(commanded[t + 1]) &&
                      gravityOf(commanded[t]) == gravityOf(commanded[t + 1]);
    if (!same) {
      const JointVector qt = jointsOf(commanded[t]);
      FootPositions feet_t;
      forwardKinematics(ctx.model, qt, feet_t);
      inside = comInSupportPolygon(feet_t, contact0, centerOfMass(ctx.model, qt), gravityOf(commanded[t]), 0.0);
    }
    if (!inside) break;
    o.stable_tick = int(t);
  }
  if (predicted) {
    const ContactSet grounded = groundedContacts(*predicted, feet, gravity);
    o.success_predicted_contacts = comInSupportPolygon(feet, grounded, com, gravity, 0.0);
  }
  o.joint_change = (qf - jointsOf(x0)).norm();
  const JointVector q0 = jointsOf(x0);
  const Eigen::Vector3d com0 = centerOfMass(ctx.model, q0);
  o.com_shift = (comRelativeToFeet(feet, contact0, com, gravity) - comRelativeToFeet(feet0, contact0, com0, gravityOf(x0))).norm();
  return o;
}

std::vector<EpisodeOutcome> evaluateTrajectories(const RobotModel& model, const RobotConfig& config,
                                                 const std::vector<const std::vector<FeatureVector>*>& trajectories,
                                                 const std::vector<ContactSet>& contact0,
                                                 const std::vector<std::optional<ContactSet>>& predicted, int threads,
                                                 double tick_hz) {
  std::vector<EpisodeOutcome> out(trajectories.size());
  const int n = int(trajectories.size());
  threads = std::max(1, std::min(threads, n));
  auto work = [&](int t) {
    SelfCollisionChecker collisions(model, config.self_collision_excluded_pairs);
    EvaluationContext ctx{model, config, collisions, tick_hz};
    for (int i = t; i < n; i += threads) out[std::size_t(i)] = evaluateTrajectory(ctx, *trajectories[std::size_t(i)], contact0[std::size_t(i)], predicted[std::size_t(i)]);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  return out;
}

Trajectory amEpisodeTrajectory(const RobotModel& model, const RobotConfig& config, const Snapshot& start,
                               const std::vector<FeatureVector>& states, const std::vector<double>& p_stable, double tick_hz) {
  Eigen::Isometry3d base0 = Eigen::Isometry3d::Identity();
  base0.translation() = start.base_position_in_world;
  base0.linear() = start.base_orientation_in_world.toRotationMatrix();
  const FootPositions feet_world = base0 * start.feet_in_base.colwise().homogeneous();
  Trajectory traj;
  for (std::size_t t = 0; t < states.size(); ++t) {
    FootPositions feet;
    forwardKinematics(model, states[t].segment<kJoints>(kGroupQ), feet);
    const RigidFit fit = fitRigidTransform(feet, feet_world, start.contact);
    TrajectoryTick tick;
    tick.tick = int(t);
    tick.time = double(t) / tick_hz;
    tick.p_stable = t < p_stable.size() ? p_stable[t] : 0.0;
    tick.state = snapshotFromFeatures(model, config, states[t], start.contact, start.stance, fit.transform);
    traj.ticks.push_back(std::move(tick));
  }
  return traj;
}

}  // namespace lw
