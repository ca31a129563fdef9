// `latentwalk simulate`: a trajectory file (evaluate, walk) tracked in Bullet or MuJoCo by the
// stance-aware controller or joint PD alone (docs/method.md "Locomotion", Validation; the Physics
// issue); sim.csv and sim.json.
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <variant>
#include <nlohmann/json.hpp>

#include "atomic_file.h"
#include "commands.h"
#include "physics_simulation.h"
#include "simulation_io.h"
#include "robot_setup.h"
#include "settings_io.h"
#include "simulation_setup.h"
#include "tracking_schedule.h"
#include "trajectory_io.h"
#include "walk_setup.h"

namespace lw::app {
namespace {

struct SimulateCliOptions {
  RobotOptions robot;
  std::string trajectory;
  std::string out = "out/simulate";
  SimulationOptions sim;
  SimulationChoices choices;  // engine, tracking, feed-forward and the gains given on the command line
  std::optional<std::uint64_t> randomize;
  double latency_ms = 0;
  double contact_bridge_ms = 1e3 * SimulationOptions{}.contact_bridge_s;
  std::vector<double> slope_deg;  // pitch [roll]; else the walk's metrics.json, else level
};

void runSimulate(SimulateCliOptions& o, const CLI::App& command) {
  LoadedRobot robot = loadRobotOfWalk(o.robot, o.trajectory);
  const Trajectory trajectory = readTrajectoryCsv(o.trajectory);
  const StanceTrackingGains flags = o.sim.stance;
  o.sim = simulationOptions(robot.config, o.choices, o.sim);  // the robot's stance settings over the flags' defaults
  keepGivenSettingFlags(command, stanceTrackingSettings(), flags, o.sim.stance);
  if (o.randomize) o.sim.mismatch = drawModelMismatch(*o.randomize);
  o.sim.latency_s = 1e-3 * o.latency_ms;
  o.sim.contact_bridge_s = 1e-3 * o.contact_bridge_ms;
  o.sim.ground = o.slope_deg.empty() ? groundOfWalk(o.trajectory) : groundFromDegrees(o.slope_deg);
  if (!o.sim.ground.flat())
    std::printf("On a ground pitched %.1f and rolled %.1f degrees\n", o.sim.ground.pitch_rad * 180 / M_PI, o.sim.ground.roll_rad * 180 / M_PI);
  ensureDirectory(o.out);
  std::printf("Simulating %s in %s: %zu ticks, dt %.4g s, %s tracking (Kp %.4g, Kd %.4g), settle %.3g s\n", o.trajectory.c_str(),
              o.choices.engine.c_str(), trajectory.ticks.size(), o.sim.dt_s, o.choices.tracking == "joint" ? "joint-PD" : "stance-aware",
              o.sim.gains.kp_nm_per_rad, o.sim.gains.kd_nm_s_per_rad, o.sim.settle_seconds);
  std::fflush(stdout);
  const SimulationResult r = simulateTrajectory(robot.model, robot.config, trajectory, o.sim);

  writeFileAtomically(o.out + "/sim.csv", [&](std::ostream& s) { s << simulationCsv(r); }, false);
  nlohmann::json j = simulationJson(r, o.sim, o.trajectory, robot.config);
  // A walk planned towards a goal: the pose the engine's base reached, against the goal.
  const std::optional<GroundPose> goal = goalOfWalk(o.trajectory);
  GroundPose reached;
  GoalError goal_error;
  if (goal) {
    std::vector<Eigen::Isometry3d> bases{r.start_base_in_world};  // from where it was put down
    for (const SimulationRow& row : r.rows) bases.push_back(row.measured.base_in_world);
    bases.push_back(r.rest_base_in_world);  // where it came to rest
    reached = reachedPose(bases, o.sim.ground);
    goal_error = goalError(*goal, reached);
    addGoalRecord(*goal, reached, goal_error, j);
  }
  writeFileAtomically(o.out + "/sim.json", [&](std::ostream& s) { s << j.dump(2) << '\n'; }, false);

  std::printf("  %s; tracking RMS %.4f rad; max roll %.3f rad, pitch %.3f rad; attitude off the plan by %.3f rad at most\n",
              r.fell ? "FELL" : "stayed up", r.tracking_rms_rad, r.max_roll_rad, r.max_pitch_rad, r.attitude_error_max_rad);
  std::printf("  walked %.1f mm in x at rest (%.1f at the last tick; plan %.1f mm); heading %+.3f rad and %+.1f mm sideways off the plan\n",
              1e3 * r.distance_m, 1e3 * r.distance_at_last_tick_m, 1e3 * r.plan_distance_m, r.heading_change_rad, 1e3 * r.lateral_drift_m);
  if (goal)
    std::printf("  reached x %.3f m, y %.3f m, yaw %.3f rad: %.1f mm and %.3f rad from the goal\n", reached.x, reached.y, reached.yaw,
                1e3 * goal_error.position_m, goal_error.yaw_rad);
  std::printf("  slip per stance phase: median %.1f mm, 95 %% %.1f mm, max %.1f mm over %zu phases; %d contact breaks\n",
              1e3 * r.slip_median_m, 1e3 * r.slip_p95_m, 1e3 * r.slip_max_m, r.stance_phases.size(), r.contact_breaks);
  std::printf("  contact forces %.1f N RMS off the plan's; %.1f x real time; wrote %s/sim.csv and sim.json\n", r.force_rms_error_n,
              r.realTimeFactor(), o.out.c_str());
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateCliOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Track a trajectory file in physics (Bullet or MuJoCo)");
  cmd->add_option("--trajectory", o->trajectory, "Trajectory CSV (from evaluate --save-trajectories or walk)")->required();
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--kp", o->choices.kp, "Joint PD stiffness, N m / rad (default: the robot config's tracking.swing_kp; ANYmal C 2000)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--kd", o->choices.kd, "Joint PD damping, N m s / rad (default: tracking.swing_kd; ANYmal C 20)")->check(CLI::Range(0.0, 1e4));
  cmd->add_option("--dt", o->sim.dt_s, "Physics time step, s")->capture_default_str()->check(CLI::Range(1e-5, 0.05));
  cmd->add_option("--settle", o->sim.settle_seconds, "Seconds standing on the first pose before tracking")
      ->capture_default_str()->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--end-hold", o->sim.end_hold_seconds,
                  "Seconds holding the last pose after tracking; the end pose (distance, drift, the goal's reached pose) is measured at rest "
                  "there (0: at the last tick)")
      ->capture_default_str()->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--engine", o->choices.engine, "Physics engine: bullet or mujoco")->capture_default_str()->check(CLI::IsMember({"bullet", "mujoco"}));
  cmd->add_option("--tracking", o->choices.tracking,
                  "stance (anchored standing feet, plan forces as feed-forward, base feedback through the forces) or joint "
                  "(PD on every decoded joint angle)")
      ->capture_default_str()->check(CLI::IsMember({"stance", "joint"}));
  cmd->add_option("--standing-kp", o->choices.standing_kp, "stance tracking: joint PD of standing legs, N m / rad (default: tracking.standing_kp; ANYmal C 300)")
      ->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--standing-kd", o->choices.standing_kd, "stance tracking: joint PD of standing legs, N m s / rad (default: tracking.standing_kd; ANYmal C 8)")
      ->check(CLI::Range(0.0, 1e4));
  addSettingFlags(*cmd, stanceTrackingSettings(), o->sim.stance, "stance tracking: ");
  cmd->add_option("--randomize", o->randomize,
                  "Model mismatch drawn from this seed: each body's mass +-15 % and CoM +-1 cm, the ground's friction in [0.4, 1], each motor's strength +-10 % (the tracker keeps the nominal robot)");
  cmd->add_option("--slope", o->slope_deg,
                  "The engine's ground pitched PITCH and rolled ROLL degrees (default: the walk's, from metrics.json beside the "
                  "trajectory; else level)")
      ->expected(1, 2)
      ->check(CLI::Range(-30.0, 30.0));
  cmd->add_option("--contact-bridge-ms", o->contact_bridge_ms,
                  "A foot's contact ends where its force stays under the lower threshold this long, ms (0: a single engine step)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--latency-ms", o->latency_ms, "The tracker sees the base, feet and contact forces this late, ms (its joints at once)")
      ->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  cmd->add_flag("--feedforward", o->choices.feedforward, "joint tracking only: add the planned pose's static (gravity) torques");
  o->robot.addFlags(*cmd);
  cmd->callback([o, cmd] { runSimulate(*o, *cmd); });
}

}  // namespace lw::app
