// Sampling one static snapshot per docs/method.md "Sampling the dataset": a stance, nominal feet
// with noise, a CoM target, body height and attitude; joints by IK; rejection of unreachable,
// out-of-limit, low-knee and self-colliding poses; then forces, torques and the LP label.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "random.h"
#include "robot_config.h"
#include "self_collision.h"
#include "snapshot.h"

namespace lw {

enum class Rejection { None, Unreachable, JointLimits, KneeTooLow, SelfCollision };

struct SamplingContext {
  const RobotModel& model;
  const RobotConfig& config;
  SelfCollisionChecker& collisions;
};

// Forces, torques, gravity, CoM and the LP label for joint angles q with the base at
// `base_in_world` and the given contact set (fills everything in `s` but the stance).
void labelSnapshot(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                   const Eigen::Isometry3d& base_in_world, const ContactSet& contact, Snapshot& s);

// What a rejection reason means, and the config values to look at when every draw fails.
const char* rejectionName(Rejection why);
const char* rejectionConfigHint(Rejection why);
// One line for a stance whose draws all failed: the stance, the counts per reason and the
// config value behind the most frequent one.
std::string samplingFailureMessage(int stance, long draws, const std::array<long, 5>& rejections);

// One draw for `stance`; nullopt (and the reason) when the draw is rejected.
std::optional<Snapshot> drawSnapshot(SamplingContext& ctx, int stance, Rng& rng, Rejection* why = nullptr);

// The nominal standing pose (feet at their nominal positions, CoM over their centroid, mid
// height, level), used by tests and the studio.
std::optional<Snapshot> nominalSnapshot(SamplingContext& ctx);

// The same, with the feet where a four-feet stance (0, 2, 4, 6) of the walk puts them
// (nominalFootOffsetSteps): where a walk starts.
std::optional<Snapshot> stanceSnapshot(SamplingContext& ctx, int stance);

}  // namespace lw
