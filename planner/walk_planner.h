// Walking as one optimisation of a whole latent trajectory (paper III-D, Eqs. 5-9; METHOD.md
// "Locomotion"): Z (ticks x latent) starts as copies of z0 and is moved by gradient steps on a
// sum of terms (joint velocity and acceleration of the decoded q, stability and stance BCE
// against a stance target that holds and then ramps from stance to stance, and optional foot
// terms: ground height, anchored slip, swing clearance, the stance's footprint and the base's
// sway), with normalised, decaying steps and heavy-ball momentum. Windows are planned one
// after another; the world motion comes from a rigid fit of the base to the feet in contact.
// The foot terms hold the decoded gravity direction and the slip anchors fixed within one
// gradient evaluation (a stop-gradient): their gradients flow through the joint angles only.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "robot_config.h"
#include "training.h"
#include "worker_pool.h"

namespace lw {

struct WalkOptions {
  int windows = 3;
  int ticks_per_window = 400;  // 2 s at 200 Hz: four stance transitions
  double tick_hz = 200.0;
  int iterations = 200;        // per window
  enum class Optimiser { NormalisedDecaying, PlainGd } optimiser = Optimiser::NormalisedDecaying;
  double step = 2e-2;          // normalised: first step (decays linearly to 0); plain: step size
  // Normalised: heavy-ball momentum on the normalised directions (a steady direction moves up
  // to 1 / (1 - momentum) = 3.3 steps per iteration).
  double momentum = 0.7;
  // Weights of the terms (METHOD.md's recommended set); a weight of 0 switches a term off.
  double velocity_weight = 1e3;      // on per-tick differences of q, rad
  double acceleration_weight = 1e3;  // on per-tick second differences of q, rad
  double stability_weight = 100;     // lambda0
  double stance_weight = 100;        // lambda1 (BCE summed over the 4 bits)
  double ground_weight = 1e4;        // contact feet on one plane
  double slip_weight = 1e4;          // pairwise contact-foot distances held from an anchor tick
  // Where a pair's distance is anchored: at the start of each contact phase (METHOD.md), or
  // where the later of the two feet landed, i.e. touch-down plus contact_ramp_ticks (so drift
  // cannot build up over phases).
  bool slip_from_touchdown = true;
  double clearance_weight = 4e4;     // swing foot at least `clearance` above the contact plane
  double clearance = 0.06;           // m, over the middle half of each swing
  // The footprint of each stance as the dataset defines it (METHOD.md "Stances"): the feet's
  // fore-aft positions relative to their centroid, sx * nominal_foot_x + offset * step_length,
  // ramped from stance to stance like the stance target. It leaves the body free to sway
  // over the feet for stability.
  double footprint_weight = 3e4;
  double sway_weight = 3e4;          // on the base's acceleration over the ground (contact feet, m per tick^2)
  double step_length = 0.14;         // m per foot per gait cycle (robot_config.json)
  double nominal_foot_x = 0.36;      // m (robot_config.json)
  double hold_fraction = 0.4;        // of each transition spent holding the current stance
  // The last transition of the walk finishes its ramp this much early and holds: the last
  // foot touches down inside the plan (otherwise it lands in the next window's hold).
  double end_hold_fraction = 0.2;
  int start_ramp_ticks = 100;        // the offset from the real start to decode(z0) ramps out
  int contact_ramp_ticks = 30;       // contact terms fade in after touch-down and out before lift-off
  int threads = 2;
};

struct WalkTick {
  FeatureVector x;  // decoded state, SI units
  double p_stable = 0;
  std::array<double, kStanceOutputs> stance_probability{};
  std::array<double, kStanceOutputs> stance_target{};
  int planned_swing_leg = -1;
};

struct WalkPlan {
  std::vector<WalkTick> ticks;  // windows * ticks_per_window
  std::vector<int> iterations_per_window;
  std::vector<double> loss_per_window;
  double seconds = 0;
};

// The start pose: the mean stable training pose of stance 0.
FeatureVector walkStartPose(const Dataset& data);

WalkPlan planWalk(const TrainedModel& model, const RobotModel& robot, const FeatureVector& start, const WalkOptions& options,
                  const std::function<void(int window, int iteration)>& progress = {});

// The stance target of tick t within a window that starts in `first_stance`: hold the
// current stance for hold_fraction of each transition, then ramp linearly to the next (in the
// window's last transition, end_hold_fraction earlier, then hold).
std::array<double, kStanceOutputs> stanceTarget(int first_stance, int tick, int ticks_per_transition, double hold_fraction,
                                                double end_hold_fraction = 0);

// The footprint target of tick t (same hold and ramp): each foot's fore-aft position relative
// to the centroid of the four feet, m.
std::array<double, kLegs> footprintTarget(int first_stance, int tick, int ticks_per_transition, const WalkOptions& options,
                                          double end_hold_fraction = 0);

// What the window loss keeps from one gradient evaluation to the next: the worker threads and
// the networks' buffers, one set per block of ticks.
struct WalkWorkspace {
  explicit WalkWorkspace(int threads)
      : pool(threads), decoder(std::size_t(pool.threads())), stability(std::size_t(pool.threads())), stance(std::size_t(pool.threads())) {}
  WorkerPool pool;
  std::vector<nn::MlpWorkspace<float>> decoder, stability, stance;
};

// The loss of one window and its gradient with respect to Z (latent x ticks). Without a
// workspace, one with options.threads threads is made for the call.
double walkWindowLoss(const TrainedModel& model, const RobotModel& robot, const nn::Matrix<float>& z,
                      const JointVector& q_before_1, const JointVector& q_before_2, int first_stance, const WalkOptions& options,
                      nn::Matrix<float>* grad_z, bool last_window = false, WalkWorkspace* workspace = nullptr);

}  // namespace lw
