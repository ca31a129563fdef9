// The stance-aware tracker of the closed loop (the Closed loop issue): it holds a posture that a
// feedback controller sets at each control tick, on the feet the engine has on the ground. Each
// standing foot stays anchored where it touched down; the base reference is the rigid fit of the
// posture's standing feet onto those anchors; standing legs follow the inverse kinematics of
// their anchors from that base, legs in the air the posture's joint angles; the base pose is held
// by the wrench its PD asks for, distributed over the standing feet near their minimum-norm
// statics (wrench_distribution.h), with the contact forces as feed-forward torques. The plan
// tracker (physics/tracking_controller.h) does the same along a whole plan; this one knows no
// plan, only the posture of the moment. A controller may also ask it to step (startSwing): the
// foot lifts from its anchor, swings to where the posture puts it and is pressed down until the
// engine feels it, the base carried by the other three.
#pragma once
#include <array>
#include <optional>

#include "physics_engine.h"
#include "robot_config.h"
#include "robot_model.h"
#include "wrench_distribution.h"

namespace lw {

struct PostureTrackingGains {
  JointPdGains swing{2000, 20};     // legs in the air, on the posture's joint angles
  JointPdGains standing{300, 8};    // standing legs: soft, the feed-forward forces carry the load
  BasePdGains base;                 // the plan tracker's base gains
  double min_normal_load = 0.04;    // share of the weight each standing foot keeps (the plan tracker's)
  double friction_margin = 0.8;     // use this share of the config's friction coefficient
  double force_regularisation = 1e-3;
  bool least_load_counts_pd = true;  // the least load makes up for the standing PD's pull
  // A step: first the base reference moves the centre of mass over the three other feet (at
  // least step_com_margin_m inside their triangle) over step_shift_s, with the foot still down;
  // then the foot rises this high over the ground (a sine over the swing) for this long, moving
  // to its landing point on a smoothstep, then is pressed this far below the ground until it
  // touches; a swing that has not touched down this many swing durations after lift-off ends.
  double step_shift_s = 0.1;
  double step_com_margin_m = 0.03;
  double step_duration_s = 0.3;
  double step_height_m = 0.08;
  double touchdown_depth_m = 0.02;
  double step_timeout_swings = 2.5;
};

// The robot's own joint gains (RobotConfig::tracking) over the defaults.
PostureTrackingGains postureTrackingGainsFor(const RobotConfig& config);

class PostureTracker {
 public:
  PostureTracker(const RobotModel& model, const RobotConfig& config, const PostureTrackingGains& gains);

  // At a control tick: the posture to hold and the feet the engine has on the ground. A foot that
  // has just touched down is anchored where it is (on the ground); one in the air loses its anchor.
  // A leg in a swing stands again once it touches down in its second half. time_s is the trial's
  // clock (only swings use it).
  void setTarget(const JointVector& posture, const ContactSet& standing, const MeasuredState& measured, double time_s = 0);
  // Lifts a standing leg at time_s into a swing that lands where the posture puts the foot
  // (placed by the base reference, followed until three quarters of the swing), or, when
  // `landing_in_world` is given, there. Refused (false) while another leg swings, when the leg is
  // not standing or fewer than four feet stand.
  bool startSwing(int leg, double time_s, const std::optional<Eigen::Vector3d>& landing_in_world = std::nullopt);
  bool swinging(int leg) const { return swing_[std::size_t(leg)].active; }
  bool anySwinging() const;
  // Each physics step: the joint torques (PD on the reference plus the contact feed-forward).
  JointVector torques(const MeasuredState& measured) const;

  const Eigen::Isometry3d& baseReference() const { return base_reference_; }
  const JointVector& jointReference() const { return joint_reference_; }
  const ContactSet& standing() const { return standing_; }

 private:
  const RobotModel& model_;
  const RobotConfig& config_;
  PostureTrackingGains gains_;
  bool started_ = false;
  ContactSet standing_{};
  FootPositions anchor_ = FootPositions::Zero();  // world
  Eigen::Isometry3d base_reference_ = Eigen::Isometry3d::Identity();
  JointVector joint_reference_ = JointVector::Zero();
  struct Swing {
    bool active = false, fixed_landing = false;
    double start_s = 0, lift_s = 0;  // the shift's start, the lift-off
    Eigen::Vector3d lift_off = Eigen::Vector3d::Zero(), landing = Eigen::Vector3d::Zero();  // world
  };
  std::array<Swing, kLegs> swing_{};
  // When the standing set changes the base reference's jump (the fit on other feet, the shift
  // given up) is blended out over step_shift_s.
  Eigen::Vector3d blend_offset_ = Eigen::Vector3d::Zero();
  double blend_start_s_ = 0;
  // Ends the swings that touched down or timed out (`ended`); returns the standing set with
  // swinging legs out.
  ContactSet updateSwings(const ContactSet& standing, double time_s, bool& ended);
  // While a foot swings (and before, as it sheds its load) the base reference carries the centre
  // of mass over the other feet.
  void shiftBaseOverSupport(int swing_leg, const JointVector& posture, const ContactSet& standing, double time_s);
  // The swing foot's reference point in the world at time_s.
  Eigen::Vector3d swingPoint(const Swing& swing, double time_s) const;
};

}  // namespace lw
