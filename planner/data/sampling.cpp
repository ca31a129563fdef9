#include "sampling.h"

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "stability_lp.h"
#include "statics.h"

namespace lw {
namespace {

Eigen::Matrix3d rotationFromRollPitchYaw(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A pose in the ground's frame (the level ground's: z up from the plane), and the ground. The
// CoM's vertical line meets the ground at com_xy.
struct PoseTargets {
  FootPositions feet_in_world;
  Eigen::Vector2d com_xy;
  double height;
  Eigen::Matrix3d attitude;
  GroundPlane ground;
};

// Where a CoM `height` above the ground goes in the ground's frame so that its vertical line
// meets the ground at `on_ground`: shifted uphill by its height times the slope.
Eigen::Vector2d comOverPoint(const Eigen::Vector2d& on_ground, double height, const GroundPlane& ground) {
  const Eigen::Vector3d gravity = ground.rotation().transpose() * Eigen::Vector3d(0, 0, -1);
  return on_ground + height * gravity.head<2>() / gravity.z();
}

// Places the base so that the whole-body CoM lands on the target; the CoM depends on q,
// which depends on the base, so iterate (the legs weigh ~20 % of the robot: 4 steps suffice).
std::optional<Snapshot> solvePose(SamplingContext& ctx, const PoseTargets& t, const ContactSet& contact, Rejection* why) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = t.attitude;
  base.translation() << t.com_xy, t.height;
  JointVector q;
  BodyPoses poses;
  for (int iter = 0; iter < 4; ++iter) {
    FootPositions feet_in_base = base.inverse() * t.feet_in_world.colwise().homogeneous();
    auto solved = inverseKinematics(ctx.model, feet_in_base);
    if (!solved) {
      if (why) *why = Rejection::Unreachable;
      return std::nullopt;
    }
    q = *solved;
    bodyPoses(ctx.model, q, poses);
    const Eigen::Vector3d com_world = base * centerOfMass(ctx.model, poses);
    base.translation().head<2>() += comOverPoint(t.com_xy, com_world.z(), t.ground) - com_world.head<2>();
  }
  // The final base moved a little after the last IK: solve once more for exact feet.
  FootPositions feet_in_base = base.inverse() * t.feet_in_world.colwise().homogeneous();
  auto solved = inverseKinematics(ctx.model, feet_in_base);
  if (!solved) {
    if (why) *why = Rejection::Unreachable;
    return std::nullopt;
  }
  q = *solved;
  if (!withinJointLimits(ctx.model, q)) {
    if (why) *why = Rejection::JointLimits;
    return std::nullopt;
  }
  bodyPoses(ctx.model, q, poses);
  for (int leg = 0; leg < kLegs; ++leg)
    if ((base * kneePosition(poses, leg)).z() < ctx.config.min_knee_height) {
      if (why) *why = Rejection::KneeTooLow;
      return std::nullopt;
    }
  if (ctx.collisions.inCollision(poses)) {
    if (why) *why = Rejection::SelfCollision;
    return std::nullopt;
  }
  Snapshot s;
  labelSnapshot(ctx.model, ctx.config, q, Eigen::Isometry3d(t.ground.rotation()) * base, contact, s, t.ground);
  if (why) *why = Rejection::None;
  return s;
}

}  // namespace

void labelSnapshot(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                   const Eigen::Isometry3d& base_in_world, const ContactSet& contact, Snapshot& s, const GroundPlane& ground) {
  s.q = q;
  s.contact = contact;
  LegJacobians jacobians;
  forwardKinematics(model, q, s.feet_in_base, &jacobians);
  s.com_in_base = centerOfMass(model, q);
  const Eigen::Matrix3d world_to_base = base_in_world.linear().transpose();
  s.gravity_force_in_base = world_to_base * Eigen::Vector3d(0, 0, -model.total_mass * config.gravity);
  s.lambda_in_base = minimumNormContactForces(s.feet_in_base, contact, s.com_in_base, s.gravity_force_in_base);
  s.tau = staticJointTorques(jacobians, s.lambda_in_base);
  StabilityProblem lp;
  lp.feet_in_base = s.feet_in_base;
  lp.contact = contact;
  lp.com_in_base = s.com_in_base;
  lp.gravity_force_in_base = s.gravity_force_in_base;
  lp.ground_normal_in_base = world_to_base * ground.normal();
  lp.friction_coefficient = config.friction_coefficient;
  lp.jacobians_in_base = jacobians;
  lp.torque_limit_nm = torqueLimits(config);
  s.stable = isStaticallyStable(lp);
  s.base_position_in_world = base_in_world.translation();
  s.base_orientation_in_world = Eigen::Quaterniond(base_in_world.linear()).normalized();
}

const char* rejectionName(Rejection why) {
  switch (why) {
    case Rejection::Unreachable: return "unreachable";
    case Rejection::JointLimits: return "joint limits";
    case Rejection::KneeTooLow: return "knee too low";
    case Rejection::SelfCollision: return "self-collision";
    case Rejection::None: break;
  }
  return "accepted";
}

const char* rejectionConfigHint(Rejection why) {
  switch (why) {
    case Rejection::Unreachable: return "body_height_range, nominal_foot_x and nominal_foot_y (the feet are out of the legs' reach)";
    case Rejection::JointLimits: return "joint_limits and knee_configuration (the IK's angles fall outside them)";
    case Rejection::KneeTooLow: return "min_knee_height and body_height_range";
    case Rejection::SelfCollision: return "nominal_foot_y and self_collision_excluded_pairs";
    case Rejection::None: break;
  }
  return "";
}

