// The stance-aware tracker of the closed loop (the Closed loop issue): it holds a posture that a
// feedback controller sets at each control tick, on the feet the engine has on the ground. Each
// standing foot stays anchored where it touched down; the base reference is the rigid fit of the
// posture's standing feet onto those anchors; standing legs follow the inverse kinematics of
// their anchors from that base, legs in the air the posture's joint angles; the base pose is held
// by the wrench its PD asks for, distributed over the standing feet near their minimum-norm
// statics (wrench_distribution.h), with the contact forces as feed-forward torques. The plan
// tracker (physics/tracking_controller.h) does the same along a whole plan; this one knows no
// plan, only the posture of the moment.
#pragma once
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
};

// The robot's own joint gains (RobotConfig::tracking) over the defaults.
PostureTrackingGains postureTrackingGainsFor(const RobotConfig& config);

class PostureTracker {
 public:
  PostureTracker(const RobotModel& model, const RobotConfig& config, const PostureTrackingGains& gains);

  // At a control tick: the posture to hold and the feet the engine has on the ground. A foot that
  // has just touched down is anchored where it is (on the ground); one in the air loses its anchor.
  void setTarget(const JointVector& posture, const ContactSet& standing, const MeasuredState& measured);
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
};

}  // namespace lw
