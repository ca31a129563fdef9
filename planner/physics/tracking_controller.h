// Tracking a planned walk on a physics engine as legged robots are tracked (the Physics issue):
//  - a kinematically consistent reference: each standing foot stays where it touched down in
//    the engine, the base follows the plan's rigid fit (smoothed, its height over the plan's own
//    ground, offset to where the engine started),
//    standing legs' joints come from inverse kinematics of the anchored feet seen from that
//    base, swing legs follow the decoded plan, each step placed back towards the plan's foot,
//    and a foot set down above the ground lowered onto it at a bounded speed;
//  - feed-forward torques from contact forces, tau = g(q) - J^T f (f: the plan's own lambda
//    plus a correction), with joint PD on top;
//  - base position and attitude feedback through the standing feet's forces: the wrench that
//    PD on the base pose asks for, distributed over the standing feet by regularised least
//    squares and kept inside the friction cone, each standing foot kept above a least load
//    (which makes up for what its leg's joint PD pulls away), and the base reference shifted to
//    keep the centre of mass inside the support triangle while a foot is unloaded.
// The plain mode (TrackingMode::JointPd) is the earlier tracking of every decoded joint angle by
// PD alone, kept so that the two can be compared. Engine-agnostic: it reads MeasuredState only.
#pragma once
#include <vector>

#include "physics_engine.h"
#include "trajectory_io.h"

namespace lw {

enum class TrackingMode { JointPd, Stance };

struct StanceTrackingGains {
  JointPdGains joint{2000, 20};         // swing legs, on the consistent reference
  JointPdGains standing_joint{300, 8};  // standing legs: soft, the feed-forward forces carry the load
  double base_position_kp = 100;        // 1/s^2: the base's desired acceleration a = kp e + kd e'
  double base_position_kd = 20;         // 1/s
  double base_attitude_kp = 300;        // 1/s^2: alpha = kp e_R + kd e_omega, times the base inertia
  double base_attitude_kd = 30;         // 1/s
  // The plan's base (a rigid fit to the feet in contact) jumps where the fitted set of feet
  // changes; the reference is its centred moving average over this many ticks either side.
  int base_smoothing_ticks = 40;
  // Its attitude: the same average over this many ticks either side.
  int attitude_smoothing_ticks = 15;
  bool attitude_from_gravity = false;  // measured: 0.046 rad off the plan against 0.028 with the rigid fit
  double force_regularisation = 1e-3;  // relative weight of small corrections in the distribution
  // A standing foot's share of the load ramps from 0 after touch-down and down to 0 before
  // lift-off over this many ticks, so that no foot lifts loaded or lands with a jolt.
  int load_ramp_ticks = 30;
  double friction_margin = 0.8;        // use this share of the config's friction coefficient
  // A fully loaded standing foot keeps at least this share of the robot's weight (scaled by its
  // load share): the force distribution holds it there and solves the wrench over the others.
  // ANYmal C: 0.04 is 19.6 N. (10 N clipped after the solve left the wrench short; 0.03 had
  // 4 MuJoCo breaks over 10 windows against 1, and 90 over 50 against 44: docs/experiments.md,
  // "Foot placement".)
  double min_normal_load = 0.04;
  // A plan foot stands while its trajectory contact flag is set, but for the ticks before a lift
  // in which it already rises (above standing_height_m over the others' ground, up to
  // lift_search_ticks before the judge's lift at 20 mm).
  double standing_height_m = 0.002;
  int lift_search_ticks = 40;
  // While a foot sheds its load, swings or takes it up, the base reference moves the plan's
  // centre of mass at least this far inside each edge of the other three feet's triangle (0:
  // off). The plan's support term keeps 30 mm from where its schedule fades a contact, but the
  // decoded foot may rise earlier, with the centre of mass on the diagonal.
  double support_margin_m = 0.01;
  // The shift is held this many ticks either side of where it is asked for and then averaged
  // over as many, so that it is in place before the foot sheds its load.
  int support_shift_ticks = 45;
  // Whether a standing foot's least load also makes up for the share of its normal force that
  // the standing leg's joint PD pulls away (measured: 10-15 N on the foot diagonal to a lifting
  // one).
  bool least_load_counts_pd = true;
  // Foot placement: a swing foot lands this share of the way from where its lift-off displacement
  // would put it to where the plan has it (in the engine's world), the correction blended in over
  // the swing. 0: each step keeps its lift-off's error, and the errors add up (50 windows: the
  // feet 34-68 mm to the side of the plan's by the end, the centre of mass out of the triangle).
  double foot_placement_gain = 0.5;
  // A foot the plan sets down while it is still above the ground (up to 6 mm) is lowered onto it
  // at most this fast (m/s), not in one tick, where it bounced off (0: at once).
  double touchdown_speed_mps = 0.2;
};

class TrackingController {
 public:
  TrackingController(const RobotModel& model, const RobotConfig& config, const Trajectory& plan, TrackingMode mode,
                     const StanceTrackingGains& gains = StanceTrackingGains{}, const JointPdGains& joint_pd = JointPdGains{},
                     bool gravity_feedforward = false);

