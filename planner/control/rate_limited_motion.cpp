#include "rate_limited_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "rigid_fit.h"
#include "static_features.h"
#include "worker_pool.h"

namespace lw {
namespace {

// The pose at fraction s of the way: the base at `base_motion` interpolated, the standing feet
// held at `feet0` (in the start's base frame).
JointVector poseAt(const RobotModel& model, const JointVector& q0, const JointVector& q_target, const FootPositions& feet0,
                   const ContactSet& contact, const Eigen::Isometry3d& base_motion, double s) {
  const Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity().slerp(s, Eigen::Quaterniond(base_motion.linear()));
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = rotation.toRotationMatrix();
  base.translation() = s * base_motion.translation();
  const Eigen::Isometry3d start_to_base = base.inverse();
  JointVector q = q0 + s * (q_target - q0);
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!contact[std::size_t(leg)]) continue;
    if (auto leg_q = inverseKinematicsLeg(model, leg, start_to_base * feet0.col(leg))) q.segment<3>(kJointsPerLeg * leg) = *leg_q;
  }
  return q;
}

double maxJointVelocity(const std::vector<JointVector>& qs, double tick_hz) {
  double v = 0;
  for (std::size_t t = 1; t < qs.size(); ++t) v = std::max(v, (qs[t] - qs[t - 1]).cwiseAbs().maxCoeff() * tick_hz);
  return v;
}

}  // namespace

std::vector<FeatureVector> rateLimitedMotion(const RobotModel& model, const RobotConfig& config, const FeatureVector& x0,
                                             const FeatureVector& target, const ContactSet& contact, double max_joint_velocity,
                                             double tick_hz, int ticks) {
  const JointVector q0 = x0.segment<kJoints>(kGroupQ), q_target = target.segment<kJoints>(kGroupQ);
  const Eigen::Vector3d gravity0 = x0.segment<3>(kGroupGravity);
  FootPositions feet0, feet_target;
  forwardKinematics(model, q0, feet0);
  forwardKinematics(model, q_target, feet_target);
  // The target's base frame in the start's base frame, from the standing feet.
  const Eigen::Isometry3d base_motion = fitRigidTransform(feet_target, feet0, contact).transform;
  // Enough ticks for the joint-space distance at the speed limit, then more while IK's curve
  // is faster than the straight line somewhere.
  // Only the first `ticks` poses are ever commanded; a path that jumps (IK changing branch or
  // out of reach) cannot be slowed below the limit, so the length is capped.
  const double step = max_joint_velocity / tick_hz;
  const int max_n = std::max(1, 4 * ticks);
  int n = std::clamp(int(std::ceil((q_target - q0).cwiseAbs().maxCoeff() / step)), 1, max_n);
  std::vector<JointVector> qs;
  for (int attempt = 0; attempt < 12; ++attempt) {
    qs.assign(1, q0);
    for (int t = 1; t <= std::min(n, ticks); ++t) qs.push_back(poseAt(model, q0, q_target, feet0, contact, base_motion, double(t) / n));
    const double v = maxJointVelocity(qs, tick_hz);
    if (v <= max_joint_velocity || n == max_n) break;
    n = std::min(max_n, int(std::ceil(n * std::min(4.0, 1.02 * v / max_joint_velocity))));
  }
  std::vector<FeatureVector> out;
  out.reserve(std::size_t(ticks) + 1);
  out.push_back(x0);
  for (int t = 1; t <= ticks; ++t) {
    const std::size_t k = std::size_t(std::min(t, int(qs.size()) - 1));
    // Gravity turns with the base: g in the frame of the base at fraction s.
    const double s = std::min(1.0, double(k) / n);
    const Eigen::Matrix3d rotation = Eigen::Quaterniond::Identity().slerp(s, Eigen::Quaterniond(base_motion.linear())).toRotationMatrix();
    out.push_back(staticFeatures(model, config, qs[k], rotation.transpose() * gravity0, contact));
  }
  return out;
}

std::vector<int> nearestStableRows(const Dataset& data, const std::vector<FeatureVector>& x0, const std::vector<ContactSet>& contact0,
                                   int threads) {
  std::vector<int> candidates;
  for (int i = 0; i < data.rows; ++i)
    if (!data.isTest(i) && data.stable(i)) candidates.push_back(i);
  std::vector<int> out(x0.size(), -1);
  const int n = int(x0.size());
  threads = std::max(1, std::min(threads, n));
  auto work = [&](int first) {
    for (int e = first; e < n; e += threads) {
      const JointVector q = x0[std::size_t(e)].segment<kJoints>(kGroupQ);
      double best = std::numeric_limits<double>::infinity();
      for (int row : candidates) {
        const double* r = data.row(row);
        bool same = true;
        for (int leg = 0; leg < kLegs && same; ++leg) same = (r[kColContact + leg] != 0.0) == contact0[std::size_t(e)][std::size_t(leg)];
        if (!same) continue;
        const double d = (Eigen::Map<const JointVector>(r + kGroupQ) - q).squaredNorm();
        if (d < best) best = d, out[std::size_t(e)] = row;
      }
    }
  };
  WorkerPool(threads).run(work);
  return out;
}

}  // namespace lw
