// Trajectory CSV: write/read round trip, the header, and every malformed-file error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "kinematics.h"
#include "sampling.h"
#include "trajectory_io.h"
#include "test_support.h"

namespace lw {
namespace {
const Snapshot& nominal() {
  static const Snapshot s = [] {
    SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
    SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
    auto n = nominalSnapshot(ctx);
    if (!n) throw std::runtime_error("no nominal snapshot");
    return *n;
  }();
  return s;
}

Eigen::Isometry3d nominalBase() {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = nominal().base_position_in_world;
  base.linear() = nominal().base_orientation_in_world.toRotationMatrix();
  return base;
}

// Three ticks in stances 0, 3 (LF up) and 7 (RF up), each a little further along one joint.
Trajectory threeTicks(bool with_stance_pred) {
  Trajectory t;
  t.has_stance_pred = with_stance_pred;
  const int stances[3] = {0, 3, 7};
  for (int k = 0; k < 3; ++k) {
    FeatureVector x = features(nominal());
    x[kGroupQ + 1] += 0.01 * k;
    x[kGroupTau + 5] += 1.234567891234 * k;  // many digits
    TrajectoryTick tick;
    tick.tick = k;
    tick.time = k / 200.0;
    tick.p_stable = 0.25 + 0.3 * k;
    tick.stance_pred = with_stance_pred ? stances[k] : -1;
    tick.state = snapshotFromFeatures(test::robotModel(), test::robotConfig(), x, stanceContacts(stances[k]), stances[k], nominalBase());
    t.ticks.push_back(tick);
  }
  return t;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("latentwalk_test_trajectory_" + name)).string();
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.push_back("");
  return out;
}

std::string join(const std::vector<std::string>& items, char sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? std::string(1, sep) : "") + items[i];
  return out;
}

// Applies `edit` to the fields of every line (line 0 is the header) of a CSV text.
template <typename Edit>
std::string editCsv(const std::string& text, Edit edit) {
  std::vector<std::string> lines = split(text, '\n');
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  std::string out;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    std::vector<std::string> fields = split(lines[l], ',');
    edit(l, fields);
    out += join(fields, ',') + "\n";
  }
  return out;
}

int columnIndex(const std::string& text, const std::string& name) {
  const auto header = split(split(text, '\n').front(), ',');
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return int(c);
  return -1;
}

// The message of the TrajectoryError that reading `text` from a file throws ("" if none).
std::string readError(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  writeText(path, text);
  std::string message;
  try {
    readTrajectoryCsv(path);
  } catch (const TrajectoryError& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message;
}
}  // namespace

TEST(TrajectoryIo, SnapshotFromFeaturesKeepsTheFeaturesAndLabels) {
  const FeatureVector x = features(nominal());
  const Snapshot s = snapshotFromFeatures(test::robotModel(), test::robotConfig(), x, stanceContacts(0), 0, nominalBase());
  EXPECT_EQ(features(s), x);
  EXPECT_TRUE(s.stable);  // the nominal stance on four feet
  EXPECT_EQ(s.stance, 0);
  EXPECT_LT((s.com_in_base - centerOfMass(test::robotModel(), s.q)).norm(), 1e-15);
  EXPECT_LT((s.base_position_in_world - nominal().base_position_in_world).norm(), 1e-15);
}

TEST(TrajectoryIo, RoundTripKeepsFeaturesTicksAndContacts) {
  for (bool with_stance_pred : {true, false}) {
    SCOPED_TRACE(with_stance_pred);
    const Trajectory t = threeTicks(with_stance_pred);
    const std::string path = tempPath(with_stance_pred ? "round_trip_pred.csv" : "round_trip.csv");
    writeTrajectoryCsv(path, t);
    const Trajectory back = readTrajectoryCsv(path);
    std::filesystem::remove(path);
    EXPECT_EQ(back.has_stance_pred, with_stance_pred);
    ASSERT_EQ(back.ticks.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      SCOPED_TRACE(k);
      const TrajectoryTick &a = t.ticks[k], &b = back.ticks[k];
      EXPECT_EQ(b.tick, a.tick);
      EXPECT_NEAR(b.time, a.time, 1e-12);
      EXPECT_NEAR(b.p_stable, a.p_stable, 1e-9);
      EXPECT_EQ(b.stance_pred, a.stance_pred);
      EXPECT_EQ(b.state.stance, a.state.stance);
      EXPECT_EQ(b.state.contact, a.state.contact);
      EXPECT_EQ(b.state.stable, a.state.stable);
      // Values are written with 9 significant digits: relative 1e-8 (the gravity force is ~500 N).
      const FeatureVector fa = features(a.state), fb = features(b.state);
      for (int i = 0; i < kFeatureDim; ++i)
        EXPECT_LE(std::abs(fb[i] - fa[i]), 1e-8 * std::max(1.0, std::abs(fa[i]))) << featureNames()[std::size_t(i)];
      EXPECT_LT((b.state.com_in_base - a.state.com_in_base).norm(), 1e-8);
      EXPECT_LT((b.state.base_position_in_world - a.state.base_position_in_world).norm(), 1e-8);
      EXPECT_LT(b.state.base_orientation_in_world.angularDistance(a.state.base_orientation_in_world), 1e-8);
    }
  }
}

