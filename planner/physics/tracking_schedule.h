// What the stance tracker reads of a plan, computed once before it runs (the Shape issue: the
// tracker in tested parts): when each plan foot stands, its load share's ramps, each swing's
// progress, the plan's feet and their heights, and the smoothed base the reference follows.
// Reads the plan only. The stance tracker's gains live here too (tracking_controller.h uses them).
#pragma once
#include "ground_plane.h"
#include <Eigen/Geometry>
#include <array>
#include <variant>
#include <vector>

#include "physics_engine.h"
#include "robot_model.h"
#include "settings.h"
#include "trajectory_io.h"

namespace lw {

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
  // lift_search_ticks before the judge's lift at 20 mm). 4 mm, not 2: ANYmal B's arc lifted its
  // left front foot at 2 mm, and the engine's foot, behind the slowly rising plan, touched down
  // again and slid 13.5 mm (docs/experiments.md, "Standing a little longer at both ends").
  double standing_height_m = 0.004;
  int lift_search_ticks = 40;
  // And a plan foot about to touch down stands from where it comes within touchdown_height_m of
  // the others' ground, up to this many ticks before its trajectory contact flag (the decoded
  // foot may hover: seed 2's right hind foot hung 7 mm up for 43 ticks before its flag, the
  // engine's foot, under a base a few millimetres lower, landed 18 ticks early and the swing legs'
  // stiff PD pressed it in until it bounced; 0: at the flag). It is then lowered at
  // touchdown_speed_mps. 15 mm, not 8: Go1's right front foot, turning on the spot, landed 9
  // ticks before a plan foot still 8-10 mm up stood and bounced off at the switch (a contact
  // break); TOWR's long steps at 1.5 s a window broke 2-3 contacts in MuJoCo the same way.
  int touchdown_search_ticks = 60;
  double touchdown_height_m = 0.015;
  // While a foot sheds its load, swings or takes it up, the base reference moves the plan's
  // centre of mass at least this far inside each edge of the other three feet's triangle (0:
  // off). The plan's support term keeps 30 mm from where its schedule fades a contact, but the
  // decoded foot may rise earlier, with the centre of mass on the diagonal.
  double support_margin_m = 0.01;
  // The shift is held this many ticks either side of where it is asked for and then averaged
  // over as many, so that it is in place before the foot sheds its load.
  int support_shift_ticks = 45;
  // The base reference follows the engine's standing feet: it moves by this share of their mean
  // horizontal offset from the plan's feet at the same tick (each weighted by its load share), so
  // that the centre of mass stands in the engine's support triangle where the plan has it in its
  // own (0: off; the plan's world then maps to the engine's by the first tick's offset alone).
  // The plan's standing feet slide (a few mm a stance, up to 43 mm on Go1's arc) and the engine's
  // do not: on Go1's arc the diagonal under the centre of mass stood 17 mm from the plan's towards
  // the third foot, which carried nothing and lost its contact. Following the feet where the
  // plan had them at touch-down instead does not help (7 breaks). The cost: a walk whose plan is
  // carried forward by its sliding feet comes up shorter (docs/experiments.md, "Following the
  // feet"). Off by default; Go1's config sets 0.5 (RobotConfig::tracking.stance_settings).
  double feet_following = 0;
  // Whether a standing foot's least load also makes up for the share of its normal force that
  // the standing leg's joint PD pulls away (measured: 10-15 N on the foot diagonal to a lifting
  // one). Only where pd_in_distribution is off (that counts the whole of the PD's force).
  bool least_load_counts_pd = true;
  // Foot placement: a swing foot lands this share of the way from where its lift-off displacement
  // would put it to where the plan has it (in the engine's world), the correction blended in over
  // the swing. 0: each step keeps its lift-off's error, and the errors add up (50 windows: the
  // feet 34-68 mm to the side of the plan's by the end, the centre of mass out of the triangle).
  double foot_placement_gain = 0.5;
  // A foot the plan sets down while it is still above the ground (up to 6 mm) is lowered onto it
  // at most this fast (m/s), not in one tick, where it bounced off (0: at once).
  double touchdown_speed_mps = 0.2;
  // A foot the plan sets down keeps the swing legs' stiff joint PD until it is within this height
  // of the ground (m), and the standing legs' soft one from then on (0: soft from the plan's
  // touch-down, in the air). Soft in the air, a foot set down 8 mm up drifted 10 mm back and was
  // dragged to its anchor on the ground at the friction limit (docs/experiments.md, "Stiff until
  // it lands": the largest slides of 3 of 5 seeds and of 6 of 8 other walks fell with 2 mm).
  double landing_height_m = 0.002;
  // A landed standing leg's joint PD is scaled down where, added to the distribution's force, it
  // would push its foot outside the friction cone (the config's coefficient), to no less than this
  // share of it (1: never scaled). Scaled to 0, the PD's pull on the base through the feet went
  // with it: up 10 degrees Go1 fell (docs/experiments.md, "The standing PD within the cone"). The
  // least load counts the PD before it is scaled.
  double pd_friction_share_min = 1;
  // Whether the force distribution holds a foot it would push outside its friction cone at the
  // cone's edge and asks the other standing feet for the rest of the wrench (else the excess is
  // clipped and lost).
  bool friction_active_set = true;
  // Whether a landed standing leg's joint PD is counted inside the force distribution: the ground
  // force its torques make (-J^-T tau_pd) is added to its foot's nominal force and its pull on
  // the base to the wrench, and the feed-forward makes up the difference to the distributed force,
  // so that the PD's pull on the base is kept but shared among the feet within their cones (with
  // friction_active_set) instead of passing a lightly loaded foot's. Replaces least_load_counts_pd.
  bool pd_in_distribution = true;
  // The PD's ground force is counted up to this share of the robot's weight (its direction kept;
  // the rest acts on top as before): near a stretched leg a small torque maps to a large force
  // that the other feet were asked to balance, and Go1 fell on its turn on the spot.
  double pd_in_distribution_cap = 0.5;
  // A landed standing foot's least load is at least this many times the config's contact-off
  // force (tracking.contact_off_n) up to the plan's lift, where its load share ramps to 0 (0: off).
  // Without it the foot carried under 1 N on the tick before its lift and read as a lost contact.
  double lift_contact_load = 2;
};

