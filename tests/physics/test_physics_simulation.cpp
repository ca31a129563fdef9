// Bullet multibody of ANYmal C: built right (mass, inertias, feet by FK), stands still on its
// PD-controlled nominal pose carrying its weight, and tracks a held pose without falling.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "kinematics.h"
#include "physics_simulation.h"
#include "sampling.h"
#include "test_support.h"

namespace lw {
namespace {
Snapshot nominal() {
  SelfCollisionChecker checker(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), checker};
  const auto s = nominalSnapshot(ctx);
  EXPECT_TRUE(s.has_value());
  return s ? *s : Snapshot{};
}

Trajectory heldPose(const Snapshot& s, int ticks, double hz) {
  Trajectory traj;
  for (int k = 0; k < ticks; ++k) {
    TrajectoryTick t;
    t.tick = k;
    t.time = k / hz;
    t.state = s;
    traj.ticks.push_back(t);
  }
  return traj;
}
}  // namespace

TEST(PhysicsSimulation, BodyInertiasArePhysical) {
  for (int b = 0; b < kBodies; ++b) {
    const Eigen::Matrix3d& inertia = test::robotModel().body_inertia[b];
    EXPECT_LT((inertia - inertia.transpose()).norm(), 1e-12) << b;
    const Eigen::Vector3d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
    EXPECT_GT(principal.minCoeff(), 0) << b;
    EXPECT_LE(principal[2], principal[0] + principal[1] + 1e-12) << b;  // triangle inequality
  }
  // The merged base (42 links, 40 kg or so) is far stiffer to roll about x than a leg body.
  EXPECT_GT(test::robotModel().body_inertia[0](1, 1), 0.3);
}

TEST(PhysicsSimulation, MultibodyMassIsTheModelMass) {
  PhysicsSimulation sim(test::robotModel(), test::robotConfig());
  EXPECT_NEAR(sim.multibodyMass(), test::robotModel().total_mass, 1e-6);
  EXPECT_NEAR(sim.multibodyMass(), 52.1348, 5e-5);
}

TEST(PhysicsSimulation, FeetAtStartMatchForwardKinematics) {
  const RobotModel& model = test::robotModel();
  PhysicsSimulation sim(model, test::robotConfig());
  JointVector q = nominal().q;
  for (int j = 0; j < kJoints; ++j) q[j] += 0.05 * ((j * 7) % 5 - 2);  // away from any symmetry
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  base.translation() = Eigen::Vector3d(0.4, -0.2, 0.6);
  sim.setState(q, base);
  const MeasuredState m = sim.state();
  FootPositions feet_in_base;
  forwardKinematics(model, q, feet_in_base);
  for (int leg = 0; leg < kLegs; ++leg)
    EXPECT_LT((m.feet_in_world.col(leg) - base * Eigen::Vector3d(feet_in_base.col(leg))).norm(), 1e-6) << kLegNames[leg];
  EXPECT_LT((m.base_in_world.matrix() - base.matrix()).norm(), 1e-9);
  EXPECT_LT((m.q - q).norm(), 1e-12);
}

TEST(PhysicsSimulation, StandsOnNominalPoseCarryingItsWeight) {
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const Snapshot s = nominal();
  PhysicsSimulation sim(model, config, 1e-3);
  sim.setState(s.q, baseOnGround(model, s));
  const Eigen::Vector3d start = sim.state().base_in_world.translation();
  const JointPdGains gains;  // PD alone, no feed-forward
  for (int step = 0; step < 2000; ++step) sim.step(s.q, JointVector::Zero(), JointVector::Zero(), gains);
  const MeasuredState m = sim.state();
  EXPECT_NEAR(m.time_s, 2.0, 1e-9);
  EXPECT_LT((m.base_in_world.translation() - start).norm(), 0.01);
  const double weight = model.total_mass * config.gravity;
  EXPECT_NEAR(m.foot_normal_force_n.sum(), weight, 0.02 * weight);
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_GT(m.foot_normal_force_n[leg], 0.1 * weight) << kLegNames[leg];
}

TEST(PhysicsSimulation, FeedforwardHoldsTheStaticPose) {
  // The feed-forward torques are exact static torques: Bullet holds the pose on them with a PD
  // error under 1e-4 rad, i.e. under 0.2 N m of correction at Kp 2000.
  const RobotModel& model = test::robotModel();
  const Snapshot s = nominal();
  const JointVector ff = gravityFeedforwardTorques(model, test::robotConfig(), s.q, Eigen::Quaterniond::Identity(), s.contact);
  // s.tau leaves out the legs' own weight (3.7 kg below each HFE): a few N m, no more.
  EXPECT_GT((ff - s.tau).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((ff - s.tau).cwiseAbs().maxCoeff(), 10.0);
  PhysicsSimulation sim(model, test::robotConfig());
  sim.setState(s.q, baseOnGround(model, s));
  for (int step = 0; step < 1000; ++step) sim.step(s.q, JointVector::Zero(), ff, JointPdGains{});
  const MeasuredState m = sim.state();
  EXPECT_LT((m.q - s.q).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PhysicsSimulation, HeldTrajectoryIsTrackedWithoutFalling) {
  const Snapshot s = nominal();
  for (bool feedforward : {false, true}) {
    SimulationOptions options;  // 1 s at 200 Hz after the default 0.5 s settle
    options.gravity_feedforward = feedforward;
    const SimulationResult r = simulateTrajectory(test::robotModel(), test::robotConfig(), heldPose(s, 200, 200.0), options);
    ASSERT_EQ(r.rows.size(), 200u);
    EXPECT_FALSE(r.fell) << feedforward;
    EXPECT_LT(r.tracking_rms_rad, feedforward ? 1e-4 : 0.01);
    EXPECT_LT(std::abs(r.distance_m), 0.005);
    EXPECT_LT(r.foot_slip_max_m, 0.005);
    EXPECT_EQ(r.stance_phases, 4);
    EXPECT_GT(r.min_base_height_m, 0.3);
    EXPECT_LT(r.max_roll_rad, 0.05);
    EXPECT_LT(r.max_pitch_rad, 0.05);
    const double weight = test::robotModel().total_mass * test::robotConfig().gravity;
    EXPECT_NEAR(r.rows.back().mean_foot_normal_force_n.sum(), weight, 0.02 * weight);
  }
}

TEST(PhysicsSimulation, RejectsTimesThatDoNotIncrease) {
  Trajectory traj = heldPose(nominal(), 3, 200.0);
  traj.ticks[2].time = traj.ticks[1].time;
  EXPECT_THROW(simulateTrajectory(test::robotModel(), test::robotConfig(), traj, SimulationOptions{}), std::invalid_argument);
}

}  // namespace lw
