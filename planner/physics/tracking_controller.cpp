#include "tracking_controller.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "stance.h"
#include "statics.h"
#include "support_polygon.h"
#include "wrench_distribution.h"

namespace lw {
namespace {
// The least horizontal shift d that puts com + d at least `margin` inside every half-plane
// (inward normal n, a point a on its edge): cyclic projections, which settle in a few passes for
// the one or two triangles of a walk's transition (and stop where they cannot all hold).
Eigen::Vector2d shiftInside(const Eigen::Vector2d& com, const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& half_planes,
                            double margin) {
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  for (int pass = 0; pass < 20; ++pass) {
    bool moved = false;
    for (const auto& [normal, point] : half_planes) {
      const double short_by = margin - normal.dot(com + d - point);
      if (short_by > 1e-9) d += short_by * normal, moved = true;
    }
    if (!moved) break;
  }
  return d;
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double alpha) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(a.linear()).slerp(alpha, Eigen::Quaterniond(b.linear())).toRotationMatrix();
  t.translation() = (1 - alpha) * a.translation() + alpha * b.translation();
  return t;
}
}  // namespace

namespace {
// The kinematics of one pose that the feed-forward needs, computed once.
struct PoseKinematics {
  BodyPoses poses;
  FootPositions feet;
  LegJacobians jacobians;
  PoseKinematics(const RobotModel& model, const JointVector& q) {
    bodyPoses(model, q, poses);
    forwardKinematics(model, q, feet, &jacobians);
  }
};

JointVector contactFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const PoseKinematics& k,
                                      const Eigen::Matrix3d& base_rotation_in_world, const ContactForces& forces_in_base) {
  const Eigen::Vector3d gravity_in_base = base_rotation_in_world.transpose() * Eigen::Vector3d(0, 0, -config.gravity);
  JointVector tau = staticJointTorques(k.jacobians, forces_in_base);
  // The legs' own weight: tau_j -= sum over the bodies j moves of m_b g . (axis_j x (c_b - o_j)),
  // which is M g . (d CoM / d q_j).
  tau -= model.total_mass * centerOfMassJacobian(model, k.poses).transpose() * gravity_in_base;
  return tau;
}
}  // namespace

JointVector contactFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Matrix3d& base_rotation_in_world, const ContactForces& forces_in_base) {
  return contactFeedforwardTorques(model, config, PoseKinematics(model, q), base_rotation_in_world, forces_in_base);
}

namespace {
// The ground's force on a standing foot that its leg's joint torques `pd_torque_nm` make, world
// frame (-J^-T tau), or nothing at a singular leg.
std::optional<Eigen::Vector3d> jointPdGroundForce(const Eigen::Matrix3d& leg_jacobian_in_base, const Eigen::Matrix3d& base_rotation_in_world,
                                                  const Eigen::Vector3d& pd_torque_nm) {
  const Eigen::Matrix3d jt = leg_jacobian_in_base.transpose();
  if (!(std::abs(jt.determinant()) > 1e-6)) return std::nullopt;
  return Eigen::Vector3d(base_rotation_in_world * Eigen::Vector3d(-jt.partialPivLu().solve(pd_torque_nm)));
}
}  // namespace

double jointPdNormalPull(const Eigen::Matrix3d& leg_jacobian_in_base, const Eigen::Matrix3d& base_rotation_in_world,
                         const Eigen::Vector3d& pd_torque_nm, const GroundPlane& ground) {
  const std::optional<Eigen::Vector3d> f_world = jointPdGroundForce(leg_jacobian_in_base, base_rotation_in_world, pd_torque_nm);
  return f_world ? std::max(0.0, -(ground.flat() ? f_world->z() : ground.normal().dot(*f_world))) : 0.0;
}