  // Anchors the standing feet where the engine has them and aligns the plan's base to the
  // engine's (at the first tick).
  void start(const MeasuredState& measured);
  // The joint torques of a physics step at fraction alpha (0..1] of the way from tick k - 1 to
  // tick k (k = 0: holding the first tick, as while settling).
  JointVector torques(int k, double alpha, const MeasuredState& measured);

  // Whether the plan has `leg` standing at tick k.
  bool planStanding(int k, int leg) const { return standing_[std::size_t(k)][std::size_t(leg)]; }
  // The plan's base pose at tick k in the engine's world (offset to the engine's start).
  Eigen::Isometry3d planBase(int k) const;
  // The smoothed plan base that the stance reference follows at tick k (the plan's world, its
  // height over the plan's own ground).
  const Eigen::Isometry3d& smoothedPlanBase(int k) const { return smoothed_base_[std::size_t(k)]; }
  // The horizontal shift of the base reference at tick k that keeps the centre of mass inside
  // the support triangle while a foot is unloaded (StanceTrackingGains::support_margin_m).
  const Eigen::Vector3d& supportShift(int k) const { return support_shift_[std::size_t(k)]; }
  // Where the stance reference of the last tick computed puts each foot (world): the anchor of
  // a standing foot (above it while a touch-down is lowered), the swing of one in the air, the
  // measured foot of one with no target yet. Not updated in JointPd mode.
  const FootPositions& footTargets() const { return foot_target_; }

 private:
  JointVector referenceAt(int k);
  Eigen::Isometry3d baseReference(int k) const;
  void computeSupportShift();
  JointVector feedforward(const JointVector& q, const MeasuredState& m, const Eigen::Isometry3d& base_ref,
                          const Eigen::Vector3d& v_ref, const Eigen::Vector3d& omega_ref, int k, const JointVector& pd);

  const RobotModel& model_;
  const RobotConfig& config_;
  const Trajectory& plan_;
  TrackingMode mode_;
  StanceTrackingGains gains_;
  JointPdGains joint_pd_;
  bool gravity_feedforward_;
  std::vector<std::array<bool, kLegs>> standing_;
  std::vector<std::array<double, kLegs>> plan_height_;  // each plan foot over the ground of the others
  std::vector<FootPositions> plan_feet_;  // the plan's feet per tick, base frame
  std::vector<JointVector> gravity_feedforward_per_tick_;  // JointPd with gravity feed-forward only
  std::vector<Eigen::Isometry3d> smoothed_base_;  // the plan's base pose per tick, smoothed
  std::vector<Eigen::Vector3d> support_shift_;    // added to the smoothed base's position (horizontal)
  std::vector<std::array<double, kLegs>> load_share_;  // 0..1 per standing foot (the ramps), 0 in the air
  std::vector<std::array<double, kLegs>> swing_progress_;  // 0..1 from lift-off to touch-down, 0 standing
  Eigen::Vector3d base_offset_ = Eigen::Vector3d::Zero();       // plan base -> engine world
  Eigen::Vector3d reference_offset_ = Eigen::Vector3d::Zero();  // smoothed, ground-relative plan base -> engine world
  FootPositions anchor_ = FootPositions::Zero();  // world, standing feet
  std::array<bool, kLegs> anchored_{};
  FootPositions lift_anchor_ = FootPositions::Zero(), plan_lift_foot_ = FootPositions::Zero();  // world, at the last standing tick
  std::array<bool, kLegs> has_lift_anchor_{};
  FootPositions foot_target_ = FootPositions::Zero();  // world, the last reference's
  std::array<bool, kLegs> has_foot_target_{};
  int reference_tick_ = -1;
  JointVector reference_ = JointVector::Zero(), previous_reference_ = JointVector::Zero();
  Eigen::Isometry3d base_reference_ = Eigen::Isometry3d::Identity(), previous_base_reference_ = Eigen::Isometry3d::Identity();
  const MeasuredState* last_measured_ = nullptr;
};

// Joint torques that balance contact forces `forces_in_base` (ground on foot) and the legs' own
// weight at joint angles q, with gravity along the base's `base_rotation_in_world`.
JointVector contactFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Matrix3d& base_rotation_in_world, const ContactForces& forces_in_base);

// How far a standing leg's joint PD torques (pd_torque_nm, its three joints) pull its foot's normal
// force down (N, >= 0; 0 at a singular leg): the normal part of -J^-T tau_pd in the world.
double jointPdNormalPull(const Eigen::Matrix3d& leg_jacobian_in_base, const Eigen::Matrix3d& base_rotation_in_world,
                         const Eigen::Vector3d& pd_torque_nm);

// Joint torques that hold pose q still with the base at orientation `base_in_world` on the
// feet in `contact`: minimum-norm contact forces (statics.h) plus the legs' own weight.
JointVector gravityFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Quaterniond& base_in_world, const ContactSet& contact);

}  // namespace lw
