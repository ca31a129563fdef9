// The disturbance-rejection experiment on a small model: determinism, result shape, Table I, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "disturbance_rejection.h"
#include "disturbance_report.h"
#include "model_file.h"
#include "test_support.h"

namespace lw {
namespace {
constexpr int kRejectionEpisodes = 30;
constexpr int kRejectionTicks = 40;

DisturbanceOptions smallOptions() {
  DisturbanceOptions o;
  o.episodes = kRejectionEpisodes;
  o.seed = 7;
  o.am.ticks = kRejectionTicks;
  o.input_am.ticks = kRejectionTicks;
  o.kpca_landmarks = 200;
  return o;
}

const DisturbanceReport& report() {
  static const DisturbanceReport r =
      runDisturbanceRejection(test::smallModel(), test::robotModel(), test::robotConfig(), test::smallDataset(), smallOptions());
  return r;
}

// The results without the wall-clock "seconds" of each method, the one field that may differ
// between two identical runs.
nlohmann::json withoutTimes(nlohmann::json j) {
  for (const MethodRun* run : methodRuns(report())) j[run->name].erase("seconds");
  return j;
}

int unstableTestRows() {
  const Dataset& d = test::smallDataset();
  int n = 0;
  for (int i = 0; i < d.rows; ++i) n += d.isTest(i) && !d.stable(i);
  return n;
}
}  // namespace

TEST(DisturbanceRejection, SameSeedSameResults) {
  const nlohmann::json a = app::disturbanceResults(report(), test::robotConfig());
  const DisturbanceReport again =
      runDisturbanceRejection(test::smallModel(), test::robotModel(), test::robotConfig(), test::smallDataset(), smallOptions());
  const nlohmann::json b = app::disturbanceResults(again, test::robotConfig());
  EXPECT_EQ(withoutTimes(a).dump(), withoutTimes(b).dump());
  EXPECT_EQ(report().episode_rows, again.episode_rows);
  EXPECT_EQ(report().latent_am.trajectories, again.latent_am.trajectories);
  EXPECT_EQ(report().input_am.trajectories, again.input_am.trajectories);
  EXPECT_EQ(report().map.embedding, again.map.embedding);
  EXPECT_EQ(report().map_test_points, again.map_test_points);
}

TEST(DisturbanceRejection, ResultsHaveTheRightShape) {
  const nlohmann::json j = app::disturbanceResults(report(), test::robotConfig());
  for (const char* method : {"latent_am", "input_am", "stance_prototype"}) {
    SCOPED_TRACE(method);
    EXPECT_EQ(j[method]["episodes"].get<int>(), kRejectionEpisodes);
    ASSERT_EQ(j[method]["success_by_margin"].size(), kSuccessMargins.size());
    auto check = [](const nlohmann::json& w) {
      const double p = w["p"].get<double>(), lo = w["lo"].get<double>(), hi = w["hi"].get<double>();
      EXPECT_GE(p, 0.0);
      EXPECT_LE(p, 1.0);
      // 1e-12 slack: at p = 0 or 1 wilsonInterval is off by an ulp (see Wilson.EndpointsContainP).
      EXPECT_LE(lo, p + 1e-12);
      EXPECT_LE(p, hi + 1e-12);
      EXPECT_LT(hi - lo, 0.5);  // 30 episodes: the 95 % interval is narrower than that
      EXPECT_GE(lo, 0.0);
      EXPECT_LE(hi, 1.0);
      EXPECT_EQ(w["n"].get<int>(), kRejectionEpisodes);
    };
    double previous = 2.0;
    for (const char* m : kSuccessMarginNames) {
      SCOPED_TRACE(m);
      check(j[method]["success_by_margin"][m]);
      // A larger margin is a smaller polygon: success can only fall.
      const double p = j[method]["success_by_margin"][m]["p"].get<double>();
      EXPECT_LE(p, previous);
      previous = p;
    }
    for (const char* key : {"success_lp", "success_predicted_contacts", "kin_feasible", "within_joint_limits",
                            "collision_free", "dyn_feasible", "dyn_feasible_urdf", "success_and_feasible"}) {
      SCOPED_TRACE(key);
      check(j[method][key]);
    }
  }
  EXPECT_EQ(report().episode_rows.size(), std::size_t(kRejectionEpisodes));
  for (int row : report().episode_rows) {
    EXPECT_TRUE(test::smallDataset().isTest(row)) << row;
    EXPECT_FALSE(test::smallDataset().stable(row)) << row;
  }
  EXPECT_EQ(report().latent_am.trajectories.size(), std::size_t(kRejectionEpisodes));
  for (std::size_t e = 0; e < report().latent_am.trajectories.size(); ++e) {
    ASSERT_EQ(report().latent_am.trajectories[e].size(), std::size_t(kRejectionTicks + 1));
    EXPECT_EQ(report().latent_am.trajectories[e][0], test::smallDataset().features(report().episode_rows[e]));
  }
  EXPECT_EQ(j["kernel_pca"]["landmarks"].get<int>(), 200);
  EXPECT_EQ(report().posterior_variance.size(), std::size_t(test::smallModel().latent.latent()));
  EXPECT_GE(report().motion_fraction_in_active_units, 0.0);
  EXPECT_LE(report().motion_fraction_in_active_units, 1.0);
}

TEST(DisturbanceRejection, MoreEpisodesThanUnstableRowsThrows) {
  DisturbanceOptions o = smallOptions();
  o.episodes = unstableTestRows() + 1;
  EXPECT_THROW(runDisturbanceRejection(test::smallModel(), test::robotModel(), test::robotConfig(), test::smallDataset(), o),
               std::invalid_argument);
  o.episodes = 0;
  EXPECT_THROW(runDisturbanceRejection(test::smallModel(), test::robotModel(), test::robotConfig(), test::smallDataset(), o),
               std::invalid_argument);
}

TEST(DisturbanceRejection, TableOneHasHeaderAndSixMarginRows) {
  const nlohmann::json j = app::tableOneResults(report(), test::robotConfig());
  const std::string table = app::tableOneMarkdown(j);
  EXPECT_NE(table.find("| margin % | latent-AM | input-AM | stance prototype (one-tick jump) | stance prototype at the speed limit | "
                       "nearest stable pose at the speed limit | input-AM on q (poses) | latent-AM (paper, ANYmal B) | "
                       "input-AM (paper, ANYmal B) |"),
            std::string::npos);
  for (const char* m : kSuccessMarginNames) {
    const std::string prefix = std::string("\n| ") + m + " | ";
    const auto at = table.find(prefix);
    ASSERT_NE(at, std::string::npos) << "no row for margin " << m;
    EXPECT_EQ(table.find(prefix, at + 1), std::string::npos) << "two rows for margin " << m;
  }
  // The paper's figures (assets/paper/table_one.json) appear in the rows: 94.6 at margin 0, 52.0
  // for input-AM at 31, and the feasibility rows' 100.0 / 59.3 and 94.6 / 25.9.
  EXPECT_NE(table.find("| 94.6 | 62.6 |"), std::string::npos);
  EXPECT_NE(table.find("| 92.6 | 52.0 |"), std::string::npos);
  EXPECT_NE(table.find("| 100.0 | 59.3 |"), std::string::npos);
  EXPECT_NE(table.find("| 94.6 | 25.9 |"), std::string::npos);
  EXPECT_DOUBLE_EQ(j["paper"]["latent_am"]["success_by_margin"]["0"].get<double>(), 0.946);
  EXPECT_NE(table.find(std::to_string(kRejectionEpisodes) + " unstable test configurations, 40 ticks"), std::string::npos);
}

// Regression: disturbanceResults() once left out the number of ticks that tableOneMarkdown()
// reads (a missing key through nlohmann::json's const operator[] is undefined behaviour); the
// results now carry "steps" themselves.
TEST(DisturbanceRejection, ResultsCanBePassedStraightToTableOne) {
  const nlohmann::json j = app::tableOneResults(report(), test::robotConfig());
  ASSERT_TRUE(j.contains("steps"));  // checked first: calling tableOneMarkdown without it is UB
  EXPECT_NE(app::tableOneMarkdown(j).find("40 ticks"), std::string::npos);
}

// Table I with the shipped model on the small fixed dataset (its unstable test rows, 300 ticks):
// latent-AM succeeds almost always (100 % at margin 0 and 91 % at 31 % on the full experiment),
// input-AM far less (14 % and 0 %), the intervals apart. A model that cannot steer, or an
// evaluation that counts every episode as a success, fails here.
TEST(DisturbanceRejection, TableOneOutcomesWithTheShippedModel) {
  const TrainedModel model = readModel(std::string(LATENTWALK_SOURCE_DIR) + "/assets/models/anymal_c.lwmodel", test::robotConfig().hash);
  DisturbanceOptions o;
  o.episodes = std::min(60, unstableTestRows());
  o.kpca_landmarks = 100;
  o.keep_trajectories = false;
  ASSERT_GE(o.episodes, 40);
  const DisturbanceReport r = runDisturbanceRejection(model, test::robotModel(), test::robotConfig(), test::smallDataset(), o);
  auto successes = [](const MethodRun& run, int margin) {
    int k = 0;
    for (const EpisodeOutcome& e : run.outcomes) k += e.success_by_margin[std::size_t(margin)];
    return k;
  };
  const int n = o.episodes;
  const WilsonInterval latent0 = wilsonInterval(successes(r.latent_am, 0), n), input0 = wilsonInterval(successes(r.input_am, 0), n);
  const WilsonInterval latent31 = wilsonInterval(successes(r.latent_am, 5), n), input31 = wilsonInterval(successes(r.input_am, 5), n);
  EXPECT_GE(latent0.p, 0.9) << successes(r.latent_am, 0) << " of " << n;
  EXPECT_GE(latent31.p, 0.7) << successes(r.latent_am, 5) << " of " << n;
  EXPECT_LT(input0.hi, latent0.lo) << "input-AM " << input0.p << ", latent-AM " << latent0.p;
  EXPECT_LT(input31.hi, latent31.lo) << "input-AM " << input31.p << ", latent-AM " << latent31.p;
  // Latent-AM's steps stay under the 12 rad/s joint speed limit.
  double fastest = 0;
  for (const EpisodeOutcome& e : r.latent_am.outcomes) fastest = std::max(fastest, e.max_joint_velocity);
  EXPECT_LT(fastest, 12.0);
}

}  // namespace lw