double jointPdShareWithinFriction(const Eigen::Matrix3d& leg_jacobian_in_base, const Eigen::Matrix3d& base_rotation_in_world,
                                  const Eigen::Vector3d& pd_torque_nm, const Eigen::Vector3d& force_world, double friction,
                                  const GroundPlane& ground) {
  const std::optional<Eigen::Vector3d> pd_force = jointPdGroundForce(leg_jacobian_in_base, base_rotation_in_world, pd_torque_nm);
  if (!pd_force) return 1;
  const Eigen::Vector3d f_pd = *pd_force, n = ground.flat() ? Eigen::Vector3d::UnitZ() : ground.normal();
  const auto fits = [&](double s) {
    const Eigen::Vector3d f = force_world + s * f_pd;
    const double normal = n.dot(f);
    return normal > 0 && (f - normal * n).norm() <= friction * normal;
  };
  if (fits(1)) return 1;
  if (!fits(0)) return 1;  // the distribution's force alone slides: the PD is left as it is
  double lo = 0, hi = 1;
  for (int i = 0; i < 20; ++i) (fits(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

JointVector gravityFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Quaterniond& base_in_world, const ContactSet& contact) {
  BodyPoses poses;
  bodyPoses(model, q, poses);
  FootPositions feet;
  forwardKinematics(model, q, feet);
  const Eigen::Matrix3d rotation = base_in_world.normalized().toRotationMatrix();
  const Eigen::Vector3d gravity_in_base = rotation.transpose() * Eigen::Vector3d(0, 0, -config.gravity);
  const ContactForces forces = minimumNormContactForces(feet, contact, centerOfMass(model, poses), model.total_mass * gravity_in_base);
  return contactFeedforwardTorques(model, config, q, rotation, forces);
}

PlanTracker::PlanTracker(const RobotModel& model, const Trajectory& plan, const StanceTrackingGains& gains, const GroundPlane& ground)
    : plan_(plan), ground_(ground) {
  if (plan.ticks.empty()) throw std::invalid_argument("the trajectory has no ticks");
  checkStanceTrackingGains(gains);
  schedule_ = trackingSchedule(model, plan, gains, ground);
}

void PlanTracker::start(const MeasuredState& m) {
  base_offset_ = m.base_in_world.translation() - plan_.ticks.front().state.base_position_in_world;
}

Eigen::Isometry3d PlanTracker::planBase(int k) const {
  Eigen::Isometry3d t = planBaseRaw(plan_.ticks[std::size_t(k)].state);
  t.translation() += base_offset_;
  return t;
}

JointPdTracker::JointPdTracker(const RobotModel& model, const RobotConfig& config, const Trajectory& plan, const StanceTrackingGains& gains,
                               const JointPdGains& joint_pd, bool gravity_feedforward, const GroundPlane& ground)
    : PlanTracker(model, plan, gains, ground), joint_pd_(joint_pd) {
  if (gravity_feedforward)
    for (const TrajectoryTick& tick : plan.ticks)
      gravity_feedforward_per_tick_.push_back(
          gravityFeedforwardTorques(model, config, tick.state.q, tick.state.base_orientation_in_world, tick.state.contact));
}

JointVector JointPdTracker::torques(int k, double alpha, const MeasuredState& m) {
  const auto& ticks = plan_.ticks;
  const int from = std::max(0, k - 1);
  const double span = k > 0 ? ticks[std::size_t(k)].time - ticks[std::size_t(from)].time : 1.0;
  const Snapshot& a = ticks[std::size_t(from)].state;
  const Snapshot& b = ticks[std::size_t(k)].state;
  const JointVector q_target = a.q + alpha * (b.q - a.q), qd_target = k > 0 ? JointVector((b.q - a.q) / span) : JointVector::Zero();
  JointVector ff = JointVector::Zero();
  if (!gravity_feedforward_per_tick_.empty()) {
    const JointVector& ff_a = gravity_feedforward_per_tick_[std::size_t(from)];
    ff = ff_a + alpha * (gravity_feedforward_per_tick_[std::size_t(k)] - ff_a);
  }
  return joint_pd_.kp_nm_per_rad * (q_target - m.q) + joint_pd_.kd_nm_s_per_rad * (qd_target - m.qd) + ff;
}

std::unique_ptr<PlanTracker> makePlanTracker(const RobotModel& model, const RobotConfig& config, const Trajectory& plan, TrackingMode mode,
                                             const StanceTrackingGains& gains, const JointPdGains& joint_pd, bool gravity_feedforward,
                                             const GroundPlane& ground) {
  if (mode == TrackingMode::JointPd) return std::make_unique<JointPdTracker>(model, config, plan, gains, joint_pd, gravity_feedforward, ground);
  return std::make_unique<TrackingController>(model, config, plan, gains, ground);
}

TrackingController::TrackingController(const RobotModel& model, const RobotConfig& config, const Trajectory& plan,
                                       const StanceTrackingGains& gains, const GroundPlane& ground)
    : PlanTracker(model, plan, gains, ground), model_(model), config_(config), gains_(gains) {
  computeSupportShift();
}

void TrackingController::computeSupportShift() {
  const int n = int(plan_.ticks.size());
  support_shift_.assign(std::size_t(n), Eigen::Vector3d::Zero());
  const int hold = gains_.support_shift_ticks;
  if (!(gains_.support_margin_m > 0)) return;
  // Asked for per tick: the plan's centre of mass under the smoothed base (which the reference
  // follows), against the triangles of the plan's feet in its own world.
  std::vector<Eigen::Vector2d> asked(std::size_t(n), Eigen::Vector2d::Zero());
  for (int k = 0; k < n; ++k) {
    const Snapshot& s = plan_.ticks[std::size_t(k)].state;
    const Eigen::Vector2d com = (schedule_.smoothed_base[std::size_t(k)] * centerOfMass(model_, s.q)).head<2>();
    const Eigen::Isometry3d base = planBaseRaw(s);
    std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> half_planes;
    for (int unloaded = 0; unloaded < kLegs; ++unloaded) {
      if (schedule_.load_share[std::size_t(k)][std::size_t(unloaded)] >= 1.0) continue;
      Polygon2d corners;
      for (int leg = 0; leg < kLegs; ++leg)
        if (leg != unloaded && schedule_.standing[std::size_t(k)][std::size_t(leg)])
          corners.push_back((base * Eigen::Vector3d(schedule_.plan_feet[std::size_t(k)].col(leg))).head<2>());
      if (corners.size() != 3) continue;
      const Polygon2d triangle = convexHull(corners);  // counter-clockwise: the inside is left of each edge
      if (triangle.size() != 3) continue;
      for (std::size_t e = 0; e < 3; ++e) {
        const Eigen::Vector2d& a = triangle[e];
        const Eigen::Vector2d edge = triangle[(e + 1) % 3] - a;
        if (edge.norm() < 1e-6) continue;
        half_planes.emplace_back(Eigen::Vector2d(-edge.y(), edge.x()).normalized(), a);
      }
    }
    if (!half_planes.empty()) asked[std::size_t(k)] = shiftInside(com, half_planes, gains_.support_margin_m);
  }
  // Held: the largest shift asked for within `hold` ticks; then a centred average as long.
  std::vector<Eigen::Vector2d> held(std::size_t(n), Eigen::Vector2d::Zero());
  for (int k = 0; k < n; ++k)
    for (int t = std::max(0, k - hold); t <= std::min(n - 1, k + hold); ++t)
      if (asked[std::size_t(t)].squaredNorm() > held[std::size_t(k)].squaredNorm()) held[std::size_t(k)] = asked[std::size_t(t)];
  for (int k = 0; k < n; ++k) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int t = k - hold; t <= k + hold; ++t) sum += held[std::size_t(std::clamp(t, 0, n - 1))];
    support_shift_[std::size_t(k)].head<2>() = sum / (2 * hold + 1);
  }
}

