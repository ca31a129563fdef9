// Tracking a planned walk on a physics engine as legged robots are tracked (the Physics issue):
//  - a kinematically consistent reference: each standing foot stays where it touched down in
//    the engine, the base follows the plan's rigid fit (smoothed, its height over the plan's own
//    ground, offset to where the engine started, the smoothing's lead there taken back over the
//    first window; the end hold read as held ticks of the last pose, withEndHold),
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
// The plain mode (TrackingMode::JointPd, JointPdTracker) is the earlier tracking of every decoded joint angle by
// PD alone, kept so that the two can be compared. Engine-agnostic: it reads MeasuredState only.
#pragma once
#include <memory>
#include <vector>

#include "physics_engine.h"
#include "tracking_schedule.h"
#include "trajectory_io.h"

namespace lw {

enum class TrackingMode { JointPd, Stance };


// A tracker of a planned walk on an engine: what the simulation loop calls. Both trackers read
// the plan's schedule (tracking_schedule.h) for the records' standing feet and base.
class PlanTracker {
 public:
  virtual ~PlanTracker() = default;
  // Aligns the plan's base to the engine's (at the first tick); the stance tracker also anchors
  // the standing feet where the engine has them.
  virtual void start(const MeasuredState& measured);
  // The joint torques of a physics step at fraction alpha (0..1] of the way from tick k - 1 to
  // tick k (k = 0: holding the first tick, as while settling).
  virtual JointVector torques(int k, double alpha, const MeasuredState& measured) = 0;

  // Whether the plan has `leg` standing at tick k.
  bool planStanding(int k, int leg) const { return schedule_.standing[std::size_t(k)][std::size_t(leg)]; }
  // The plan's base pose at tick k in the engine's world (offset to the engine's start).
  Eigen::Isometry3d planBase(int k) const;

 protected:
  PlanTracker(const RobotModel& model, const Trajectory& plan, const StanceTrackingGains& gains, const GroundPlane& ground);
  const Trajectory& plan_;
  GroundPlane ground_;  // the engine's ground: heights of feet are taken above it
  TrackingSchedule schedule_;  // what the plan says when, computed once
  Eigen::Vector3d base_offset_ = Eigen::Vector3d::Zero();  // plan base -> engine world
};

// PD on every decoded joint angle (TrackingMode::JointPd), optionally with the torques that hold
// each tick's pose still on its plan feet.
class JointPdTracker final : public PlanTracker {
 public:
  JointPdTracker(const RobotModel& model, const RobotConfig& config, const Trajectory& plan, const StanceTrackingGains& gains,
                 const JointPdGains& joint_pd, bool gravity_feedforward, const GroundPlane& ground = {});
  JointVector torques(int k, double alpha, const MeasuredState& measured) override;

 private:
  JointPdGains joint_pd_;
  std::vector<JointVector> gravity_feedforward_per_tick_;  // empty without gravity feed-forward
};

// The stance-aware tracker (TrackingMode::Stance), as the header's first comment describes.
class TrackingController final : public PlanTracker {
 public:
  TrackingController(const RobotModel& model, const RobotConfig& config, const Trajectory& plan,
                     const StanceTrackingGains& gains = StanceTrackingGains{}, const GroundPlane& ground = {});

  void start(const MeasuredState& measured) override;
  JointVector torques(int k, double alpha, const MeasuredState& measured) override;

  // The smoothed plan base that the stance reference follows at tick k (the plan's world, its
  // height over the plan's own ground).
  const Eigen::Isometry3d& smoothedPlanBase(int k) const { return schedule_.smoothed_base[std::size_t(k)]; }
  // The horizontal shift of the base reference at tick k that keeps the centre of mass inside
  // the support triangle while a foot is unloaded (StanceTrackingGains::support_margin_m).
  const Eigen::Vector3d& supportShift(int k) const { return support_shift_[std::size_t(k)]; }
  // Where the stance reference of the last tick computed puts each foot (world): the anchor of
  // a standing foot (above it while a touch-down is lowered), the swing of one in the air, the
  // measured foot of one with no target yet.
  const FootPositions& footTargets() const { return foot_target_; }
  // The base pose the last reference computed asks for (world).
  const Eigen::Isometry3d& baseTarget() const { return base_reference_; }

