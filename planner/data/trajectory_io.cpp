#include "trajectory_io.h"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "atomic_file.h"
#include "binary_io.h"
#include "dataset.h"
#include "kinematics.h"
#include "stability_lp.h"

namespace lw {

Snapshot snapshotFromFeatures(const RobotModel& model, const RobotConfig& config, const FeatureVector& x,
                              const ContactSet& contact, int stance, const Eigen::Isometry3d& base_in_world,
                              const GroundPlane& ground) {
  std::vector<double> row(kDatasetColumns, 0.0);
  Eigen::Map<FeatureVector>(row.data()) = x;
  for (int leg = 0; leg < kLegs; ++leg) row[std::size_t(kColContact + leg)] = contact[leg];
  row[kColStance] = stance;
  Snapshot s = loadSnapshot(row.data());
  s.com_in_base = centerOfMass(model, s.q);
  if (ground.flat()) {
    s.stable = s.q.allFinite() && isStaticallyStable(stabilityProblemOf(model, config, s.q, s.gravity_force_in_base, contact));
  } else {
    const Eigen::Vector3d normal_in_base = base_in_world.linear().transpose() * ground.normal();
    s.stable = s.q.allFinite() &&
               isStaticallyStable(stabilityProblemOf(model, config, s.q, s.gravity_force_in_base, normal_in_base, contact));
  }
  s.base_position_in_world = base_in_world.translation();
  s.base_orientation_in_world = Eigen::Quaterniond(base_in_world.linear()).normalized();
  return s;
}

std::vector<std::string> trajectoryColumnNames(bool with_stance_pred) {
  std::vector<std::string> names{"tick", "t", "p_stable"};
  if (with_stance_pred) names.push_back("stance_pred");
  const auto& data = datasetColumnNames();
  names.insert(names.end(), data.begin(), data.begin() + kColSplit);
  return names;
}

std::string trajectoryCsv(const Trajectory& trajectory) {
  std::ostringstream out;
  const auto names = trajectoryColumnNames(trajectory.has_stance_pred);
  for (std::size_t c = 0; c < names.size(); ++c) out << (c ? "," : "") << names[c];
  out << '\n';
  std::vector<double> row(kDatasetColumns);
  char buf[32];
  for (const TrajectoryTick& t : trajectory.ticks) {
    storeSnapshot(t.state, row.data());
    std::snprintf(buf, sizeof buf, "%.9g", t.time);
    out << t.tick << ',' << buf << ',';
    std::snprintf(buf, sizeof buf, "%.9g", t.p_stable);
    out << buf;
    if (trajectory.has_stance_pred) out << ',' << t.stance_pred;
    for (int c = 0; c < kColSplit; ++c) {
      if (c >= kColStable && c < kColCom) {
        out << ',' << int(row[std::size_t(c)]);
      } else {
        std::snprintf(buf, sizeof buf, "%.9g", row[std::size_t(c)]);
        out << ',' << buf;
      }
    }
    out << '\n';
  }
  return out.str();
}

void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory) {
  const std::string text = trajectoryCsv(trajectory);
  writeFileAtomically(path, [&](std::ostream& out) { out << text; }, false);
}

namespace {
std::vector<std::string_view> splitLine(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

double parseNumber(std::string_view field, const std::string& origin, int line, const std::string& column) {
  while (!field.empty() && (field.front() == ' ')) field.remove_prefix(1);
  while (!field.empty() && (field.back() == ' ' || field.back() == '\r')) field.remove_suffix(1);
  double v = 0;
  const auto res = std::from_chars(field.data(), field.data() + field.size(), v);
  if (res.ec != std::errc() || res.ptr != field.data() + field.size())
    throw TrajectoryError(origin + ":" + std::to_string(line) + ": column '" + column + "' is not a number");
  if (!std::isfinite(v)) throw TrajectoryError(origin + ":" + std::to_string(line) + ": column '" + column + "' is NaN or infinite");
  return v;
}
}  // namespace

Trajectory parseTrajectoryCsv(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string header;
  if (!std::getline(in, header) || header.empty()) throw TrajectoryError(origin + ": empty file, expected a CSV header");
  if (!header.empty() && header.back() == '\r') header.pop_back();
  std::map<std::string, int> index;
  const auto header_fields = splitLine(header);
  for (std::size_t c = 0; c < header_fields.size(); ++c) index[std::string(header_fields[c])] = int(c);
  Trajectory traj;
  traj.has_stance_pred = index.count("stance_pred") > 0;
  const auto required = trajectoryColumnNames(false);
  std::vector<int> where;
  for (const auto& name : required) {
    if (name == "p_stable") continue;
    auto it = index.find(name);
    if (it == index.end()) throw TrajectoryError(origin + ": missing column '" + name + "'");
    where.push_back(it->second);
  }
  const int p_col = index.count("p_stable") ? index["p_stable"] : -1;
  const int stance_pred_col = traj.has_stance_pred ? index["stance_pred"] : -1;
  std::string line;
  int line_no = 1;
  std::vector<double> row(kDatasetColumns);
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const auto fields = splitLine(line);
    if (fields.size() != header_fields.size())
      throw TrajectoryError(origin + ":" + std::to_string(line_no) + ": " + std::to_string(fields.size()) + " fields, header has " +
                            std::to_string(header_fields.size()));
    TrajectoryTick t;
    std::size_t w = 0;
    t.tick = int(parseNumber(fields[std::size_t(where[w++])], origin, line_no, "tick"));
    t.time = parseNumber(fields[std::size_t(where[w++])], origin, line_no, "t");
    for (int c = 0; c < kColSplit; ++c, ++w)
      row[std::size_t(c)] = parseNumber(fields[std::size_t(where[w])], origin, line_no, required[w + 1]);
    if (p_col >= 0) t.p_stable = parseNumber(fields[std::size_t(p_col)], origin, line_no, "p_stable");
    if (stance_pred_col >= 0) t.stance_pred = int(parseNumber(fields[std::size_t(stance_pred_col)], origin, line_no, "stance_pred"));
    const int stance = int(row[kColStance]);
    if (stance < 0 || stance >= kStances) throw TrajectoryError(origin + ":" + std::to_string(line_no) + ": stance must be 0..7");
    Eigen::Vector4d quat(row[kColBaseOrientation], row[kColBaseOrientation + 1], row[kColBaseOrientation + 2], row[kColBaseOrientation + 3]);
    if (quat.norm() < 1e-6) throw TrajectoryError(origin + ":" + std::to_string(line_no) + ": base quaternion is zero");
    t.state = loadSnapshot(row.data());
    t.state.base_orientation_in_world.normalize();
    traj.ticks.push_back(std::move(t));
  }
  if (traj.ticks.empty()) throw TrajectoryError(origin + ": no rows after the header");
  return traj;
}

Trajectory readTrajectoryCsv(const std::string& path) {
  std::string text;
  try {
    text = readWholeFile(path);
  } catch (const std::exception& e) {
    throw TrajectoryError(e.what());
  }
  return parseTrajectoryCsv(text, path);
}

}  // namespace lw
