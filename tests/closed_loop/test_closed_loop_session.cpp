// The closed-loop session (planner/closed_loop/closed_loop_session.h) the push experiment and the
// studio's live physics run on: a controller keeps the robot standing and limp joints let it
// fall; controllers swap live; a torque on the base (the studio's pull off the CoM) turns it; a
// steady pull below friction is held and the robot leans back when it stops.
#include <gtest/gtest.h>

#include "closed_loop_session.h"
#include "model_file.h"
#include "push_recovery.h"
#include "test_support.h"

namespace lw {
namespace {

const TrainedModel& sessionModel() {
  static const TrainedModel model = readModel(std::string(LATENTWALK_SOURCE_DIR) + "/assets/models/anymal_c.lwmodel", test::robotConfig().hash);
  return model;
}

ControllerContext sessionContext() { return {test::robotModel(), test::robotConfig(), &sessionModel(), nullptr}; }

PushOptions sessionOptions() {
  PushOptions o;
  o.settle_s = 0.3;
  return o;
}

double yawOf(const MeasuredState& m) { return std::atan2(m.base_in_world.linear()(1, 0), m.base_in_world.linear()(0, 0)); }

class SessionEngines : public ::testing::TestWithParam<PhysicsEngineKind> {};
std::string sessionEngineName(const ::testing::TestParamInfo<PhysicsEngineKind>& info) { return engineName(info.param); }

}  // namespace

TEST_P(SessionEngines, AControllerKeepsItStandingAndLimpJointsLetItFall) {
  const ControllerContext context = sessionContext();
  const PushOptions o = sessionOptions();
  ClosedLoopSession held(context, GetParam(), o);
  held.settle(test::nominalStance(), "latent_am");
  ClosedLoopSession limp(context, GetParam(), o);
  limp.settle(test::nominalStance(), "hold");
  limp.setController("off");
  EXPECT_EQ(limp.controller(), "off");
  int ticks = 0;
  for (int k = 0; k < 2000; ++k) {
    ticks += held.step(Eigen::Vector3d::Zero()) ? 1 : 0;
    limp.step(Eigen::Vector3d::Zero());
  }
  EXPECT_EQ(ticks, 400) << "200 Hz over 2 s";
  EXPECT_NEAR(held.time(), 2.0, 1e-9);
  EXPECT_FALSE(held.fell());
  EXPECT_TRUE(held.lastTick().judged_stable);
  EXPECT_TRUE(limp.fell());
  EXPECT_THROW(held.setController("teleport"), std::invalid_argument);
  EXPECT_EQ(held.controller(), "latent_am") << "a refused controller leaves the one that runs";
}

TEST_P(SessionEngines, ATorqueOnTheBaseTurnsItAndAPullIsHeldBelowFriction) {
  const ControllerContext context = sessionContext();
  const PushOptions o = sessionOptions();
  ClosedLoopSession turned(context, GetParam(), o), pulled(context, GetParam(), o);
  turned.settle(test::nominalStance(), "hold");
  pulled.settle(test::nominalStance(), "hold");
  const double yaw0 = yawOf(turned.measured()), y0 = pulled.measured().base_in_world.translation().y();
  // 0.2 s of 150 N m about the vertical, and 100 N sideways (a fifth of what friction holds).
  for (int k = 0; k < 200; ++k) {
    turned.step(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 150));
    pulled.step(Eigen::Vector3d(0, 100, 0));
  }
  EXPECT_GT(yawOf(turned.measured()) - yaw0, 0.005) << "the torque did not turn the base";
  const double leaned = pulled.measured().base_in_world.translation().y() - y0;
  EXPECT_GT(leaned, 0.001) << "the pull did not move the base";
  EXPECT_LT(pulled.slipMax(), 0.005);
  for (int k = 0; k < 1000; ++k) pulled.step(Eigen::Vector3d::Zero());
  EXPECT_LT(std::abs(pulled.measured().base_in_world.translation().y() - y0), std::abs(leaned)) << "it did not come back";
  EXPECT_FALSE(pulled.fell());
}

INSTANTIATE_TEST_SUITE_P(ClosedLoopSession, SessionEngines, ::testing::Values(PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco),
                         sessionEngineName);

}  // namespace lw
