// The settings tables (planner/util/settings.h) and their front-end forms (app/common/settings_io.h):
// every table's defaults lie in its ranges, keys and flags are unique, a value out of range is
// refused naming its key, and the flags parse into the options they are bound to.
#include <gtest/gtest.h>

#include <set>

#include "activation_maximisation.h"
#include "feedback_controllers.h"
#include "settings_io.h"
#include "tracking_schedule.h"

namespace lw {
namespace {
template <class Options>
void expectSound(const std::vector<Setting<Options>>& table, const Options& defaults, const char* group) {
  EXPECT_NO_THROW(checkSettings(table, defaults, group)) << group << ": the defaults lie in their ranges";
  std::set<std::string> keys, flags;
  for (const Setting<Options>& s : table) {
    EXPECT_TRUE(keys.insert(s.key).second) << group << ": key " << s.key << " twice";
    if (*s.flag) {
      EXPECT_TRUE(flags.insert(app::settingKeyword(s.flag)).second) << group << ": flag " << s.flag << " twice";
    }
    EXPECT_GT(std::string(s.doc).size(), 10u) << s.key;
    if (!isSwitch(s)) {
      EXPECT_LT(s.min, s.max) << s.key;
    }
  }
}
}  // namespace

TEST(Settings, EveryTableIsSound) {
  expectSound(amSettings(), AmOptions{}, "AM");
  expectSound(stanceTrackingSettings(), StanceTrackingGains{}, "stance tracking");
  expectSound(feedbackSettings(), FeedbackOptions{}, "push controller");
}

TEST(Settings, AValueOutOfRangeIsRefusedNamingIt) {
  AmOptions o;
  o.stop_probability = 1.5;
  try {
    checkSettings(amSettings(), o, "AM");
    ADD_FAILURE() << "stop_probability 1.5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "AM: stop_probability must be in [0, 1], not 1.5");
  }
  o = AmOptions{};
  o.ticks = -1;
  EXPECT_THROW(checkSettings(amSettings(), o, "AM"), std::invalid_argument);
  o.ticks = 0;  // the start alone
  EXPECT_NO_THROW(checkSettings(amSettings(), o, "AM"));
  o.stop_probability = -0.5;
  EXPECT_THROW(checkSettings(amSettings(), o, "AM"), std::invalid_argument) << "below 0 is the front ends' to map to 0";
  StanceTrackingGains g;
  g.min_normal_load = 0.3;
  EXPECT_THROW(checkStanceTrackingGains(g), std::invalid_argument);
}

TEST(Settings, KeywordsAreTheFlagsInSnakeCase) {
  EXPECT_EQ(app::settingKeyword("--base-kp"), "base_kp");
  EXPECT_EQ(app::settingKeyword("--least-load-counts-pd,!--no-least-load-counts-pd"), "least_load_counts_pd");
  EXPECT_EQ(app::settingKeyword(""), "");
}

TEST(Settings, FlagsParseIntoTheOptionsAndCheckTheirRanges) {
  AmOptions o;
  CLI::App cli("test");
  app::addSettingFlags(cli, amSettings(), o);
  cli.parse("--steps 40 --step 0.5", false);
  EXPECT_EQ(o.ticks, 40);
  EXPECT_DOUBLE_EQ(o.step, 0.5);
  EXPECT_EQ(o.offset_ramp_ticks, AmOptions{}.offset_ramp_ticks);
  AmOptions p;
  CLI::App strict("test");
  app::addSettingFlags(strict, amSettings(), p);
  EXPECT_THROW(strict.parse("--stop 2", false), CLI::ValidationError);
  // A switch of the stance tracker's table is a flag pair.
  StanceTrackingGains g;
  CLI::App stance("test");
  app::addSettingFlags(stance, stanceTrackingSettings(), g);
  stance.parse("--no-least-load-counts-pd", false);
  EXPECT_FALSE(g.least_load_counts_pd);
}

TEST(Settings, TheJsonRecordHoldsEverySetting) {
  AmOptions o;
  o.step = 0.02;
  nlohmann::json j;
  app::addSettingsJson(j, amSettings(), o);
  EXPECT_EQ(j.size(), amSettings().size());
  EXPECT_DOUBLE_EQ(j["step"].get<double>(), 0.02);
  EXPECT_EQ(j["ticks"].get<int>(), o.ticks);
}

}  // namespace lw
