// One window of a planned walk as the loss terms see it (walk_terms.h): the decoded joint
// angles, the predictors' logits, the feet and their Jacobians, the contact schedule with its
// ramps and anchors, the gravity direction and the stance targets; and the gradient the terms
// fill in. The window is plain data built once per gradient evaluation; it holds no networks,
// so terms can be tested on hand-made windows.
#pragma once
#include <array>
#include <vector>

#include "latent_model.h"
#include "robot_model.h"
#include "stance.h"
#include "walk_options.h"
#include "worker_pool.h"

namespace lw {

constexpr int kTransitionsPerWindow = 4;

// Where a window sits in the gait: its first stance, its length and whether it is the walk's
// last (whose last transition ends early and holds).
struct WalkSchedule {
  int ticks = 0;
  int first_stance = 0;
  bool last_window = false;
  int ticksPerTransition() const { return ticks / kTransitionsPerWindow > 1 ? ticks / kTransitionsPerWindow : 1; }
};

// What a window is made from: joint angles per tick (and the two ticks before the window, for
// the finite differences), the decoded gravity direction per tick and the predictors' logits.
struct WalkWindowInputs {
  WalkSchedule schedule;
  std::vector<JointVector> q;
  JointVector q_before_1 = JointVector::Zero(), q_before_2 = JointVector::Zero();
  std::vector<Eigen::Vector3d> up;  // unit vector against the decoded gravity, base frame
  std::vector<double> stability_logit;
  std::vector<std::array<double, kStanceOutputs>> stance_logits;
};

struct WalkWindow {
  WalkSchedule schedule;
  int ticks = 0, per_transition = 1;
  double end_hold = 0;  // fraction of the last transition held at the walk's end (0 but in the last window)
  std::vector<JointVector> q;
  JointVector q_before_1, q_before_2;
  std::vector<double> stability_logit;
  std::vector<std::array<double, kStanceOutputs>> stance_logits;
  std::vector<std::array<double, kStanceOutputs>> stance_target;
  // The contact schedule (from the stance targets): the planned swing leg per tick (-1: none),
  // each foot's contact weight (0 in the air, ramping to 1 over contact_ramp_ticks after
  // touch-down and before lift-off), the tick at which each foot last landed (its weight full)
  // or 0, the first tick of the current contact phase and the feet in contact.
  std::vector<int> swing;
  std::vector<std::array<double, kLegs>> contact_weight;
  std::vector<std::array<int, kLegs>> landed;
  std::vector<int> phase_start;
  std::vector<std::vector<int>> contact;
  // Filled only when a term needs the feet (has_feet): forward kinematics of q, base frame.
  bool has_feet = false;
  bool level = true;                    // the walk's ground is level: normal == up
  std::vector<Eigen::Vector3d> up;      // against the decoded gravity, base frame
  std::vector<Eigen::Vector3d> normal;  // the ground's normal, base frame (groundNormalInBase)
  std::vector<FootPositions> feet;
  std::vector<LegJacobians> jacobians;
  std::vector<Eigen::Vector3d> com;                             // whole-body centre of mass, base frame
  std::vector<Eigen::Matrix<double, 3, kJoints>> com_jacobian;  // d com / d q

  // q at tick t, where t = -1 and -2 are the two ticks before the window.
  const JointVector& qAt(int t) const { return t >= 0 ? q[std::size_t(t)] : (t == -1 ? q_before_1 : q_before_2); }
  // The unweighted mean height along the ground's normal of the feet in contact at tick t.
  double meanContactHeight(int t) const;
};

// The gradient a term adds to: with respect to q per tick, to the feet and the centre of mass
// per tick (mapped onto q through their Jacobians by applyFootGradients) and to the predictors'
// logits.
struct WalkGradient {
  explicit WalkGradient(int ticks = 0);
  std::vector<JointVector> q;
  std::vector<std::array<Eigen::Vector3d, kLegs>> feet;
  std::vector<Eigen::Vector3d> com;
  std::vector<double> stability_logit;
  std::vector<std::array<double, kStanceOutputs>> stance_logits;
  // Adds J^T d_feet and J_com^T d_com into q and clears the feet and centre-of-mass parts.
  void applyFootGradients(const WalkWindow& window);
};

// With a pool, the feet's kinematics are shared among its threads (in blocks of ticks: the
// same numbers as on one thread).
WalkWindow makeWalkWindow(const RobotModel& robot, WalkWindowInputs inputs, const WalkOptions& options, bool with_feet,
                          WorkerPool* pool = nullptr);

// The stance target of tick t within a window that starts in `first_stance`: hold the
// current stance for hold_fraction of each transition, then ramp linearly to the next (in the
// window's last transition, end_hold_fraction earlier, then hold).
std::array<double, kStanceOutputs> stanceTarget(int first_stance, int tick, int ticks_per_transition, double hold_fraction,
                                                double end_hold_fraction = 0);

// The footprint target of tick t (same hold and ramp): each foot's position along the ground
// (x forward, y left) relative to the centroid of the four feet under options.command, m.
std::array<Eigen::Vector2d, kLegs> footprintTarget(int first_stance, int tick, int ticks_per_transition, const WalkOptions& options,
                                          double end_hold_fraction = 0);

// The swing leg planned at tick t of a window: the odd stance of the current transition once
// its target weight passes one half; -1 when all four feet stand.
int plannedSwingLeg(const WalkSchedule& schedule, int tick, const WalkOptions& options);

}  // namespace lw