 private:
  JointVector referenceAt(int k);
  Eigen::Isometry3d baseReference(int k) const;
  // A foot's target in the air at tick k (along the ground): the plan's swing from where it
  // lifted, placed back towards the plan's foot.
  Eigen::Vector3d swingTarget(int k, int leg, const Eigen::Vector3d& plan_foot_world) const;
  // A standing foot's height at tick k, lowered from the last target at touchdown_speed_mps down to ground_height.
  double loweredHeight(int k, int leg, double ground_height) const;
  // feet_offset_ at tick k, from the anchors of the standing feet and the plan's raw base there.
  void followStandingFeet(int k, const Eigen::Isometry3d& plan_base);
  void computeSupportShift();
  JointVector feedforward(const JointVector& q, const MeasuredState& m, const Eigen::Isometry3d& base_ref,
                          const Eigen::Vector3d& v_ref, const Eigen::Vector3d& omega_ref, int k, JointVector& pd);

  const RobotModel& model_;
  const RobotConfig& config_;
  StanceTrackingGains gains_;
  // A world point's height above the ground, and the point moved along the ground's normal to
  // height h (on level ground: its z).
  double heightOf(const Eigen::Vector3d& p) const { return ground_.flat() ? p.z() : ground_.distanceAbove(p); }
  void setHeight(Eigen::Vector3d& p, double h) const {
    if (ground_.flat()) p.z() = h;
    else p += (h - ground_.distanceAbove(p)) * ground_.normal();
  }
  std::vector<Eigen::Vector3d> support_shift_;    // added to the smoothed base's position (horizontal)
  Eigen::Vector3d reference_offset_ = Eigen::Vector3d::Zero();  // smoothed, ground-relative plan base -> engine world
  Eigen::Vector3d feet_offset_ = Eigen::Vector3d::Zero();       // horizontal, StanceTrackingGains::feet_following
  FootPositions anchor_ = FootPositions::Zero();  // world, standing feet
  std::array<bool, kLegs> anchored_{};
  std::array<bool, kLegs> landed_{};  // standing in the plan, and within landing_height_m of the ground since its touch-down
  FootPositions lift_anchor_ = FootPositions::Zero(), plan_lift_foot_ = FootPositions::Zero();  // world, at the last standing tick
  std::array<bool, kLegs> has_lift_anchor_{};
  FootPositions foot_target_ = FootPositions::Zero();  // world, the last reference's
  std::array<bool, kLegs> has_foot_target_{};
  int reference_tick_ = -1;
  JointVector reference_ = JointVector::Zero(), previous_reference_ = JointVector::Zero();
  Eigen::Isometry3d base_reference_ = Eigen::Isometry3d::Identity(), previous_base_reference_ = Eigen::Isometry3d::Identity();
  const MeasuredState* last_measured_ = nullptr;
};

// The tracker `mode` names: a JointPdTracker (with joint_pd and gravity_feedforward) or the
// stance tracker (with gains), on `ground` (the engine's).
std::unique_ptr<PlanTracker> makePlanTracker(const RobotModel& model, const RobotConfig& config, const Trajectory& plan, TrackingMode mode,
                                             const StanceTrackingGains& gains, const JointPdGains& joint_pd, bool gravity_feedforward,
                                             const GroundPlane& ground = {});

// Joint torques that balance contact forces `forces_in_base` (ground on foot) and the legs' own
// weight at joint angles q, with gravity along the base's `base_rotation_in_world`.
JointVector contactFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Matrix3d& base_rotation_in_world, const ContactForces& forces_in_base);

// How far a standing leg's joint PD torques (pd_torque_nm, its three joints) pull its foot's normal
// force down (N, >= 0; 0 at a singular leg): the normal part of -J^-T tau_pd in the world.
double jointPdNormalPull(const Eigen::Matrix3d& leg_jacobian_in_base, const Eigen::Matrix3d& base_rotation_in_world,
                         const Eigen::Vector3d& pd_torque_nm, const GroundPlane& ground = {});

// The share s in [0, 1] of a standing leg's joint PD torques that keeps the ground's force on its
// foot, the distribution's `force_world` plus s times the PD's (-J^-T tau_pd in the world),
// inside the friction cone of coefficient `friction`: 1 where all of it fits, where the
// distribution's force alone is outside the cone (the PD is then left as it is) or the leg is
// singular; else the largest share that fits, by bisection.
double jointPdShareWithinFriction(const Eigen::Matrix3d& leg_jacobian_in_base, const Eigen::Matrix3d& base_rotation_in_world,
                                  const Eigen::Vector3d& pd_torque_nm, const Eigen::Vector3d& force_world, double friction,
                                  const GroundPlane& ground = {});

// Joint torques that hold pose q still with the base at orientation `base_in_world` on the
// feet in `contact`: minimum-norm contact forces (statics.h) plus the legs' own weight.
JointVector gravityFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Quaterniond& base_in_world, const ContactSet& contact);

}  // namespace lw