void TrackingController::start(const MeasuredState& m) {
  PlanTracker::start(m);
  reference_offset_ = m.base_in_world.translation() - schedule_.smoothed_base.front().translation();
  feet_offset_.setZero();
  for (int leg = 0; leg < kLegs; ++leg)
    anchored_[std::size_t(leg)] = has_lift_anchor_[std::size_t(leg)] = has_foot_target_[std::size_t(leg)] = landed_[std::size_t(leg)] = false;
  last_measured_ = &m;
  reference_tick_ = -1;
  reference_ = previous_reference_ = referenceAt(0);
  previous_base_reference_ = base_reference_;
  reference_tick_ = 0;
}

JointVector TrackingController::referenceAt(int k) {
  const Snapshot& s = plan_.ticks[std::size_t(k)].state;
  JointVector q = s.q;
  const Eigen::Isometry3d plan_base = planBaseRaw(s);
  const FootPositions& plan_feet = schedule_.plan_feet[std::size_t(k)];
  std::array<Eigen::Vector3d, kLegs> target{};
  std::array<bool, kLegs> has_target{};
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d plan_foot_world = plan_base * Eigen::Vector3d(plan_feet.col(leg));
    if (planStanding(k, leg)) {
      if (!anchored_[std::size_t(leg)]) {
        // Touched down in the plan: the foot stays where the engine has it, on the ground.
        Eigen::Vector3d at = last_measured_->feet_in_world.col(leg);
        setHeight(at, std::min(heightOf(at), model_.foot_radius));
        anchor_.col(leg) = at;
        anchored_[std::size_t(leg)] = true;
      }
      target[std::size_t(leg)] = anchor_.col(leg);
      setHeight(target[std::size_t(leg)], loweredHeight(k, leg, heightOf(anchor_.col(leg))));
      lift_anchor_.col(leg) = anchor_.col(leg);
      plan_lift_foot_.col(leg) = plan_foot_world;
      has_lift_anchor_[std::size_t(leg)] = has_target[std::size_t(leg)] = true;
    } else {
      anchored_[std::size_t(leg)] = false;
      if (!has_lift_anchor_[std::size_t(leg)]) continue;
      target[std::size_t(leg)] = swingTarget(k, leg, plan_foot_world);
      // Up, the plan's height over the ground of its other feet (a long plan's own world drifts
      // up or down, the engine's ground is flat).
      setHeight(target[std::size_t(leg)], model_.foot_radius + std::max(0.0, schedule_.plan_height[std::size_t(k)][std::size_t(leg)]));
      has_target[std::size_t(leg)] = true;
    }
  }
  for (int leg = 0; leg < kLegs; ++leg)
    foot_target_.col(leg) = has_target[std::size_t(leg)] ? target[std::size_t(leg)] : Eigen::Vector3d(last_measured_->feet_in_world.col(leg));
  has_foot_target_ = has_target;
  followStandingFeet(k, plan_base);
  base_reference_ = baseReference(k);
  const Eigen::Isometry3d base_inverse = base_reference_.inverse();
  for (int leg = 0; leg < kLegs; ++leg)
    if (has_target[std::size_t(leg)])
      if (const auto ik = inverseKinematicsLeg(model_, leg, base_inverse * target[std::size_t(leg)])) q.segment<3>(kJointsPerLeg * leg) = *ik;
  return q;
}

