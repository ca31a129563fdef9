// The posture tracker's steps (planner/closed_loop/posture_tracker.h): with no push, a step the
// controller asks for sheds the foot's load, lifts it, lands it where asked and stands on four
// feet again, in both engines and for every leg, the other feet holding still; a step is refused
// while another swings or with a foot already up.
#include <gtest/gtest.h>

#include "contact_estimate.h"
#include "contact_tracker.h"
#include "posture_tracker.h"
#include "push_recovery.h"
#include "sampling.h"
#include "self_collision.h"
#include "test_support.h"

namespace lw {
namespace {

struct StepRun {
  double lowest_base_m = 1e9, highest_foot_m = 0, other_feet_slip_m = 0;
  Eigen::Vector3d landed = Eigen::Vector3d::Zero(), landing = Eigen::Vector3d::Zero();
  ContactSet final_standing{};
  bool started = false;
};

// Stands 0.3 s on the nominal stance, asks `leg` to step 6 cm forward, runs 1.2 s more.
StepRun runOneStep(PhysicsEngineKind kind, int leg) {
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const Snapshot s = test::nominalStance();
  const auto engine = makePhysicsEngine(kind, model, config);
  engine->setState(s.q, baseOnGround(model, s));
  PostureTracker tracker(model, config, postureTrackingGainsFor(config));
  ContactTracker contacts(model.foot_radius, config.tracking.contact_on_n, config.tracking.contact_off_n);
  MeasuredState m = engine->state();
  contacts.reset(m);
  const PushOptions push_defaults;
  ContactEstimate estimate(model.foot_radius, push_defaults.contact_debounce_s, push_defaults.lift_height_m);
  estimate.reset(s.contact);
  StepRun run;
  FootPositions stood = m.feet_in_world;
  const double dt = 1e-3;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * dt;
    if (k % 5 == 0) {
      if (k == 300) {
        stood = m.feet_in_world;
        run.landing = m.feet_in_world.col(leg) + Eigen::Vector3d(0.06, 0, 0);
        run.started = tracker.startSwing(leg, t, run.landing);
      }
      tracker.setTarget(s.q, k < 300 ? s.contact : estimate.contact(), m, t);
    }
    engine->stepTorques(tracker.torques(m));
    m = engine->state();
    contacts.update(m, [](int, double) {});
    estimate.update(contacts.contact(), m.feet_in_world, dt);
    if (k < 300) continue;
    run.lowest_base_m = std::min(run.lowest_base_m, m.base_in_world.translation().z());
    run.highest_foot_m = std::max(run.highest_foot_m, m.feet_in_world(2, leg) - model.foot_radius);
    for (int other = 0; other < kLegs; ++other)
      if (other != leg) run.other_feet_slip_m = std::max(run.other_feet_slip_m, (m.feet_in_world.col(other) - stood.col(other)).head<2>().norm());
  }
  run.landed = m.feet_in_world.col(leg);
  run.final_standing = tracker.standing();
  return run;
}

class PostureTrackerSteps : public ::testing::TestWithParam<PhysicsEngineKind> {};
std::string postureTrackerEngineName(const ::testing::TestParamInfo<PhysicsEngineKind>& info) { return engineName(info.param); }

}  // namespace

TEST_P(PostureTrackerSteps, EveryLegStepsWhereAskedAndTheRobotStandsOnFourFeetAgain) {
  const RobotConfig& config = test::robotConfig();
  for (int leg = 0; leg < kLegs; ++leg) {
    const StepRun run = runOneStep(GetParam(), leg);
    ASSERT_TRUE(run.started) << kLegNames[leg];
    EXPECT_GT(run.lowest_base_m, config.tracking.fall_height_m) << kLegNames[leg];
    EXPECT_GT(run.highest_foot_m, 0.04) << kLegNames[leg] << ": the foot did not lift";
    EXPECT_LT((run.landed - run.landing).head<2>().norm(), 0.02) << kLegNames[leg] << " landed at " << run.landed.transpose();
    EXPECT_LT(run.other_feet_slip_m, 0.01) << kLegNames[leg];
    for (int other = 0; other < kLegs; ++other) EXPECT_TRUE(run.final_standing[std::size_t(other)]) << kLegNames[leg] << " / " << kLegNames[other];
  }
}

INSTANTIATE_TEST_SUITE_P(PostureTracker, PostureTrackerSteps, ::testing::Values(PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco),
                         postureTrackerEngineName);

TEST(PostureTracker, RefusesAStepWhileAnotherSwingsOrAFootIsUp) {
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const Snapshot s = test::nominalStance();
  const auto engine = makePhysicsEngine(PhysicsEngineKind::Bullet, model, config);
  engine->setState(s.q, baseOnGround(model, s));
  PostureTracker tracker(model, config, postureTrackingGainsFor(config));
  EXPECT_FALSE(tracker.startSwing(0, 0)) << "before the first target";
  const MeasuredState m = engine->state();
  tracker.setTarget(s.q, s.contact, m, 0);
  EXPECT_FALSE(tracker.startSwing(-1, 0));
  EXPECT_FALSE(tracker.startSwing(kLegs, 0));
  EXPECT_TRUE(tracker.startSwing(1, 0));
  EXPECT_TRUE(tracker.swinging(1));
  EXPECT_FALSE(tracker.startSwing(2, 0)) << "another leg swings";
  // Past the shift, the swinging leg is out of the standing set whatever the contacts say.
  tracker.setTarget(s.q, s.contact, m, 0.2);
  EXPECT_FALSE(tracker.standing()[1]);
  ContactSet three = s.contact;
  three[3] = false;
  PostureTracker other(model, config, postureTrackingGainsFor(config));
  other.setTarget(s.q, three, m, 0);
  EXPECT_FALSE(other.startSwing(0, 0)) << "a foot is already up";
}

}  // namespace lw
