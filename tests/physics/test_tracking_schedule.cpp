// The stance tracker's schedule on its own (tracking_schedule.h): which plan feet stand when,
// the load share's ramps, each swing's progress and the smoothed base, on small synthetic plans
// built from the nominal stance.
#include <gtest/gtest.h>

#include <set>
#include <variant>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "test_support.h"
#include "tracking_schedule.h"

namespace lw {
namespace {

constexpr int kTicks = 100;
constexpr int kLiftTick = 40, kTouchTick = 60;  // LF in the air in [40, 60)

// The nominal stance held for kTicks at 200 Hz, LF's contact flag off in [kLiftTick, kTouchTick).
// With `rise_ticks` > 0 the plan's LF foot rises 3 mm a tick over the ticks just before the lift
// and swings 4 cm up.
Trajectory oneStepPlan(int rise_ticks = 0) {
  const Snapshot nominal = test::nominalStance();
  FootPositions feet;
  forwardKinematics(test::robotModel(), nominal.q, feet);
  Trajectory plan;
  for (int k = 0; k < kTicks; ++k) {
    TrajectoryTick tick;
    tick.tick = k;
    tick.time = k / 200.0;
    tick.state = nominal;
    tick.state.contact[LF] = !(k >= kLiftTick && k < kTouchTick);
    const int before_lift = kLiftTick - k;
    const bool rising = before_lift >= 1 && before_lift <= rise_ticks, swinging = rise_ticks > 0 && !tick.state.contact[LF];
    if (rising || swinging) {
      FootPositions raised = feet;
      raised(2, LF) += rising ? 0.003 * (rise_ticks - before_lift + 1) : 0.04;
      const auto q = inverseKinematics(test::robotModel(), raised);
      EXPECT_TRUE(q.has_value());
      if (q) tick.state.q = *q;
    }
    plan.ticks.push_back(tick);
  }
  return plan;
}

// Gains for oneStepPlan() without a rise: its LF "swings" on the ground, which the touch-down
// search would read as standing early.
StanceTrackingGains flatSwingGains() {
  StanceTrackingGains gains;
  gains.touchdown_search_ticks = 0;
  return gains;
}

TEST(TrackingSchedule, StandsWhereThePlanSaysWhenNoFootRisesEarly) {
  const TrackingSchedule s = trackingSchedule(test::robotModel(), oneStepPlan(), flatSwingGains());
  ASSERT_EQ(s.standing.size(), std::size_t(kTicks));
  for (int k = 0; k < kTicks; ++k) {
    EXPECT_EQ(s.standing[std::size_t(k)][LF], !(k >= kLiftTick && k < kTouchTick)) << "tick " << k;
    for (int leg : {RF, LH, RH}) EXPECT_TRUE(s.standing[std::size_t(k)][std::size_t(leg)]);
  }
  for (int k = 0; k < kTicks; ++k)
    for (int leg = 0; leg < kLegs; ++leg) EXPECT_NEAR(s.plan_height[std::size_t(k)][std::size_t(leg)], 0.0, 1e-6);
}

TEST(TrackingSchedule, AFootRisingBeforeItsLiftStopsStandingWhereItStartsToRise) {
  StanceTrackingGains gains;
  gains.standing_height_m = 0.002;
  const TrackingSchedule s = trackingSchedule(test::robotModel(), oneStepPlan(6), gains);
  // Rising 3 mm a tick from tick 34: above standing_height_m (2 mm) from tick 34 on.
  for (int k = 30; k < kLiftTick; ++k) EXPECT_EQ(bool(s.standing[std::size_t(k)][LF]), k < kLiftTick - 6) << "tick " << k;
  // A shorter search stops where it is told.
  gains.lift_search_ticks = 2;
  const TrackingSchedule short_search = trackingSchedule(test::robotModel(), oneStepPlan(6), gains);
  for (int k = 30; k < kLiftTick; ++k) EXPECT_EQ(bool(short_search.standing[std::size_t(k)][LF]), k < kLiftTick - 2) << "tick " << k;
}

TEST(TrackingSchedule, AFootHoveringBeforeItsTouchDownStandsFromWhereItComesNear) {
  // LF swings 4 cm up and hangs 6 mm above the others' ground over the 8 ticks before its flag.
  constexpr int kHover = 8;
  Trajectory plan = oneStepPlan();
  FootPositions feet;
  forwardKinematics(test::robotModel(), plan.ticks.front().state.q, feet);
  for (int k = kLiftTick; k < kTouchTick; ++k) {
    FootPositions raised = feet;
    raised(2, LF) += k >= kTouchTick - kHover ? 0.006 : 0.04;
    const auto q = inverseKinematics(test::robotModel(), raised);
    ASSERT_TRUE(q.has_value());
    plan.ticks[std::size_t(k)].state.q = *q;
  }
  const auto standing_from = [&](int search, double height) {
    StanceTrackingGains gains;
    gains.touchdown_search_ticks = search;
    gains.touchdown_height_m = height;
    const TrackingSchedule s = trackingSchedule(test::robotModel(), plan, gains);
    int first = kTouchTick;
    while (first > kLiftTick && s.standing[std::size_t(first - 1)][LF]) --first;
    for (int k = first; k < kTicks; ++k) EXPECT_TRUE(s.standing[std::size_t(k)][LF]) << "tick " << k;
    return first;
  };
  EXPECT_EQ(standing_from(0, 0.008), kTouchTick) << "no search: at the flag";
  EXPECT_EQ(standing_from(60, 0.008), kTouchTick - kHover) << "from where it hangs within 8 mm";
  EXPECT_EQ(standing_from(3, 0.008), kTouchTick - 3) << "no further back than the search";
  EXPECT_EQ(standing_from(60, 0.004), kTouchTick) << "6 mm up is not within 4 mm";
  StanceTrackingGains bad;
  bad.touchdown_height_m = -0.001;
  EXPECT_THROW(checkStanceTrackingGains(bad), std::invalid_argument);
}

TEST(TrackingSchedule, TheLoadShareRampsAfterTouchDownAndBeforeLiftOff) {
  StanceTrackingGains gains = flatSwingGains();
  gains.load_ramp_ticks = 10;
  const TrackingSchedule s = trackingSchedule(test::robotModel(), oneStepPlan(), gains);
  EXPECT_DOUBLE_EQ(s.load_share[0][LF], 1.0) << "the first stance counts as long";
  for (int k = 0; k < kTicks; ++k) {
    const double share = s.load_share[std::size_t(k)][LF];
    if (k >= kLiftTick && k < kTouchTick) EXPECT_EQ(share, 0.0) << "in the air at " << k;
    else if (k >= kLiftTick - 10 && k < kLiftTick) EXPECT_NEAR(share, (kLiftTick - k) / 10.0, 1e-12) << "shedding at " << k;
    else if (k >= kTouchTick && k < kTouchTick + 10) EXPECT_NEAR(share, (k - kTouchTick + 1) / 10.0, 1e-12) << "taking up at " << k;
    else EXPECT_EQ(share, 1.0) << k;
    EXPECT_EQ(s.load_share[std::size_t(k)][RH], 1.0);
  }
}

TEST(TrackingSchedule, SwingProgressRisesThroughEachSwingAndIsZeroStanding) {
  const TrackingSchedule s = trackingSchedule(test::robotModel(), oneStepPlan(), flatSwingGains());
  const int swing = kTouchTick - kLiftTick;
  for (int k = 0; k < kTicks; ++k) {
    const double p = s.swing_progress[std::size_t(k)][LF];
    if (k >= kLiftTick && k < kTouchTick) EXPECT_NEAR(p, double(k - kLiftTick + 1) / (swing + 1), 1e-12);
    else EXPECT_EQ(p, 0.0);
    EXPECT_EQ(s.swing_progress[std::size_t(k)][RF], 0.0);
  }
}

TEST(TrackingSchedule, TheSmoothedBaseIsACentredMeanOverTheGroundUnderTheStandingFeet) {
  Trajectory plan = oneStepPlan();
  // The plan's base steps 20 mm forward at tick 50, and its whole world is 5 cm up (feet too).
  for (auto& tick : plan.ticks) {
    tick.state.base_position_in_world.z() += 0.05;
    if (tick.tick >= 50) tick.state.base_position_in_world.x() += 0.02;
  }
  StanceTrackingGains gains;
  gains.base_smoothing_ticks = 5;
  const TrackingSchedule s = trackingSchedule(test::robotModel(), plan, gains);
  const double x0 = plan.ticks.front().state.base_position_in_world.x();
  // The plan's ground: its standing feet's mean height in its world, less the foot radius.
  const Snapshot nominal = test::nominalStance();
  FootPositions feet;
  forwardKinematics(test::robotModel(), nominal.q, feet);
  double ground = 0;
  for (int leg = 0; leg < kLegs; ++leg) ground += (nominal.base_orientation_in_world * Eigen::Vector3d(feet.col(leg))).z() / kLegs;
  const double height_over_ground = -ground + test::robotModel().foot_radius;
  for (int k = 0; k < kTicks; ++k) {
    const Eigen::Isometry3d& b = s.smoothed_base[std::size_t(k)];
    // Ticks 50..k+5 of the 11 in the window carry the step.
    const int stepped = std::clamp(k + 5 - 50 + 1, 0, 11);
    EXPECT_NEAR(b.translation().x(), x0 + 0.02 * stepped / 11.0, 1e-9) << "tick " << k;
    EXPECT_NEAR(b.translation().z(), height_over_ground, 1e-6) << "the height is over the plan's own ground";
    EXPECT_TRUE(b.linear().isApprox(plan.ticks[std::size_t(k)].state.base_orientation_in_world.toRotationMatrix(), 1e-9));
  }
}

TEST(TrackingSchedule, GainsOutOfRangeAreRefusedByName) {
  StanceTrackingGains gains;
  gains.foot_placement_gain = 1.5;
  try {
    checkStanceTrackingGains(gains);
    FAIL() << "a placement gain of 1.5 passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("foot_placement_gain must be in [0, 1], not 1.5"), std::string::npos) << e.what();
  }
  gains = StanceTrackingGains{};
  gains.load_ramp_ticks = 0;
  EXPECT_THROW(checkStanceTrackingGains(gains), std::invalid_argument);
  EXPECT_NO_THROW(checkStanceTrackingGains(StanceTrackingGains{}));
  EXPECT_THROW(trackingSchedule(test::robotModel(), Trajectory{}, StanceTrackingGains{}), std::invalid_argument);
}

TEST(TrackingSchedule, EverySettingOfTheTableIsCheckedAgainstItsOwnRange) {
  std::set<std::string> keys;
  for (const StanceTrackingSetting& setting : stanceTrackingSettings()) {
    SCOPED_TRACE(setting.key);
    EXPECT_TRUE(keys.insert(setting.key).second) << "declared twice";
    StanceTrackingGains gains;
    if (const auto* d = std::get_if<double StanceTrackingGains::*>(&setting.field)) {
      EXPECT_GE(gains.**d, setting.min) << "the default is out of its own range";
      EXPECT_LE(gains.**d, setting.max);
      gains.**d = setting.max * 1.5 + 1;
    } else if (const auto* i = std::get_if<int StanceTrackingGains::*>(&setting.field)) {
      EXPECT_GE(gains.**i, setting.min);
      EXPECT_LE(gains.**i, setting.max);
      gains.**i = int(setting.max) + 1;
    } else {
      continue;  // a switch has no range
    }
    try {
      checkStanceTrackingGains(gains);
      FAIL() << "a value past the range passed";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(setting.key), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(keys.size(), 27u) << "StanceTrackingGains' settings less its standing-leg PD";
}

}  // namespace
}  // namespace lw