TEST(TrajectoryIo, HeaderIsTheColumnNames) {
  for (bool with_stance_pred : {false, true}) {
    const std::string text = trajectoryCsv(threeTicks(with_stance_pred));
    const std::string header = text.substr(0, text.find('\n'));
    EXPECT_EQ(header, join(trajectoryColumnNames(with_stance_pred), ','));
  }
  const auto names = trajectoryColumnNames(false);
  ASSERT_GE(names.size(), 4u);
  EXPECT_EQ(names[0], "tick");
  EXPECT_EQ(names[1], "t");
  EXPECT_EQ(names[2], "p_stable");
  EXPECT_EQ(names[3], "q_LF_HAA");
  EXPECT_EQ(std::count(names.begin(), names.end(), "split"), 0);
  EXPECT_EQ(trajectoryColumnNames(true).size(), names.size() + 1);
}

TEST(TrajectoryIo, MissingColumnIsNamed) {
  const std::string text = trajectoryCsv(threeTicks(false));
  const int c = columnIndex(text, "q_LF_HFE");
  ASSERT_GE(c, 0);
  const std::string without = editCsv(text, [c](std::size_t, std::vector<std::string>& f) { f.erase(f.begin() + c); });
  const std::string message = readError("missing_column.csv", without);
  EXPECT_NE(message.find("q_LF_HFE"), std::string::npos) << message;
}

TEST(TrajectoryIo, NanValueThrows) {
  const std::string text = trajectoryCsv(threeTicks(false));
  const int c = columnIndex(text, "tau_RF_KFE");
  ASSERT_GE(c, 0);
  const std::string nan = editCsv(text, [c](std::size_t line, std::vector<std::string>& f) {
    if (line == 2) f[std::size_t(c)] = "nan";
  });
  const std::string message = readError("nan.csv", nan);
  EXPECT_NE(message.find("tau_RF_KFE"), std::string::npos) << message;
  EXPECT_NE(message.find(":3:"), std::string::npos) << message;  // the line number
  const std::string words = editCsv(text, [c](std::size_t line, std::vector<std::string>& f) {
    if (line == 1) f[std::size_t(c)] = "abc";
  });
  EXPECT_NE(readError("not_a_number.csv", words).find("tau_RF_KFE"), std::string::npos);
}

TEST(TrajectoryIo, RowWithWrongFieldCountThrows) {
  const std::string text = trajectoryCsv(threeTicks(false));
  const std::string short_row = editCsv(text, [](std::size_t line, std::vector<std::string>& f) {
    if (line == 3) f.pop_back();
  });
  EXPECT_NE(readError("short_row.csv", short_row), "");
  const std::string long_row = editCsv(text, [](std::size_t line, std::vector<std::string>& f) {
    if (line == 1) f.push_back("0");
  });
  EXPECT_NE(readError("long_row.csv", long_row), "");
}

TEST(TrajectoryIo, EmptyAndHeaderOnlyFilesThrow) {
  EXPECT_NE(readError("empty.csv", ""), "");
  EXPECT_NE(readError("header_only.csv", join(trajectoryColumnNames(false), ',') + "\n"), "");
}

TEST(TrajectoryIo, MissingFileThrowsTrajectoryError) {
  const std::string path = tempPath("does_not_exist.csv");
  std::filesystem::remove(path);
  EXPECT_THROW(readTrajectoryCsv(path), TrajectoryError);
}

}  // namespace lw