Eigen::Vector3d TrackingController::swingTarget(int k, int leg, const Eigen::Vector3d& plan_foot_world) const {
  // The plan's swing as a displacement from where the foot lifted, so the reference is
  // continuous at lift-off and the step has the plan's length.
  Eigen::Vector3d target = lift_anchor_.col(leg) + (plan_foot_world - plan_lift_foot_.col(leg));
  if (gains_.foot_placement_gain > 0) {
    // Blended in over the swing (smoothstep): the lift-off's error, horizontal only.
    const double p = schedule_.swing_progress[std::size_t(k)][std::size_t(leg)], blend = p * p * (3 - 2 * p);
    // The plan's raw base and feet map to the engine's world by base_offset_ (the base
    // reference, a smoothed base, by reference_offset_ and the start lead it takes back).
    const Eigen::Vector3d error = plan_lift_foot_.col(leg) + base_offset_ - lift_anchor_.col(leg);
    target.head<2>() += gains_.foot_placement_gain * blend * error.head<2>();
  }
  return target;
}

double TrackingController::loweredHeight(int k, int leg, double ground_height) const {
  // Lowered from the last tick's target, if it had one (a foot in the air since the first tick
  // has none, and goes to the ground at once).
  if (!(gains_.touchdown_speed_mps > 0) || k == 0 || !has_foot_target_[std::size_t(leg)]) return ground_height;
  const double dt = std::max(0.0, plan_.ticks[std::size_t(k)].time - plan_.ticks[std::size_t(k - 1)].time);
  return std::max(ground_height, heightOf(foot_target_.col(leg)) - gains_.touchdown_speed_mps * dt);
}

void TrackingController::followStandingFeet(int k, const Eigen::Isometry3d& plan_base) {
  if (!(gains_.feet_following > 0)) return;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  double weight = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!planStanding(k, leg) || !anchored_[std::size_t(leg)]) continue;
    const double w = schedule_.load_share[std::size_t(k)][std::size_t(leg)];
    const Eigen::Vector3d plan_foot = plan_base * Eigen::Vector3d(schedule_.plan_feet[std::size_t(k)].col(leg)) + base_offset_;
    offset += w * (anchor_.col(leg) - plan_foot).head<2>();
    weight += w;
  }
  // With no loaded foot (all in the air, or all just landed) the last offset holds.
  if (weight > 1e-6) feet_offset_.head<2>() = gains_.feet_following * offset / weight;
}

