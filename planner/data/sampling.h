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

// What each draw's command and ground are drawn from (the Walk issue's commanded stances): one
// declaration read by the sampler, the generator and `latentwalk generate`. A range of [0, 0] is
// none, and the draw's random numbers are the paper dataset's.
struct DrawRanges {
  // The step (m per foot per gait cycle, negative: backwards) uniform within [min, max]; [0, 0]: the
  // config's step_length.
  double step_length_min = 0, step_length_max = 0;
  // The lateral step (m per cycle, to the left) and the turn (rad per cycle, to the left)
  // (StepCommand, commandedFootPosition).
  double lateral_min = 0, lateral_max = 0, yaw_min_rad = 0, yaw_max_rad = 0;
  // The ground's pitch (uphill ahead) and roll (docs/method.md "Slopes"), each uniform within its
  // range: [-a, a] both for a slope range of a, or one slope ([p, p]) for a model of that slope.
  double pitch_min_rad = 0, pitch_max_rad = 0, roll_min_rad = 0, roll_max_rad = 0;

  bool sloped() const { return pitch_min_rad != 0 || pitch_max_rad != 0 || roll_min_rad != 0 || roll_max_rad != 0; }
  // Pitch and roll both within +-a (`generate --slope-range`).
  static DrawRanges slopeRange(double a_rad) { return {0, 0, 0, 0, 0, 0, -a_rad, a_rad, -a_rad, a_rad}; }
};

struct SamplingContext {
  const RobotModel& model;
  const RobotConfig& config;
  SelfCollisionChecker& collisions;
  DrawRanges ranges = {};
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
