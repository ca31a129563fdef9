// Judging activation-maximisation episodes by geometry (docs/method.md "Latent-AM and input-AM"):
// success at support-polygon margins and by the full LP, kinematic and dynamic feasibility,
// smoothness, CoM shift and stance-foot drift; Wilson intervals for every proportion.
#pragma once
#include <array>
#include <optional>
#include <vector>

#include "activation_maximisation.h"
#include "robot_config.h"
#include "self_collision.h"
#include "trajectory_io.h"

namespace lw {

inline constexpr std::array<double, 6> kSuccessMargins{0.0, 0.07, 0.13, 0.19, 0.25, 0.31};
inline constexpr std::array<const char*, 6> kSuccessMarginNames{"0", "7", "13", "19", "25", "31"};
// The paper's feasibility threshold (its Table I, ANYmal B), rad/s: results.json's
// dyn_feasible_12, whatever the robot's own limit.
inline constexpr double kPaperVelocityLimit = 12.0;
// A predicted contact foot counts only within this distance of the others' plane (docs/method.md).
inline constexpr double kPredictedContactTolerance = 0.02;

struct WilsonInterval {
  double p = 0, lo = 0, hi = 0;
  int successes = 0, n = 0;
};
WilsonInterval wilsonInterval(int successes, int n, double z = 1.959963984540054);

struct EpisodeOutcome {
  std::array<bool, 6> success_by_margin{};
  bool success_lp = false;
  bool success_predicted_contacts = false;  // margin 0 with the model's own final contact set
  bool within_joint_limits = true, collision_free = true;
  bool kinematically_feasible() const { return within_joint_limits && collision_free; }
  double max_joint_velocity = 0;      // rad/s, forward Euler at the tick rate, including tick 0
  double max_joint_acceleration = 0;  // rad/s^2
  double joint_change = 0;            // |q_final - q0|, rad
  double com_shift = 0;               // CoM relative to the contact feet, along gravity, m
  double stance_foot_drift = 0;       // largest rigid-fit residual of the contact feet, m
  double final_p_stable = 0;
  int hold_tick = -1;
  // First tick from which the CoM stays inside the support polygon of the start's contact
  // feet (margin 0) to the end; -1 when the last state is outside.
  int stable_tick = -1;
};

struct EvaluationContext {
  const RobotModel& model;
  const RobotConfig& config;
  SelfCollisionChecker& collisions;
  double tick_hz = 200.0;
};

// The contact set a stance prediction stands for: the stance whose bits are likeliest.
ContactSet predictedContacts(const std::array<double, kStanceOutputs>& stance_probability);
// Drops a predicted contact foot that is not on the ground: with four predicted feet, the
// highest goes if it is more than kPredictedContactTolerance above the ground of the other three.
ContactSet groundedContacts(const ContactSet& predicted, const FootPositions& feet, const Eigen::Vector3d& gravity);
// Judges one trajectory of commanded states; contact0 is the real contact set at x0.
EpisodeOutcome evaluateTrajectory(EvaluationContext& ctx, const std::vector<FeatureVector>& commanded,
                                  const ContactSet& contact0, const std::optional<ContactSet>& predicted);
// Same, for many trajectories on `threads` threads (one collision checker each).
std::vector<EpisodeOutcome> evaluateTrajectories(const RobotModel& model, const RobotConfig& config,
                                                 const std::vector<const std::vector<FeatureVector>*>& trajectories,
                                                 const std::vector<ContactSet>& contact0,
                                                 const std::vector<std::optional<ContactSet>>& predicted, int threads,
                                                 double tick_hz = 200.0);

// One episode replayed as a trajectory (evaluate --save-trajectories): the start's contact feet
// stay where they stood and the base is fitted to them every tick (p_stable per tick, 0 where
// the method has none).
Trajectory amEpisodeTrajectory(const RobotModel& model, const RobotConfig& config, const Snapshot& start,
                               const std::vector<FeatureVector>& states, const std::vector<double>& p_stable, double tick_hz);

}  // namespace lw
