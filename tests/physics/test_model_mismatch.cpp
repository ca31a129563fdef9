// Model mismatch (model_mismatch.h): the draws are deterministic and in range, and each engine
// really simulates them: the drawn masses weigh what they should, and a loaded robot slides once
// pushed past mu m g at the drawn friction and holds below it. The latency buffer delays.
#include <gtest/gtest.h>

#include "model_mismatch.h"
#include "physics_simulation.h"
#include "sampling.h"
#include "self_collision.h"
#include "test_support.h"

namespace lw {
namespace {

// The seed of the first draw with its friction in [lo, hi].
std::uint64_t seedWithFriction(double lo, double hi) {
  for (std::uint64_t seed = 1; seed < 1000; ++seed) {
    const double mu = drawModelMismatch(seed).friction_coefficient;
    if (mu >= lo && mu <= hi) return seed;
  }
  ADD_FAILURE() << "no draw has friction in [" << lo << ", " << hi << "]";
  return 1;
}

// How far the feet slide in the last 0.4 s of 0.8 s of a steady horizontal force on the base (a
// share of mu m g), the pose held by stiff joint PD: the first moments, in which the legs give
// and the foot spheres roll a few millimetres, are left out.
double slideUnderForce(PhysicsEngineKind kind, const ModelMismatch& mismatch, double share_of_friction) {
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const Snapshot s = test::nominalStance();
  auto engine = makeMismatchedEngine(kind, model, config, mismatch, 1e-3);
  engine->setState(s.q, baseOnGround(model, s));
  const JointPdGains stiff{2000, 20};
  for (int k = 0; k < 300; ++k) engine->step(s.q, JointVector::Zero(), JointVector::Zero(), stiff);
  const double force = share_of_friction * mismatch.friction_coefficient * engine->totalMass() * config.gravity;
  engine->setBaseForce(Eigen::Vector3d(force, 0, 0));
  for (int k = 0; k < 400; ++k) engine->step(s.q, JointVector::Zero(), JointVector::Zero(), stiff);
  const FootPositions before = engine->state().feet_in_world;
  for (int k = 0; k < 400; ++k) engine->step(s.q, JointVector::Zero(), JointVector::Zero(), stiff);
  return (engine->state().feet_in_world - before).row(0).mean();
}

class MismatchEngines : public ::testing::TestWithParam<PhysicsEngineKind> {};
std::string mismatchEngineName(const ::testing::TestParamInfo<PhysicsEngineKind>& info) { return engineName(info.param); }

}  // namespace

TEST(ModelMismatch, DrawsAreDeterministicAndInRange) {
  const ModelMismatch a = drawModelMismatch(7), b = drawModelMismatch(7), c = drawModelMismatch(8);
  EXPECT_EQ(a.friction_coefficient, b.friction_coefficient);
  EXPECT_EQ(a.motor_strength, b.motor_strength);
  EXPECT_NE(a.friction_coefficient, c.friction_coefficient);
  double friction_lo = 1, friction_hi = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const ModelMismatch m = drawModelMismatch(seed);
    friction_lo = std::min(friction_lo, m.friction_coefficient), friction_hi = std::max(friction_hi, m.friction_coefficient);
    EXPECT_GE(m.friction_coefficient, 0.4);
    EXPECT_LE(m.friction_coefficient, 1.0);
    for (int body = 0; body < kBodies; ++body) {
      EXPECT_GE(m.mass_scale[std::size_t(body)], 0.85);
      EXPECT_LE(m.mass_scale[std::size_t(body)], 1.15);
      EXPECT_LE(m.com_shift[std::size_t(body)].cwiseAbs().maxCoeff(), 0.01);
    }
    EXPECT_GE(m.motor_strength.minCoeff(), 0.9);
    EXPECT_LE(m.motor_strength.maxCoeff(), 1.1);
  }
  EXPECT_LT(friction_lo, 0.45);  // the draws cover the range
  EXPECT_GT(friction_hi, 0.95);
  const RobotModel changed = mismatchedModel(test::robotModel(), a);
  double sum = 0;
  for (int body = 0; body < kBodies; ++body) sum += test::robotModel().body_mass[std::size_t(body)] * a.mass_scale[std::size_t(body)];
  EXPECT_NEAR(changed.total_mass, sum, 1e-12);
  EXPECT_GT(std::abs(changed.total_mass - test::robotModel().total_mass), 1e-3);
}

TEST_P(MismatchEngines, TheDrawnMassesWeighWhatTheyShould) {
  const ModelMismatch m = drawModelMismatch(11);
  const RobotModel changed = mismatchedModel(test::robotModel(), m);
  auto engine = makeMismatchedEngine(GetParam(), test::robotModel(), test::robotConfig(), m, 1e-3);
  EXPECT_NEAR(engine->totalMass(), changed.total_mass, 1e-6);
  const Snapshot s = test::nominalStance();
  engine->setState(s.q, baseOnGround(test::robotModel(), s));
  for (int k = 0; k < 1000; ++k) engine->step(s.q, JointVector::Zero(), JointVector::Zero(), JointPdGains{});
  const double weight = changed.total_mass * test::robotConfig().gravity;
  EXPECT_NEAR(engine->state().foot_normal_force_n.sum(), weight, 0.02 * weight);
}

TEST_P(MismatchEngines, ARobotSlidesPastMuMgAndHoldsBelowItAtTheDrawnFriction) {
  // A draw well under the config's 0.5: 1.15 mu m g slides on the drawn ground, where the
  // config's friction would have held it (the draw, not the config, decides).
  const ModelMismatch m = drawModelMismatch(seedWithFriction(0.4, 0.42));
  ASSERT_LT(1.15 * m.friction_coefficient, test::robotConfig().friction_coefficient);
  EXPECT_LT(std::abs(slideUnderForce(GetParam(), m, 0.7)), 0.002);
  EXPECT_GT(slideUnderForce(GetParam(), m, 1.15), 0.03);
}

INSTANTIATE_TEST_SUITE_P(ModelMismatch, MismatchEngines, ::testing::Values(PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco),
                         mismatchEngineName);

TEST(ModelMismatch, LatencyBufferHandsBackTheStateThatManyStepsLate) {
  LatencyBuffer buffer(3);
  for (int k = 0; k < 10; ++k) {
    MeasuredState m;
    m.time_s = k;
    m.q.setConstant(k);
    buffer.push(m, JointVector::Constant(k));
    EXPECT_EQ(buffer.delayed().time_s, std::max(0, k - 3));
    EXPECT_EQ(buffer.delayedTorque()[0], std::max(0, k - 3));
    EXPECT_EQ(buffer.delayedWithJointsOf(m).q[0], k);  // the joints now
  }
}

}  // namespace lw