std::string samplingFailureMessage(int stance, long draws, const std::array<long, 5>& rejections) {
  static const char* names[kStances] = {"0 (four feet)", "1 (LH up)", "2 (four feet)", "3 (LF up)", "4 (four feet)", "5 (RH up)", "6 (four feet)", "7 (RF up)"};
  std::string line = "stance " + std::string(names[stance]) + ": no valid pose in " + std::to_string(draws) + " draws (";
  int worst = 1;
  for (int r = 1; r < 5; ++r) {
    line += std::string(r > 1 ? ", " : "") + rejectionName(Rejection(r)) + " " + std::to_string(rejections[std::size_t(r)]);
    if (rejections[std::size_t(r)] > rejections[std::size_t(worst)]) worst = r;
  }
  return line + "); look at the robot config's " + rejectionConfigHint(Rejection(worst));
}

std::optional<Snapshot> drawSnapshot(SamplingContext& ctx, int stance, Rng& rng, Rejection* why) {
  const RobotConfig& c = ctx.config;
  PoseTargets t;
  const auto offsets = nominalFootOffsetSteps(stance);
  const int swing = swingLeg(stance);
  const double swing_height = c.swing_heights[rng.index(int(c.swing_heights.size()))];
  const DrawRanges& r = ctx.ranges;
  StepCommand step{r.step_length_min != 0 || r.step_length_max != 0 ? rng.uniform(r.step_length_min, r.step_length_max) : c.step_length};
  if (r.lateral_min != 0 || r.lateral_max != 0) step.lateral_m = rng.uniform(r.lateral_min, r.lateral_max);
  if (r.yaw_min_rad != 0 || r.yaw_max_rad != 0) step.yaw_rad = rng.uniform(r.yaw_min_rad, r.yaw_max_rad);
  if (step.straight()) {
    // The paper's dataset: this loop as it always was, so that the compiler's vectorised, fused
    // multiply-adds (and with them every level dataset's bits) stay.
    for (int leg = 0; leg < kLegs; ++leg) {
      const double sx = isFrontLeg(leg) ? 1.0 : -1.0, sy = isLeftLeg(leg) ? 1.0 : -1.0;
      t.feet_in_world(0, leg) = sx * c.nominal_foot_x + offsets[leg] * step.forward_m + rng.uniform(-c.foot_noise, c.foot_noise);
      t.feet_in_world(1, leg) = sy * c.nominal_foot_y + rng.uniform(-c.foot_noise, c.foot_noise);
      t.feet_in_world(2, leg) = c.foot_radius + (leg == swing ? swing_height : 0.0);
    }
  } else {
    for (int leg = 0; leg < kLegs; ++leg) {
      const double jitter_x = rng.uniform(-c.foot_noise, c.foot_noise), jitter_y = rng.uniform(-c.foot_noise, c.foot_noise);
      t.feet_in_world.col(leg).head<2>() =
          commandedFootPosition(leg, offsets[leg], c.nominal_foot_x, c.nominal_foot_y, step) + Eigen::Vector2d(jitter_x, jitter_y);
      t.feet_in_world(2, leg) = c.foot_radius + (leg == swing ? swing_height : 0.0);
    }
  }
  t.com_xy = Eigen::Vector2d(rng.uniform(-c.com_range_x, c.com_range_x), rng.uniform(-c.com_range_y, c.com_range_y));
  t.height = rng.uniform(c.body_height_range[0], c.body_height_range[1]);
  const double a = c.body_attitude_range;
  const double roll = rng.uniform(-a, a), pitch = rng.uniform(-a, a), yaw = rng.uniform(-a, a);
  t.attitude = rotationFromRollPitchYaw(roll, pitch, yaw);
  if (r.sloped()) {
    t.ground.pitch_rad = rng.uniform(r.pitch_min_rad, r.pitch_max_rad);
    t.ground.roll_rad = rng.uniform(r.roll_min_rad, r.roll_max_rad);
  }
  auto s = solvePose(ctx, t, stanceContacts(stance), why);
  if (s) s->stance = stance;
  return s;
}

namespace {
std::optional<Snapshot> standingSnapshot(SamplingContext& ctx, int stance, const std::array<double, kLegs>& offsets,
                                         const GroundPlane& ground = {}) {
  const RobotConfig& c = ctx.config;
  PoseTargets t;
  for (int leg = 0; leg < kLegs; ++leg) {
    t.feet_in_world.col(leg).head<2>() = commandedFootPosition(leg, offsets[std::size_t(leg)], c.nominal_foot_x, c.nominal_foot_y, {c.step_length});
    t.feet_in_world(2, leg) = c.foot_radius;
  }
  t.height = 0.5 * (c.body_height_range[0] + c.body_height_range[1]);
  t.attitude.setIdentity();
  t.ground = ground;
  t.com_xy.setZero();
  auto s = solvePose(ctx, t, stanceContacts(stance), nullptr);
  if (s) s->stance = stance;
  return s;
}
}  // namespace

std::optional<Snapshot> nominalSnapshot(SamplingContext& ctx) { return standingSnapshot(ctx, 0, {}); }

std::optional<Snapshot> stanceSnapshot(SamplingContext& ctx, int stance, const GroundPlane& ground) {
  if (stance < 0 || stance >= kStances || stance % 2 == 1) throw std::invalid_argument("stanceSnapshot needs a four-feet stance (0, 2, 4, 6)");
  return standingSnapshot(ctx, stance, nominalFootOffsetSteps(stance), ground);
}

}  // namespace lw