Eigen::Isometry3d TrackingController::baseReference(int k) const {
  const Snapshot& s = plan_.ticks[std::size_t(k)].state;
  // Attitude: roll and pitch from the plan's decoded gravity direction (smooth, unlike the
  // rigid fit's), heading from the smoothed rigid fit.
  const Eigen::Vector3d up_in_base =
      s.gravity_force_in_base.squaredNorm() > 0 ? Eigen::Vector3d(-s.gravity_force_in_base.normalized()) : Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d tilt = Eigen::Quaterniond::FromTwoVectors(up_in_base, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d& heading_source = schedule_.smoothed_base[std::size_t(k)].linear();
  const double yaw = std::atan2(heading_source(1, 0), heading_source(0, 0)) - std::atan2(tilt(1, 0), tilt(0, 0));
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * tilt;
  // The smoothing's lead at the first tick, taken back over the first window (else the whole walk is short by it).
  const double lead_taken = std::min(1.0, double(k) / double(2 * gains_.base_smoothing_ticks + 1));
  base.translation() = schedule_.smoothed_base[std::size_t(k)].translation() + support_shift_[std::size_t(k)] + reference_offset_ +
                       lead_taken * schedule_.start_lead + feet_offset_;
  if (!gains_.attitude_from_gravity) base.linear() = schedule_.smoothed_base[std::size_t(k)].linear();
  return base;
}

JointVector TrackingController::feedforward(const JointVector& q, const MeasuredState& m, const Eigen::Isometry3d& base_ref,
                                            const Eigen::Vector3d& v_ref, const Eigen::Vector3d& omega_ref, int k,
                                            JointVector& pd) {
  const Snapshot& s = plan_.ticks[std::size_t(k)].state;
  const Eigen::Matrix3d& rotation = m.base_in_world.linear();
  std::vector<int> standing;
  for (int leg = 0; leg < kLegs; ++leg)
    if (planStanding(k, leg)) standing.push_back(leg);
  const PoseKinematics kinematics(model_, q);
  if (standing.empty()) return contactFeedforwardTorques(model_, config_, kinematics, rotation, ContactForces::Zero());

  // The wrench PD on the base pose asks for, about the CoM, world frame.
  const Eigen::Vector3d com = m.base_in_world * centerOfMass(model_, kinematics.poses);
  const BasePdGains base_gains{gains_.base_position_kp, gains_.base_position_kd, gains_.base_attitude_kp, gains_.base_attitude_kd};
  const Wrench wrench = basePoseWrench(model_, config_, base_gains, m.base_in_world, m.base_velocity_in_world,
                                       m.base_angular_velocity_in_world, base_ref, v_ref, omega_ref);

  // Distributed over the standing feet near the plan's own forces, each weighted by its load
  // share w: f0 = w f_plan, so a foot about to lift (w -> 0) is unloaded before it goes. A fully
  // loaded standing foot keeps the least load (plus what its leg's joint PD pulls away), scaled
  // by its share: a foot whose share the centre of mass barely calls for lost contact without.
  const FootPositions& feet = kinematics.feet;
  const Eigen::Matrix3d plan_rotation = base_ref.linear();
  const double min_normal_n = gains_.min_normal_load * model_.total_mass * config_.gravity;
  std::vector<WrenchFoot> wrench_feet;
  std::vector<Eigen::Vector3d> pd_force(standing.size(), Eigen::Vector3d::Zero());  // world, pd_in_distribution
  Wrench asked = wrench;
  for (std::size_t i = 0; i < standing.size(); ++i) {
    const int leg = standing[i];
    WrenchFoot foot;
    foot.lever_m = m.base_in_world * Eigen::Vector3d(feet.col(leg)) - com;
    foot.weight = std::max(1e-3, schedule_.load_share[std::size_t(k)][std::size_t(leg)]);
    foot.nominal_n = foot.weight * (plan_rotation * s.lambda_in_base.col(leg));
    double pd_pull = 0;  // how far the standing leg's joint PD pulls its foot's normal force down
    const bool landed = landed_[std::size_t(leg)];  // a foot still in the air has the swing PD
    const Eigen::Vector3d leg_pd = pd.segment<3>(kJointsPerLeg * leg);
    if (gains_.pd_in_distribution && landed) {
      // The PD's force joins the foot's nominal force and its pull the wrench: the solve then
      // shares the total among the feet (least load and cone on the total).
      if (const auto f_pd = jointPdGroundForce(kinematics.jacobians[std::size_t(leg)], rotation, leg_pd)) {
        // Counted up to a cap: near a stretched leg a small torque maps to a large force, which the
        // other feet would be asked to balance (Go1 fell on its turn without it).
        const double limit = gains_.pd_in_distribution_cap * model_.total_mass * config_.gravity;
        const Eigen::Vector3d counted = f_pd->norm() > limit ? Eigen::Vector3d(*f_pd * (limit / f_pd->norm())) : *f_pd;
        pd_force[i] = counted;
        foot.nominal_n += counted;
        asked.head<3>() += counted;
        asked.tail<3>() += foot.lever_m.cross(counted);
      }
    } else if (gains_.least_load_counts_pd && landed) {
      pd_pull = jointPdNormalPull(kinematics.jacobians[std::size_t(leg)], rotation, leg_pd, ground_);
    }
    foot.least_normal_n = (min_normal_n + pd_pull) * schedule_.load_share[std::size_t(k)][std::size_t(leg)];
    // A landed foot keeps a contact's worth of load until the plan lifts it: its load ramps to 0,
    // and a foot unloaded a tick before its lift reads as a lost contact.
    if (landed) foot.least_normal_n = std::max(foot.least_normal_n, gains_.lift_contact_load * config_.tracking.contact_off_n);
    wrench_feet.push_back(foot);
  }
  const std::vector<Eigen::Vector3d> forces = distributeWrench(
      asked, wrench_feet,
      {gains_.force_regularisation, gains_.friction_margin * config_.friction_coefficient, ground_, gains_.friction_active_set});
  ContactForces forces_in_base = ContactForces::Zero();
  for (std::size_t i = 0; i < standing.size(); ++i) {
    const int leg = standing[i];
    // The feed-forward's share: what the leg's PD does not already make (with pd_friction_share,
    // the PD is scaled against it, not against the total that already holds the PD's force).
    const Eigen::Vector3d feedforward_force = forces[i] - pd_force[i];
    forces_in_base.col(leg) = rotation.transpose() * feedforward_force;
    if (gains_.pd_friction_share_min < 1 && landed_[std::size_t(leg)])
      pd.segment<3>(kJointsPerLeg * leg) *=
          std::max(gains_.pd_friction_share_min, jointPdShareWithinFriction(kinematics.jacobians[std::size_t(leg)], rotation,
                                                                            pd.segment<3>(kJointsPerLeg * leg), feedforward_force,
                                                                            config_.friction_coefficient, ground_));
  }
  return contactFeedforwardTorques(model_, config_, kinematics, rotation, forces_in_base);
}

JointVector TrackingController::torques(int k, double alpha, const MeasuredState& m) {
  const auto& ticks = plan_.ticks;
  const int from = std::max(0, k - 1);
  const double span = k > 0 ? ticks[std::size_t(k)].time - ticks[std::size_t(from)].time : 1.0;
  last_measured_ = &m;
  if (k != reference_tick_) {
    previous_reference_ = reference_;
    previous_base_reference_ = base_reference_;
    reference_ = referenceAt(k);
    reference_tick_ = k;
  }
  const JointVector q_target = previous_reference_ + alpha * (reference_ - previous_reference_);
  const JointVector qd_target = k > 0 ? JointVector((reference_ - previous_reference_) / span) : JointVector::Zero();
  const Eigen::Isometry3d& base_a = previous_base_reference_;
  const Eigen::Isometry3d& base_b = base_reference_;
  const Eigen::Isometry3d base_ref = interpolate(base_a, base_b, alpha);
  const Eigen::Vector3d v_ref = k > 0 ? Eigen::Vector3d((base_b.translation() - base_a.translation()) / span) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d omega_ref = k > 0 ? Eigen::Vector3d(rotationError(base_b.linear(), base_a.linear()) / span) : Eigen::Vector3d::Zero();
  JointVector pd;
  for (int leg = 0; leg < kLegs; ++leg) {
    bool& landed = landed_[std::size_t(leg)];
    landed = planStanding(k, leg) &&
             (landed || gains_.landing_height_m <= 0 || heightOf(m.feet_in_world.col(leg)) <= model_.foot_radius + gains_.landing_height_m);
    const JointPdGains& g = landed ? gains_.standing_joint : gains_.joint;
    const auto j = Eigen::seqN(kJointsPerLeg * leg, kJointsPerLeg);
    pd(j) = g.kp_nm_per_rad * (q_target(j) - m.q(j)) + g.kd_nm_s_per_rad * (qd_target(j) - m.qd(j));
  }
  const JointVector ff = feedforward(m.q, m, base_ref, v_ref, omega_ref, k, pd);  // may scale pd
  return ff + pd;
}

}  // namespace lw