// The settings of StanceTrackingGains, declared once (settings.h): `latentwalk simulate`'s flags,
// Python's simulate(..., base_kp=...) keywords, sim.json's stance_tracking record and
// checkStanceTrackingGains() are made from the table (the Shape issue). The standing legs' joint
// PD (standing_joint) comes from the robot config and is not in it.
using StanceTrackingSetting = Setting<StanceTrackingGains>;
const std::vector<StanceTrackingSetting>& stanceTrackingSettings();

// Throws std::invalid_argument naming the first setting out of its range.
void checkStanceTrackingGains(const StanceTrackingGains& gains);

struct TrackingSchedule {
  // The plan's standing feet per tick: the trajectory's contact flag (the judge's hysteresis lifts
  // a foot only 20 mm up), ended where the foot starts to rise towards that lift, at most
  // lift_search_ticks earlier.
  std::vector<std::array<bool, kLegs>> standing;
  std::vector<std::array<double, kLegs>> plan_height;  // each plan foot over the ground of the others
  std::vector<FootPositions> plan_feet;                 // the plan's feet per tick, base frame
  // 0..1 per standing foot: up from touch-down and down to lift-off over load_ramp_ticks; 0 in the air.
  std::vector<std::array<double, kLegs>> load_share;
  // In (0, 1) from lift-off to touch-down, (t - lift + 1) / (swing ticks + 1); 0 standing.
  std::vector<std::array<double, kLegs>> swing_progress;
  // The plan's base per tick, its position a centred mean over base_smoothing_ticks either side
  // (the first and last poses held beyond the ends), its height over the plan's own ground under
  // the standing feet (smoothed the same way), its attitude a mean over attitude_smoothing_ticks.
  std::vector<Eigen::Isometry3d> smoothed_base;
  // How far the smoothed base leads the plan's own (ground-relative) base at the first tick: its
  // centred mean runs ahead of a plan that sets off. The stance tracker takes it back over the
  // first smoothing window (docs/experiments.md, "Where the reference starts and ends").
  Eigen::Vector3d start_lead = Eigen::Vector3d::Zero();
};

// A plan tick's base pose as the plan has it (its world, not smoothed).
Eigen::Isometry3d planBaseRaw(const Snapshot& s);

// On a slope (`ground`), heights are along the ground's normal and the plan's own ground is its
// plane, not z = 0.
TrackingSchedule trackingSchedule(const RobotModel& model, const Trajectory& plan, const StanceTrackingGains& gains,
                                  const GroundPlane& ground = {});

}  // namespace lw
