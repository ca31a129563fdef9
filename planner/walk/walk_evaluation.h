// Judging a planned walk by its decoded geometry, never by the predicted stance (docs/method.md):
// contact by hysteresis (a foot lifts above 20 mm over the ground of the others, touches down
// below 5 mm), the stance sequence that follows from it, the world motion from a rigid fit of
// the base to the feet in contact (weighed by how firmly each stands), LP stability per tick, joint speeds, slip and travel.
#pragma once
#include <vector>

#include "robot_config.h"
#include "snapshot.h"
#include "trajectory_io.h"
#include "walk_planner.h"

namespace lw {

struct ContactHysteresis {
  double lift_height = 0.020;       // m above the plane of the other feet
  double touchdown_height = 0.005;  // m
  // The base's rigid fit weighs each foot in contact by how firmly it stands: the weight ramps
  // from 0 to 1 over fit_ramp_ticks after touch-down and back to 0 before lift-off, and falls
  // linearly to 0 as the foot rises to lift_height. (With every foot in contact weighed fully,
  // the fitted base jumped by up to 0.028 rad in one tick where the set of feet changed, and
  // tilted with a foot rising towards its lift.) 0 ticks: the unweighted fit.
  int fit_ramp_ticks = 30;
};

struct WalkGeometry {
  std::vector<ContactSet> contact;
  std::vector<Eigen::Isometry3d> base_in_world;
  std::vector<int> stances_visited;  // from the lift and touch-down events, starting at 0
  std::vector<int> stance_per_tick;
  std::vector<bool> stable_lp;
  std::vector<double> foot_height;   // per tick, the highest foot above the others' plane
  std::vector<double> contact_spread;  // per tick, highest minus lowest foot in contact (0 = on one plane), m
  std::vector<double> swing_clearance;  // per swing: its peak height
  std::vector<double> step_lengths;     // per completed swing: the foot's world x (up a slope: along it) from lift-off to touch-down, m
  double stable_fraction_lp = 0;
  double max_joint_velocity = 0, max_joint_acceleration = 0;  // rad/s, rad/s^2
  double distance = 0;                                        // base travel along world x (up a slope: along the ground's x), m
  double slip_median = 0, slip_p95 = 0, slip_max = 0;         // contact feet from their anchors, m
  bool stances_in_order = false;
};

// On a slope (`ground`), heights are taken along the ground's normal, the feet land on its plane,
// the LP takes its normal, and distances and step lengths run along its x (up the slope).
WalkGeometry judgeWalk(const RobotModel& model, const RobotConfig& config, const std::vector<FeatureVector>& states,
                       double tick_hz, const ContactHysteresis& hysteresis = {}, const GroundPlane& ground = {});

// judgeWalk of a plan's decoded states.
WalkGeometry judgePlan(const RobotModel& model, const RobotConfig& config, const WalkPlan& plan, double tick_hz,
                       const GroundPlane& ground = {});

// The plan as a trajectory file's ticks (the layout of `latentwalk walk`'s trajectory.csv): the
// decoded states with the judged contact set, stance and fitted base pose.
Trajectory walkTrajectory(const RobotModel& model, const RobotConfig& config, const WalkPlan& plan, const WalkGeometry& geometry,
                          double tick_hz, const GroundPlane& ground = {});

}  // namespace lw
