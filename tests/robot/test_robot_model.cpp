// RobotModel: masses, body and joint names, and the practical joint limits of the config.
#include <gtest/gtest.h>

#include "test_support.h"

namespace lw {
TEST(RobotModel, TotalMassIsTheUrdfSum) {
  const RobotModel& m = test::robotModel();
  EXPECT_NEAR(m.total_mass, 52.1348, 1e-3);
  double sum = 0;
  for (double b : m.body_mass) sum += b;
  EXPECT_NEAR(sum, m.total_mass, 1e-12);
}

TEST(RobotModel, ThirteenBodiesNamed) {
  const std::array<std::string, kBodies> expected{"base",     "LF_HIP",   "LF_THIGH", "LF_SHANK", "RF_HIP",
                                                  "RF_THIGH", "RF_SHANK", "LH_HIP",   "LH_THIGH", "LH_SHANK",
                                                  "RH_HIP",   "RH_THIGH", "RH_SHANK"};
  const RobotModel& m = test::robotModel();
  for (int b = 0; b < kBodies; ++b) EXPECT_EQ(m.body_names[b], expected[b]) << "body " << b;
}

TEST(RobotModel, TwelveJointsInLegOrder) {
  const std::array<const char*, kJoints> expected{"LF_HAA", "LF_HFE", "LF_KFE", "RF_HAA", "RF_HFE", "RF_KFE",
                                                  "LH_HAA", "LH_HFE", "LH_KFE", "RH_HAA", "RH_HFE", "RH_KFE"};
  const RobotModel& m = test::robotModel();
  for (int j = 0; j < kJoints; ++j) {
    EXPECT_EQ(m.joints[j].name, expected[j]);
    EXPECT_EQ(jointName(j), expected[j]);
    EXPECT_DOUBLE_EQ(m.joints[j].urdf_effort, 80.0);
    EXPECT_DOUBLE_EQ(m.joints[j].urdf_velocity, 7.5);
  }
}

TEST(RobotModel, PracticalLimitsFromConfig) {
  // anymal_c.json: HAA [-0.6, 0.6] intersected with the URDF's (LF/LH -0.72..0.49, RF/RH
  // -0.49..0.72); HFE [-1.5, 1.5]; |KFE| in [0.1, 2.7], KFE < 0 at the front, > 0 at the hind.
  const RobotModel& m = test::robotModel();
  const double haa[kLegs][2] = {{-0.6, 0.49}, {-0.49, 0.6}, {-0.6, 0.49}, {-0.49, 0.6}};
  const double kfe[kLegs][2] = {{-2.7, -0.1}, {-2.7, -0.1}, {0.1, 2.7}, {0.1, 2.7}};
  for (int leg = 0; leg < kLegs; ++leg) {
    const int j = kJointsPerLeg * leg;
    EXPECT_DOUBLE_EQ(m.lower_limit[j], haa[leg][0]) << kLegNames[leg];
    EXPECT_DOUBLE_EQ(m.upper_limit[j], haa[leg][1]) << kLegNames[leg];
    EXPECT_DOUBLE_EQ(m.lower_limit[j + 1], -1.5);
    EXPECT_DOUBLE_EQ(m.upper_limit[j + 1], 1.5);
    EXPECT_DOUBLE_EQ(m.lower_limit[j + 2], kfe[leg][0]) << kLegNames[leg];
    EXPECT_DOUBLE_EQ(m.upper_limit[j + 2], kfe[leg][1]) << kLegNames[leg];
  }
  EXPECT_DOUBLE_EQ(m.foot_radius, 0.03);
}
}  // namespace lw
