// The closed loop (planner/closed_loop/): the state observed from an engine matches the statics
// of a held pose; every controller catches a small push in both engines; a push far past what
// friction and the feet can hold fells every controller (the fall detector works); the sweep is
// deterministic and its trials are numbered in a fixed order; the stepping controllers step and
// the others keep their feet down.
#include <gtest/gtest.h>

#include "am_session.h"
#include "feedback_controllers.h"
#include "kinematics.h"
#include "model_file.h"
#include "observation.h"
#include "posture_tracker.h"
#include "push_recovery.h"
#include "sampling.h"
#include "self_collision.h"
#include "statics.h"
#include "test_support.h"
#include "tracking_controller.h"

namespace lw {
namespace {

const TrainedModel& shippedModel() {
  static const TrainedModel model = readModel(std::string(LATENTWALK_SOURCE_DIR) + "/assets/models/anymal_c.lwmodel", test::robotConfig().hash);
  return model;
}

ControllerContext context() { return {test::robotModel(), test::robotConfig(), &shippedModel(), &test::smallDataset()}; }

PushOptions quickOptions() {
  PushOptions o;
  o.after_s = 1.5;
  o.settle_s = 0.3;
  return o;
}

class ClosedLoopEngines : public ::testing::TestWithParam<PhysicsEngineKind> {};
std::string closedLoopEngineName(const ::testing::TestParamInfo<PhysicsEngineKind>& info) { return engineName(info.param); }

}  // namespace

TEST_P(ClosedLoopEngines, ObservedStateOfAHeldPoseMatchesItsStatics) {
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const Snapshot s = test::nominalStance();
  const auto engine = makePhysicsEngine(GetParam(), model, config);
  engine->setState(s.q, baseOnGround(model, s));
  PostureTracker tracker(model, config, postureTrackingGainsFor(config));
  MeasuredState m = engine->state();
  for (int k = 0; k < 1000; ++k) {
    if (k % 5 == 0) tracker.setTarget(s.q, s.contact, m);
    engine->stepTorques(tracker.torques(m));
    m = engine->state();
  }
  const Snapshot observed = observeState(model, config, m, engine->appliedTorques(), s.contact);
  const double weight = model.total_mass * config.gravity;
  // lambda: the engine's forces in the base frame carry the weight (gravity in the base frame is
  // the measured orientation's, so the two sum to zero along it).
  EXPECT_NEAR(-observed.lambda_in_base.rowwise().sum().dot(observed.gravity_force_in_base.normalized()), weight, 0.02 * weight);
  EXPECT_NEAR(observed.gravity_force_in_base.norm(), weight, 1e-9);
  EXPECT_LT((observed.lambda_in_base.rowwise().sum() + observed.gravity_force_in_base).norm(), 0.02 * weight);
  // The feet by FK of the measured q, against where the engine has them (base frame).
  for (int leg = 0; leg < kLegs; ++leg)
    EXPECT_LT((m.base_in_world * Eigen::Vector3d(observed.feet_in_base.col(leg)) - m.feet_in_world.col(leg)).norm(), 1e-3) << kLegNames[leg];
  // tau, the torques applied: the statics of the measured forces (-J^T lambda, the dataset's
  // definition) plus the legs' own weight, which the dataset leaves out (3.7 kg below each HFE:
  // under 10 N m), plus the standing legs' PD (300 N m/rad on a held pose: under 3 N m).
  LegJacobians jacobians;
  FootPositions feet;
  forwardKinematics(model, observed.q, feet, &jacobians);
  const JointVector dataset_tau = staticJointTorques(jacobians, observed.lambda_in_base);
  const JointVector with_legs = contactFeedforwardTorques(model, config, observed.q, m.base_in_world.linear(), observed.lambda_in_base);
  EXPECT_LT((observed.tau - with_legs).cwiseAbs().maxCoeff(), 3.0);
  EXPECT_LT((observed.tau - dataset_tau).cwiseAbs().maxCoeff(), 10.0);
  // The LP and the model agree: stable.
  EXPECT_TRUE(observedStaticallyStable(model, config, observed));
  EXPECT_GT(latentStableProbability(shippedModel(), features(observed)), 0.5);
  // Noise moves the observation, deterministically per seed.
  Rng a(3), b(3);
  SensorNoise noise;
  noise.lambda_n = 5;
  const Snapshot na = observeState(model, config, m, engine->appliedTorques(), s.contact, noise, &a);
  const Snapshot nb = observeState(model, config, m, engine->appliedTorques(), s.contact, noise, &b);
  EXPECT_EQ(features(na), features(nb));
  EXPECT_GT((na.lambda_in_base - observed.lambda_in_base).norm(), 1.0);
  EXPECT_EQ(na.q, observed.q);
}

TEST_P(ClosedLoopEngines, EveryControllerCatchesASmallPush) {
  const std::vector<Snapshot> starts{test::nominalStance()};
  for (const FeedbackControllerEntry& entry : feedbackControllers()) {
    PushTrial trial;
    trial.method = entry.name;
    trial.engine = GetParam();
    trial.impulse_mps = 0.3;
    trial.direction_rad = 0.5;
    const PushTrialResult r = runPushTrial(context(), starts[0], trial, quickOptions());
    EXPECT_FALSE(r.fell) << entry.name;
    EXPECT_TRUE(r.stable) << entry.name;
    EXPECT_TRUE(std::isfinite(r.time_to_stable_s)) << entry.name;
    EXPECT_GT(r.max_joint_velocity_rad_s, 0.05) << entry.name << ": the push moved nothing";
    EXPECT_LT(r.slip_max_m, 0.05) << entry.name;
  }
}

TEST_P(ClosedLoopEngines, APushFarPastWhatTheFeetHoldFellsEveryController) {
  // 4 m/s in 0.1 s: about 2,000 N on a 50 kg robot, four times its weight.
  for (const FeedbackControllerEntry& entry : feedbackControllers()) {
    PushTrial trial;
    trial.method = entry.name;
    trial.engine = GetParam();
    trial.impulse_mps = 4.0;
    trial.direction_rad = M_PI / 2;  // sideways: the narrow way
    const PushTrialResult r = runPushTrial(context(), test::nominalStance(), trial, quickOptions());
    EXPECT_TRUE(r.fell) << entry.name;
    EXPECT_FALSE(r.success()) << entry.name;
  }
}

TEST_P(ClosedLoopEngines, SteppingControllersStepAndTheOthersKeepTheirFeetDown) {
  // Sideways at 1.0 m/s.
  double impulse = 1.0;
  auto run = [&](const std::string& method, const FeedbackOptions& feedback) {
    PushTrial trial;
    trial.method = method;
    trial.engine = GetParam();
    trial.impulse_mps = impulse;
    trial.direction_rad = M_PI / 2;
    PushOptions o = quickOptions();
    o.feedback = feedback;
    return runPushTrial(context(), test::nominalStance(), trial, o);
  };
  EXPECT_EQ(run("capture_step", {}).swings, 0) << "the capture point stays inside the feet at 1.0 m/s";
  // At 2.0 m/s it leaves them: the classical controller steps.
  impulse = 2.0;
  EXPECT_GE(run("capture_step", {}).swings, 1);
  impulse = 1.0;
  EXPECT_GE(run("latent_am_step", {}).swings, 1) << "the stance goal that steps took no step";
  EXPECT_EQ(run("hold", {}).swings, 0);
  FeedbackOptions no_steps;
  no_steps.steps = false;
  EXPECT_EQ(run("latent_am", no_steps).swings, 0);
  EXPECT_EQ(run("latent_am_step", no_steps).swings, 0);
}

INSTANTIATE_TEST_SUITE_P(ClosedLoop, ClosedLoopEngines, ::testing::Values(PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco), closedLoopEngineName);

TEST(ClosedLoop, WithoutAPushTheRobotStandsStill) {
  PushTrial trial;
  trial.method = "hold";
  trial.impulse_mps = 0;
  const PushTrialResult r = runPushTrial(context(), test::nominalStance(), trial, quickOptions());
  EXPECT_TRUE(r.success());
  EXPECT_EQ(r.steps, 0);
  EXPECT_LT(r.max_joint_velocity_rad_s, 0.05);
  EXPECT_LT(r.slip_max_m, 1e-3);
  EXPECT_DOUBLE_EQ(r.time_to_stable_s, 0.0);
}

TEST(ClosedLoop, TrialsAreNumberedInAFixedOrderAndRunDeterministically) {
  const std::vector<PushTrial> trials = pushTrials(2, 4, {0.2, 0.4}, {"hold", "latent_am"}, {PhysicsEngineKind::Bullet});
  ASSERT_EQ(trials.size(), 2u * 4u * 2u * 2u);
  for (std::size_t i = 0; i < trials.size(); ++i) EXPECT_EQ(trials[i].trial, int(i));
  EXPECT_EQ(trials[0].method, "hold");
  EXPECT_NEAR(trials[1].direction_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(trials.back().method, "latent_am");
  const std::vector<Snapshot> starts = pushStartPoses(test::robotModel(), test::robotConfig(), &test::smallDataset(), 2, 1);
  ASSERT_EQ(starts.size(), 2u);
  for (const Snapshot& s : starts)
    for (bool c : s.contact) EXPECT_TRUE(c);
  const std::vector<PushTrial> some(trials.begin() + 12, trials.begin() + 15);
  const auto one = runPushTrials(context(), starts, some, quickOptions(), 2);
  const auto two = runPushTrials(context(), starts, some, quickOptions(), 1);
  ASSERT_EQ(one.size(), 3u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].trial.trial, some[i].trial);
    EXPECT_EQ(one[i].fell, two[i].fell);
    EXPECT_EQ(one[i].max_joint_velocity_rad_s, two[i].max_joint_velocity_rad_s);
    EXPECT_EQ(one[i].slip_max_m, two[i].slip_max_m);
  }
}

