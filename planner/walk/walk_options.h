// The options of a walk plan (walk_planner.h): its length, the optimiser, and the weights and
// parameters of the loss terms (walk_terms.h), with docs/method.md's recommended values as defaults.
#pragma once
#include "ground_plane.h"
#include "stance.h"

namespace lw {

// The largest step per cycle a walk to a goal is planned with when the user gives no duration
// (twice it is refused, and bounds a re-aim); the forward length is the robot config's
// walk_step_limit_forward_m (ANYmal's 0.20 m by default; Go1 0.10 m).
struct StepLimits {
  double forward_m = 0.20, lateral_m = 0.10, yaw_rad = 0.5236;  // 30 degrees
};

struct WalkOptions {
  int windows = 3;
  int ticks_per_window = 400;  // 2 s at 200 Hz: four stance transitions
  double tick_hz = 200.0;
  int iterations = 200;        // per window
  // Windows a gait cycle apart (two: kStances / kTransitionsPerWindow) start in the same stance
  // and ask for the same motion: from the third window on, a window starts from the solution
  // two windows before it, moved over its first transition to begin where the last window ended,
  // and takes warm_iterations iterations with its step scaled by warm_step_fraction
  // (docs/experiments.md, "The warm-started window"). 0 starts every window cold, from copies
  // of the last window's last z, with `iterations`.
  int warm_iterations = 0;
  double warm_step_fraction = 0.5;
  // Decode Z at every knot_ticks-th tick (and the window's last) and interpolate the decoded
  // state and the predictors' logits linearly between (docs/experiments.md, "Decoding at
  // knots"): the networks, most of a gradient evaluation, run on 1 / knot_ticks of the ticks,
  // while the terms still read every tick. 1 decodes every tick (the paper's walk).
  int knot_ticks = 1;
  enum class Optimiser { NormalisedDecaying, PlainGd } optimiser = Optimiser::NormalisedDecaying;
  double step = 2e-2;          // normalised: first step (decays linearly to 0); plain: step size
  // Normalised: heavy-ball momentum on the normalised directions (a steady direction moves up
  // to 1 / (1 - momentum) = 3.3 steps per iteration).
  double momentum = 0.7;
  // Weights of the terms (docs/method.md's recommended set); a weight of 0 switches a term off.
  double velocity_weight = 1e3;      // on per-tick differences of q, rad
  double acceleration_weight = 1e3;  // on per-tick second differences of q, rad
  double stability_weight = 100;     // lambda0
  double stance_weight = 100;        // lambda1 (BCE summed over the 4 bits)
  double ground_weight = 1e4;        // contact feet on one plane
  double slip_weight = 1e4;          // pairwise contact-foot distances held from an anchor tick
  // Where a pair's distance is anchored: at the start of each contact phase (docs/method.md), or
  // where the later of the two feet landed, i.e. touch-down plus contact_ramp_ticks (so drift
  // cannot build up over phases).
  bool slip_from_touchdown = true;
  double clearance_weight = 4e4;     // swing foot at least `clearance` above the contact plane
  double clearance = 0.06;           // m, over the middle half of each swing
  // The footprint of each stance as the dataset defines it (docs/method.md "Stances"): the feet's
  // fore-aft positions relative to their centroid, sx * nominal_foot_x + offset * step_length,
  // ramped from stance to stance like the stance target; on a sideways or turning command
  // (commandedFootPosition) their lateral positions too. It leaves the body free to sway over
  // the feet for stability.
  double footprint_weight = 3e4;
  double sway_weight = 3e4;          // on the base's acceleration over the ground (contact feet, m per tick^2)
  // The centre of mass over the three feet that stand while the fourth swings or shifts its load:
  // its projection onto their plane at least support_margin inside each edge of their triangle,
  // weighted by how far the fourth foot's contact has faded (so a tracker can unload a foot
  // before it lifts and load it after it lands without tipping onto a diagonal).
  double support_weight = 3e4;       // on the squared shortfall, m^2
  double support_margin = 0.03;      // m
  // Joint speeds over speed_limit_rad_s, penalised per tick and joint on the squared excess (rad
  // per tick): the velocity term above keeps every joint slow on average, this one takes the
  // peaks (docs/experiments.md, "The overspeed term": it brings every seed's walk under 12 rad/s).
  double speed_limit_weight = 3e5;   // on the squared excess, rad^2 per tick
  // The paper's 12 rad/s feasibility limit with a margin, for every robot (the Walk issue's
  // target), not the robot's own velocity_limit_paper (Go1's is 20 rad/s).
  double speed_limit_rad_s = 11.0;
  // The step per gait cycle: forward (the robot config's step_length), lateral and turn.
  StepCommand command;
  StepLimits step_limits;
  double nominal_foot_x = 0.36;      // m (assets/robots/<robot>.json)
  double nominal_foot_y = 0.28;      // m (assets/robots/<robot>.json)
  double hold_fraction = 0.4;        // of each transition spent holding the current stance
  // The last transition of the walk finishes its ramp this much early and holds: the last
  // foot touches down inside the plan (otherwise it lands in the next window's hold).
  double end_hold_fraction = 0.2;
  int start_ramp_ticks = 100;        // the offset from the real start to decode(z0) ramps out
  int contact_ramp_ticks = 30;       // contact terms fade in after touch-down and out before lift-off
  int threads = 2;
  // The ground walked on (the walk heads along its x: a positive pitch walks uphill); level by
  // default. The foot terms read heights along its normal, the support term projects along gravity.
  GroundPlane ground;
};

}  // namespace lw
