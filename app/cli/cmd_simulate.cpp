// `latentwalk simulate`: a trajectory file (evaluate, walk) tracked by joint PD control on the
// ANYmal C multibody in Bullet (METHOD.md "Locomotion", Validation); sim.csv and sim.json.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atomic_file.h"
#include "commands.h"
#include "physics_simulation.h"
#include "robot_setup.h"
#include "trajectory_io.h"

namespace lw::app {
namespace {

struct SimulateCliOptions {
  RobotOptions robot;
  std::string trajectory;
  std::string out = "out/simulate";
  SimulationOptions sim;
  bool feedforward = false;
};

std::string simCsv(const SimulationResult& r) {
  std::ostringstream s;
  s << "tick,t";
  for (int j = 0; j < kJoints; ++j) s << ",q_" << jointName(j);
  for (int j = 0; j < kJoints; ++j) s << ",plan_q_" << jointName(j);
  s << ",base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz";
  for (const char* axis : {"x", "y", "z"})
    for (const char* leg : kLegNames) s << ",foot_" << axis << '_' << leg;
  for (const char* leg : kLegNames) s << ",force_" << leg;
  s << '\n';
  s.precision(9);
  for (const SimulationRow& row : r.rows) {
    const MeasuredState& m = row.measured;
    s << row.tick << ',' << row.time_s;
    for (int j = 0; j < kJoints; ++j) s << ',' << m.q[j];
    for (int j = 0; j < kJoints; ++j) s << ',' << row.q_planned[j];
    const Eigen::Vector3d p = m.base_in_world.translation();
    const Eigen::Quaterniond q(m.base_in_world.linear());
    s << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z();
    for (int axis = 0; axis < 3; ++axis)
      for (int leg = 0; leg < kLegs; ++leg) s << ',' << m.feet_in_world(axis, leg);
    for (int leg = 0; leg < kLegs; ++leg) s << ',' << row.mean_foot_normal_force_n[leg];
    s << '\n';
  }
  return s.str();
}

void runSimulate(SimulateCliOptions& o) {
  LoadedRobot robot = loadRobot(o.robot);
  const Trajectory trajectory = readTrajectoryCsv(o.trajectory);
  o.sim.gravity_feedforward = o.feedforward;
  ensureDirectory(o.out);
  std::printf("Simulating %s: %zu ticks, dt %.4g s, Kp %.4g, Kd %.4g, settle %.3g s, %s feed-forward\n", o.trajectory.c_str(),
              trajectory.ticks.size(), o.sim.dt_s, o.sim.gains.kp_nm_per_rad, o.sim.gains.kd_nm_s_per_rad, o.sim.settle_seconds,
              o.sim.gravity_feedforward ? "with" : "no");
  std::fflush(stdout);
  const SimulationResult r = simulateTrajectory(robot.model, robot.config, trajectory, o.sim);

  writeFileAtomically(o.out + "/sim.csv", [&](std::ostream& s) { s << simCsv(r); }, false);
  nlohmann::json j;
  j["trajectory"] = o.trajectory;
  j["ticks"] = r.rows.size();
  j["tracking_rms_rad"] = r.tracking_rms_rad;
  j["min_base_height_m"] = r.min_base_height_m;
  j["max_roll_rad"] = r.max_roll_rad;
  j["max_pitch_rad"] = r.max_pitch_rad;
  j["distance_m"] = r.distance_m;
  j["foot_slip_m"] = r.foot_slip_m;
  j["foot_slip_max_m"] = r.foot_slip_max_m;
  j["stance_phases"] = r.stance_phases;
  j["fell"] = r.fell;
  j["settle_drift_m"] = r.settle_drift_m;
  j["kp"] = o.sim.gains.kp_nm_per_rad;
  j["kd"] = o.sim.gains.kd_nm_s_per_rad;
  j["dt"] = o.sim.dt_s;
  j["settle_seconds"] = o.sim.settle_seconds;
  j["gravity_feedforward"] = o.sim.gravity_feedforward;
  j["friction_coefficient"] = robot.config.friction_coefficient;
  j["torque_limit_nm"] = robot.config.torque_limit_nm;
  writeFileAtomically(o.out + "/sim.json", [&](std::ostream& s) { s << j.dump(2) << '\n'; }, false);

  std::printf("  %s; tracking RMS %.4f rad; base height min %.3f m; max roll %.3f rad, pitch %.3f rad\n",
              r.fell ? "FELL" : "stayed up", r.tracking_rms_rad, r.min_base_height_m, r.max_roll_rad, r.max_pitch_rad);
  std::printf("  walked %.1f mm in x; foot slip %.1f mm over %d stance phases (max %.1f mm per stance)\n", 1e3 * r.distance_m,
              1e3 * r.foot_slip_m, r.stance_phases, 1e3 * r.foot_slip_max_m);
  std::printf("  wrote %s/sim.csv and sim.json\n", o.out.c_str());
}

}  // namespace

void addSimulateCommand(CLI::App& app) {
  auto o = std::make_shared<SimulateCliOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Track a trajectory file with joint PD control in Bullet physics");
  cmd->add_option("--trajectory", o->trajectory, "Trajectory CSV (from evaluate --save-trajectories or walk)")->required();
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--kp", o->sim.gains.kp_nm_per_rad, "Joint PD stiffness, N m / rad")->capture_default_str()->check(CLI::Range(0.0, 1e6));
  cmd->add_option("--kd", o->sim.gains.kd_nm_s_per_rad, "Joint PD damping, N m s / rad")->capture_default_str()->check(CLI::Range(0.0, 1e4));
  cmd->add_option("--dt", o->sim.dt_s, "Physics time step, s")->capture_default_str()->check(CLI::Range(1e-5, 0.05));
  cmd->add_option("--settle", o->sim.settle_seconds, "Seconds standing on the first pose before tracking")
      ->capture_default_str()->check(CLI::Range(0.0, 60.0));
  cmd->add_flag("--feedforward", o->feedforward, "Add the planned pose's static (gravity) torques to the PD torques");
  o->robot.addFlags(*cmd);
  cmd->callback([o] { runSimulate(*o); });
}

}  // namespace lw::app