TEST(ClosedLoop, RandomisedAndDelayedTrialsAreDeterministicAndDifferFromTheNominal) {
  PushTrial trial;
  trial.method = "latent_am";
  trial.impulse_mps = 0.5;
  trial.direction = 1;
  trial.direction_rad = M_PI / 4;
  PushOptions o = quickOptions();
  const PushTrialResult nominal_run = runPushTrial(context(), test::nominalStance(), trial, o);
  o.randomize_seed = 5;
  o.latency_s = 0.01;
  const PushTrialResult a = runPushTrial(context(), test::nominalStance(), trial, o), b = runPushTrial(context(), test::nominalStance(), trial, o);
  ASSERT_TRUE(a.mismatch.has_value());
  EXPECT_EQ(a.mismatch->friction_coefficient, b.mismatch->friction_coefficient);
  EXPECT_EQ(a.max_joint_velocity_rad_s, b.max_joint_velocity_rad_s);
  EXPECT_EQ(a.slip_max_m, b.slip_max_m);
  EXPECT_NE(a.max_joint_velocity_rad_s, nominal_run.max_joint_velocity_rad_s);
  // Another direction of the same start is another robot; another method on it is the same robot.
  PushTrial other = trial;
  other.direction = 2;
  EXPECT_NE(mismatchSeed(5, other), mismatchSeed(5, trial));
  other = trial;
  other.method = "hold";
  other.impulse_mps = 1.0;
  EXPECT_EQ(mismatchSeed(5, other), mismatchSeed(5, trial));
}

TEST(ClosedLoop, RefusesWhatNoTrialCanRunWith) {
  PushOptions o;
  o.control_hz = 2000;  // above the 1 kHz physics
  EXPECT_THROW(validatePushOptions(o), std::invalid_argument);
  o = PushOptions{};
  o.duration_s = -0.1;
  EXPECT_THROW(validatePushOptions(o), std::invalid_argument);
  o = PushOptions{};
  o.latency_s = -0.01;
  EXPECT_THROW(validatePushOptions(o), std::invalid_argument);
  EXPECT_THROW(makeFeedbackController("teleport", context(), {}), std::invalid_argument);
  const ControllerContext no_model{test::robotModel(), test::robotConfig(), nullptr, nullptr};
  EXPECT_THROW(makeFeedbackController("latent_am", no_model, {}), std::invalid_argument);
  EXPECT_THROW(makeFeedbackController("nearest_stable", no_model, {}), std::invalid_argument);
  EXPECT_NO_THROW(makeFeedbackController("hold", no_model, {}));
}

}  // namespace lw
