// Sampling one static snapshot per docs/method.md "Sampling the dataset": a stance, nominal feet
// with noise, a CoM target, body height and attitude; joints by IK; rejection of unreachable,
// out-of-limit, low-knee and self-colliding poses; then forces, torques and the LP label.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "ground_plane.h"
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
  // Each draw stands on a ground pitched and rolled uniformly within +-slope_range_rad
  // (docs/method.md "Slopes"); 0: level ground, and the draw's random numbers are today's.
  double slope_range_rad = 0;
  // Each draw's step (m per foot per gait cycle) uniform within [min, max] (the Walk issue's
  // commanded step length); max 0: the config's step_length, and today's random numbers.
  double step_length_min = 0, step_length_max = 0;
  // Each draw's lateral step (m per cycle, to the left) uniform within [lateral_min, lateral_max],
  // and its turn (rad per cycle, to the left) within [yaw_min_rad, yaw_max_rad] (StepCommand,
  // commandedFootPosition); a range of [0, 0]: none, and the draw's random numbers are today's.
  double lateral_min = 0, lateral_max = 0, yaw_min_rad = 0, yaw_max_rad = 0;
};

// Forces, torques, gravity, CoM and the LP label for joint angles q with the base at
// `base_in_world` and the given contact set, standing on `ground` (fills everything in `s` but
// the stance).
void labelSnapshot(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                   const Eigen::Isometry3d& base_in_world, const ContactSet& contact, Snapshot& s, const GroundPlane& ground = {});

// What a rejection reason means, and the config values to look at when every draw fails.
const char* rejectionName(Rejection why);
const char* rejectionConfigHint(Rejection why);
// One line for a stance whose draws all failed: the stance, the counts per reason and the
// config value behind the most frequent one.
std::string samplingFailureMessage(int stance, long draws, const std::array<long, 5>& rejections);

// One draw for `stance`; nullopt (and the reason) when the draw is rejected. With a slope range,
// the pose is drawn in the ground's frame as on level ground, its CoM shifted uphill so that its
// vertical line falls where the level draw's would, then turned onto the ground.
std::optional<Snapshot> drawSnapshot(SamplingContext& ctx, int stance, Rng& rng, Rejection* why = nullptr);

// The nominal standing pose (feet at their nominal positions, CoM over their centroid, mid
// height, level), used by tests and the studio.
std::optional<Snapshot> nominalSnapshot(SamplingContext& ctx);

// The same, with the feet where a four-feet stance (0, 2, 4, 6) of the walk puts them
// (nominalFootOffsetSteps): where a walk starts. On `ground`, the pose turned onto it, its CoM's
// vertical line over the feet's centre.
std::optional<Snapshot> stanceSnapshot(SamplingContext& ctx, int stance, const GroundPlane& ground = {});

}  // namespace lw
