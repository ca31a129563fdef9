// RobotConfig: the asset's values, validation errors and the value-only hash.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include <fstream>
#include <sstream>

#include "robot_config.h"
#include "test_support.h"

namespace lw {
namespace {
std::string assetText() {
  std::ifstream in(robotConfigPath(app::assetsDirectory(), kDefaultRobot));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in anymal_c.json";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}
}  // namespace

TEST(RobotConfig, LoadsAssetValues) {
  const RobotConfig c = loadRobotConfig(robotConfigPath(app::assetsDirectory(), kDefaultRobot));
  EXPECT_DOUBLE_EQ(c.friction_coefficient, 0.5);
  EXPECT_EQ(c.torque_limits_nm, (std::array<double, 3>{80.0, 80.0, 80.0}));
  EXPECT_EQ(c.name, "anymal_c");
  EXPECT_EQ(c.naming.jointName(2, 2), "LH_KFE");
  EXPECT_EQ(c.naming.footName(3), "RH_FOOT");
  EXPECT_EQ(c.kfe_sign, (std::array<double, 2>{-1.0, 1.0}));
  EXPECT_DOUBLE_EQ(c.velocity_limit_paper, 12.0);
  EXPECT_DOUBLE_EQ(c.velocity_limit_urdf, 7.5);
  EXPECT_DOUBLE_EQ(c.gravity, 9.81);
  EXPECT_EQ(c.urdf_relative_path, "urdf/anymal.urdf");
  EXPECT_EQ(c.hfe_limits, (std::array<double, 2>{-1.5, 1.5}));
  EXPECT_EQ(c.swing_heights, (std::vector<double>{0.0, 0.04, 0.08, 0.12}));
  EXPECT_EQ(c.hash, test::robotConfig().hash);
  EXPECT_NE(c.hash, 0u);
}

TEST(RobotConfig, RejectsBadValuesAndBadJson) {
  const std::string text = assetText();
  EXPECT_NO_THROW(parseRobotConfig(text, "asset"));
  const std::string negative =
      replaced(text, "\"friction_coefficient\": {\"value\": 0.5", "\"friction_coefficient\": {\"value\": -1");
  try {
    parseRobotConfig(negative, "neg.json");
    ADD_FAILURE() << "friction -1 accepted";
  } catch (const RobotConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("friction_coefficient"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseRobotConfig(text.substr(0, text.size() / 2), "cut"), RobotConfigError);
  EXPECT_THROW(parseRobotConfig("{ \"format_version\": 1, ", "broken"), RobotConfigError);
  EXPECT_THROW(parseRobotConfig(replaced(text, "\"format_version\": 2", "\"format_version\": 1"), "v1"), RobotConfigError);
  EXPECT_THROW(parseRobotConfig(replaced(text, "[-1.5, 1.5]", "[1.5, -1.5]"), "range"), RobotConfigError);
  EXPECT_THROW(loadRobotConfig("/nonexistent_dir/robot_config.json"), RobotConfigError);
}

TEST(RobotConfig, HashFollowsValuesOnly) {
  const std::string text = assetText();
  const std::uint64_t h = parseRobotConfig(text, "a").hash;
  EXPECT_EQ(parseRobotConfig(text, "b").hash, h);
  EXPECT_NE(parseRobotConfig(replaced(text, "\"KFE\": {\"value\": 80.0", "\"KFE\": {\"value\": 81.0"), "t").hash, h);
  EXPECT_NE(parseRobotConfig(replaced(text, "\"friction_coefficient\": {\"value\": 0.5", "\"friction_coefficient\": {\"value\": 0.6"), "f").hash, h);
  // A comment ("source") changes nothing the robot does.
  EXPECT_EQ(parseRobotConfig(replaced(text, "standard gravity", "gravity"), "s").hash, h);
}
}  // namespace lw

namespace lw {
// Regression (found by fuzz_robot_config): a number too large for a double made nlohmann-json
// throw out_of_range, which escaped as an uncaught exception.
TEST(RobotConfig, HugeNumberIsAnErrorNotACrash) {
  std::ifstream in(std::string(LATENTWALK_SOURCE_DIR) + "/tests/regression/robot_config_huge_number.json", std::ios::binary);
  ASSERT_TRUE(in);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THROW(parseRobotConfig(text, "regression"), RobotConfigError);
  EXPECT_THROW(parseRobotConfig("1e999999", "regression"), RobotConfigError);
}
}  // namespace lw
