#include "simulation_io.h"

#include <cmath>
#include <sstream>

#include "csv_table.h"

namespace lw {

CsvTable simulationTable(const SimulationResult& r) {
  CsvTable t;
  t.origin = "sim.csv";
  auto col = [&t](const std::string& name) { t.columns.push_back(name); };
  col("tick");
  col("t");
  for (int j = 0; j < kJoints; ++j) col("q_" + jointName(j));
  for (int j = 0; j < kJoints; ++j) col("plan_q_" + jointName(j));
  for (const char* k : {"x", "y", "z", "qw", "qx", "qy", "qz"}) col(std::string("base_") + k);
  for (const char* axis : {"x", "y", "z"})
    for (const char* leg : kLegNames) col(std::string("foot_") + axis + '_' + leg);
  for (const char* prefix : {"force_", "contact_", "slip_", "plan_standing_"})
    for (const char* leg : kLegNames) col(prefix + std::string(leg));
  for (const char* k : {"x", "y", "z", "qw", "qx", "qy", "qz"}) col(std::string("plan_base_") + k);
  for (const char* axis : {"x", "y", "z"})
    for (const char* leg : kLegNames) col(std::string("force_") + axis + '_' + leg);
  for (const char* name : {"push_fx", "push_fy", "push_fz", "p_stable", "base_vx", "base_vy", "base_vz"}) col(name);
  auto pose = [](std::vector<double>& v, const Eigen::Isometry3d& x) {
    const Eigen::Vector3d p = x.translation();
    const Eigen::Quaterniond q(x.linear());
    v.insert(v.end(), {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()});
  };
  t.rows.reserve(r.rows.size());
  for (const SimulationRow& row : r.rows) {
    const MeasuredState& m = row.measured;
    std::vector<double> v{double(row.tick), row.time_s};
    v.reserve(t.columns.size());
    for (int j = 0; j < kJoints; ++j) v.push_back(m.q[j]);
    for (int j = 0; j < kJoints; ++j) v.push_back(row.q_planned[j]);
    pose(v, m.base_in_world);
    for (int axis = 0; axis < 3; ++axis)
      for (int leg = 0; leg < kLegs; ++leg) v.push_back(m.feet_in_world(axis, leg));
    for (int leg = 0; leg < kLegs; ++leg) v.push_back(row.mean_foot_normal_force_n[leg]);
    for (int leg = 0; leg < kLegs; ++leg) v.push_back(row.contact[std::size_t(leg)] ? 1.0 : 0.0);
    for (int leg = 0; leg < kLegs; ++leg) v.push_back(row.slip_m[leg]);
    for (int leg = 0; leg < kLegs; ++leg) v.push_back(row.plan_standing[std::size_t(leg)] ? 1.0 : 0.0);
    pose(v, row.plan_base_in_world);
    for (int axis = 0; axis < 3; ++axis)
      for (int leg = 0; leg < kLegs; ++leg) v.push_back(row.mean_foot_force_in_world(axis, leg));
    for (int axis = 0; axis < 3; ++axis) v.push_back(row.push_force_in_world[axis]);
    v.push_back(row.p_stable);
    for (int axis = 0; axis < 3; ++axis) v.push_back(m.base_velocity_in_world[axis]);
    t.rows.push_back(std::move(v));
  }
  return t;
}

std::string simulationCsv(const SimulationResult& r) { return csvText(simulationTable(r), 9); }

std::vector<SimulationRow> readSimulationCsv(const std::string& path) {
  const CsvTable table = readCsvTable(path);
  std::vector<int> q(kJoints), plan_q(kJoints);
  for (int j = 0; j < kJoints; ++j) {
    q[std::size_t(j)] = table.column("q_" + jointName(j));
    plan_q[std::size_t(j)] = table.column("plan_q_" + jointName(j));
  }
  auto pose = [&](const std::string& prefix) {
    std::vector<int> c;
    for (const char* k : {"x", "y", "z", "qw", "qx", "qy", "qz"}) c.push_back(table.column(prefix + k));
    return c;
  };
  const std::vector<int> base = pose("base_"), plan_base = pose("plan_base_");
  std::array<std::array<int, kLegs>, 3> foot{}, force{};
  std::array<int, kLegs> normal{}, contact{}, slip{}, standing{};
  const char* axes[] = {"x", "y", "z"};
  for (int leg = 0; leg < kLegs; ++leg) {
    const std::string name = kLegNames[leg];
    for (int a = 0; a < 3; ++a) {
      foot[std::size_t(a)][std::size_t(leg)] = table.column(std::string("foot_") + axes[a] + "_" + name);
      force[std::size_t(a)][std::size_t(leg)] = table.column(std::string("force_") + axes[a] + "_" + name);
    }
    normal[std::size_t(leg)] = table.column("force_" + name);
    contact[std::size_t(leg)] = table.column("contact_" + name);
    slip[std::size_t(leg)] = table.column("slip_" + name);
    standing[std::size_t(leg)] = table.column("plan_standing_" + name);
  }
  const int tick = table.column("tick"), time = table.column("t");
  // Columns a closed-loop run added (older files have none of them).
  const std::array<int, 3> push = {table.findColumn("push_fx"), table.findColumn("push_fy"), table.findColumn("push_fz")};
  const std::array<int, 3> velocity = {table.findColumn("base_vx"), table.findColumn("base_vy"), table.findColumn("base_vz")};
  const int p_stable = table.findColumn("p_stable");
  auto toPose = [](const std::vector<double>& row, const std::vector<int>& c, const std::string& where) {
    Eigen::Quaterniond r(row[std::size_t(c[3])], row[std::size_t(c[4])], row[std::size_t(c[5])], row[std::size_t(c[6])]);
    const double norm = r.norm();
    if (!(norm > 1e-6) || !std::isfinite(norm)) throw CsvError(where + ": a base quaternion is zero or too large");
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r.normalized().toRotationMatrix();
    t.translation() = Eigen::Vector3d(row[std::size_t(c[0])], row[std::size_t(c[1])], row[std::size_t(c[2])]);
    return t;
  };
  std::vector<SimulationRow> rows;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const std::vector<double>& v = table.rows[i];
    const std::string where = path + ":" + std::to_string(i + 2);  // the header is line 1
    SimulationRow row;
    const double tick_value = v[std::size_t(tick)];
    if (tick_value != std::floor(tick_value) || std::abs(tick_value) > 1e9) throw CsvError(where + ": tick is not a whole number");
    row.tick = int(tick_value);
    row.time_s = v[std::size_t(time)];
    if (!rows.empty() && !(row.time_s > rows.back().time_s)) throw CsvError(where + ": t must increase from row to row");
    for (int j = 0; j < kJoints; ++j) {
      row.measured.q[j] = v[std::size_t(q[std::size_t(j)])];
      row.q_planned[j] = v[std::size_t(plan_q[std::size_t(j)])];
    }
    row.measured.base_in_world = toPose(v, base, where);
    row.plan_base_in_world = toPose(v, plan_base, where);
    for (int leg = 0; leg < kLegs; ++leg) {
      for (int a = 0; a < 3; ++a) {
        row.measured.feet_in_world(a, leg) = v[std::size_t(foot[std::size_t(a)][std::size_t(leg)])];
        row.mean_foot_force_in_world(a, leg) = v[std::size_t(force[std::size_t(a)][std::size_t(leg)])];
      }
      row.mean_foot_normal_force_n[leg] = v[std::size_t(normal[std::size_t(leg)])];
      row.contact[std::size_t(leg)] = v[std::size_t(contact[std::size_t(leg)])] != 0;
      row.slip_m[leg] = v[std::size_t(slip[std::size_t(leg)])];
      row.plan_standing[std::size_t(leg)] = v[std::size_t(standing[std::size_t(leg)])] != 0;
    }
    for (int a = 0; a < 3; ++a) {
      if (push[std::size_t(a)] >= 0) row.push_force_in_world[a] = v[std::size_t(push[std::size_t(a)])];
      if (velocity[std::size_t(a)] >= 0) row.measured.base_velocity_in_world[a] = v[std::size_t(velocity[std::size_t(a)])];
    }
    if (p_stable >= 0) row.p_stable = v[std::size_t(p_stable)];
    row.measured.time_s = row.time_s;
    row.measured.foot_force_in_world = row.mean_foot_force_in_world;
    row.measured.foot_normal_force_n = row.mean_foot_normal_force_n;
    rows.push_back(row);
  }
  if (rows.empty()) throw CsvError(path + ": no rows");
  return rows;
}

Trajectory simulationTrajectory(const std::vector<SimulationRow>& rows) {
  Trajectory traj;
  for (const SimulationRow& row : rows) {
    TrajectoryTick t;
    t.tick = row.tick;
    t.time = row.time_s;
    Snapshot& s = t.state;
    s.q = row.measured.q;
    s.base_position_in_world = row.measured.base_in_world.translation();
    s.base_orientation_in_world = Eigen::Quaterniond(row.measured.base_in_world.linear());
    s.stable = true;
    for (int leg = 0; leg < kLegs; ++leg) {
      s.contact[std::size_t(leg)] = row.contact[std::size_t(leg)];
      if (row.contact[std::size_t(leg)])
        s.lambda_in_base.col(leg) = row.measured.base_in_world.linear().transpose() * Eigen::Vector3d(row.mean_foot_force_in_world.col(leg));
    }
    traj.ticks.push_back(t);
  }
  return traj;
}

}  // namespace lw
