// ANYmal C in both physics engines (Bullet and MuJoCo, built from the same RobotModel): built
// right (mass, inertias, feet by FK), stands still on its PD-controlled nominal pose carrying
// its weight, and tracks a held pose without falling, with either tracking mode.
#include <gtest/gtest.h>

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <filesystem>
#include <fstream>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "physics_simulation.h"
#include "sampling.h"
#include "simulation_io.h"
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

class Engines : public ::testing::TestWithParam<PhysicsEngineKind> {};
std::string engineParamName(const ::testing::TestParamInfo<PhysicsEngineKind>& info) { return engineName(info.param); }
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

TEST_P(Engines, MassIsTheModelMass) {
  const auto sim = makePhysicsEngine(GetParam(), test::robotModel(), test::robotConfig());
  EXPECT_NEAR(sim->totalMass(), test::robotModel().total_mass, 1e-6);
  EXPECT_NEAR(sim->totalMass(), 52.1348, 5e-5);
  EXPECT_EQ(sim->kind(), GetParam());
}

TEST_P(Engines, FeetAtStartMatchForwardKinematics) {
  const RobotModel& model = test::robotModel();
  const auto engine = makePhysicsEngine(GetParam(), model, test::robotConfig());
  PhysicsEngine& sim = *engine;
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
  // The shank frames as the model's body poses put them.
  BodyPoses poses;
  bodyPoses(model, q, poses);
  for (int leg = 0; leg < kLegs; ++leg)
    EXPECT_LT((m.shank_rotation_in_world[std::size_t(leg)] - base.linear() * poses[std::size_t(1 + 3 * leg + 2)].linear()).norm(), 1e-6)
        << kLegNames[leg];
}

TEST_P(Engines, StandsOnNominalPoseCarryingItsWeight) {
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const Snapshot s = nominal();
  const auto engine = makePhysicsEngine(GetParam(), model, config, 1e-3);
  PhysicsEngine& sim = *engine;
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
  // The ground's force vectors: upwards, their sum the weight, little friction on a still robot.
  EXPECT_NEAR(m.foot_force_in_world.row(2).sum(), weight, 0.02 * weight);
  EXPECT_LT(m.foot_force_in_world.topRows(2).rowwise().sum().norm(), 0.02 * weight);
  EXPECT_LT(m.base_velocity_in_world.norm(), 1e-3);
  EXPECT_LT(m.base_angular_velocity_in_world.norm(), 1e-2);
}

TEST_P(Engines, StandsOnInclinedGround) {
  // A 15 degree slope rising ahead (and 5 degrees of roll): the nominal pose turned with the
  // ground stands on it under PD alone. The feet stay on the plane and do not slide, the ground
  // carries the weight straight up, its friction holds the downhill pull m g sin(slope), and each
  // foot's normal force is the force's part along the plane's normal.
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const GroundPlane ground{15 * M_PI / 180, 5 * M_PI / 180};
  const Snapshot s = nominal();
  const auto engine = makePhysicsEngine(GetParam(), model, config, 1e-3, ground);
  PhysicsEngine& sim = *engine;
  EXPECT_LT((sim.ground().normal() - ground.normal()).norm(), 1e-15);
  const Eigen::Isometry3d on_slope = Eigen::Isometry3d(ground.rotation()) * baseOnGround(model, s);
  sim.setState(s.q, on_slope);
  const FootPositions start = sim.state().feet_in_world;
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_NEAR(ground.distanceAbove(start.col(leg)), model.foot_radius, 1e-9) << kLegNames[leg];
  for (int step = 0; step < 2000; ++step) sim.step(s.q, JointVector::Zero(), JointVector::Zero(), JointPdGains{});
  const MeasuredState m = sim.state();
  const double weight = model.total_mass * config.gravity;
  for (int leg = 0; leg < kLegs; ++leg) {
    EXPECT_LT((m.feet_in_world.col(leg) - start.col(leg)).norm(), 0.005) << kLegNames[leg];
    EXPECT_NEAR(ground.distanceAbove(m.feet_in_world.col(leg)), model.foot_radius, 0.003) << kLegNames[leg];
    EXPECT_NEAR(m.foot_normal_force_n[leg], ground.normal().dot(m.foot_force_in_world.col(leg)), 1e-9) << kLegNames[leg];
    EXPECT_GT(m.foot_normal_force_n[leg], 0.1 * weight) << kLegNames[leg];
  }
  const Eigen::Vector3d total = m.foot_force_in_world.rowwise().sum();
  EXPECT_LT((total - Eigen::Vector3d(0, 0, weight)).norm(), 0.02 * weight);
  const Eigen::Vector3d friction = total - ground.normal().dot(total) * ground.normal();
  EXPECT_NEAR(friction.norm(), weight * std::sqrt(1 - ground.normal().z() * ground.normal().z()), 0.02 * weight);
  EXPECT_LT(m.base_velocity_in_world.norm(), 1e-3);
  // The same placement on flat ground leaves the downhill feet in the air: the robot moves.
  const auto flat = makePhysicsEngine(GetParam(), model, config, 1e-3);
  flat->setState(s.q, on_slope);
  for (int step = 0; step < 300; ++step) flat->step(s.q, JointVector::Zero(), JointVector::Zero(), JointPdGains{});
  EXPECT_GT((flat->state().base_in_world.translation() - on_slope.translation()).norm(), 0.02);
}

TEST(PhysicsSimulation, InclinedGroundOutOfRangeIsRefused) {
  EXPECT_THROW(makePhysicsEngine(PhysicsEngineKind::Bullet, test::robotModel(), test::robotConfig(), 1e-3, GroundPlane{1.2, 0}),
               std::invalid_argument);
  EXPECT_THROW(makePhysicsEngine(PhysicsEngineKind::Mujoco, test::robotModel(), test::robotConfig(), 1e-3, GroundPlane{0, std::nan("")}),
               std::invalid_argument);
}

TEST_P(Engines, FeedforwardHoldsTheStaticPose) {
  // The feed-forward torques are exact static torques: Bullet holds the pose on them with a PD
  // error under 1e-4 rad, i.e. under 0.2 N m of correction at Kp 2000.
  const RobotModel& model = test::robotModel();
  const Snapshot s = nominal();
  const JointVector ff = gravityFeedforwardTorques(model, test::robotConfig(), s.q, Eigen::Quaterniond::Identity(), s.contact);
  // s.tau leaves out the legs' own weight (3.7 kg below each HFE): a few N m, no more.
  EXPECT_GT((ff - s.tau).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((ff - s.tau).cwiseAbs().maxCoeff(), 10.0);
  const auto sim = makePhysicsEngine(GetParam(), model, test::robotConfig());
  sim->setState(s.q, baseOnGround(model, s));
  for (int step = 0; step < 1000; ++step) sim->step(s.q, JointVector::Zero(), ff, JointPdGains{});
  const MeasuredState m = sim->state();
  EXPECT_LT((m.q - s.q).cwiseAbs().maxCoeff(), GetParam() == PhysicsEngineKind::Bullet ? 1e-4 : 2e-3);  // MuJoCo: soft contacts, the feet sink in a little
}

TEST_P(Engines, HeldTrajectoryIsTrackedWithoutFalling) {
  const Snapshot s = nominal();
  for (int mode = 0; mode < 3; ++mode) {
    const bool feedforward = mode == 1;
    SimulationOptions options;  // 1 s at 200 Hz after the default 0.5 s settle
    options.engine = GetParam();
    options.tracking = mode == 2 ? TrackingMode::Stance : TrackingMode::JointPd;
    options.gravity_feedforward = feedforward;
    const SimulationResult r = simulateTrajectory(test::robotModel(), test::robotConfig(), heldPose(s, 200, 200.0), options);
    ASSERT_EQ(r.rows.size(), 200u);
    EXPECT_FALSE(r.fell) << feedforward;
    EXPECT_LT(r.tracking_rms_rad, feedforward ? 1e-3 : 0.01) << mode;
    EXPECT_LT(std::abs(r.distance_m), 0.005);
    EXPECT_LT(r.slip_max_m, 0.002) << mode;
    EXPECT_EQ(r.stance_phases.size(), 4u) << mode;
    EXPECT_EQ(r.contact_breaks, 0) << mode;
    EXPECT_LT(r.attitude_error_max_rad, 0.01) << mode;
    EXPECT_LT(std::abs(r.heading_change_rad), 0.005);
    EXPECT_LT(std::abs(r.lateral_drift_m), 0.005);
    EXPECT_LT(r.force_rms_error_n, 60.0) << mode;
    EXPECT_EQ(r.engine, engineName(GetParam()));
    EXPECT_GT(r.min_base_height_m, 0.3);
    EXPECT_LT(r.max_roll_rad, 0.05);
    EXPECT_LT(r.max_pitch_rad, 0.05);
    const double weight = test::robotModel().total_mass * test::robotConfig().gravity;
    EXPECT_NEAR(r.rows.back().mean_foot_normal_force_n.sum(), weight, 0.02 * weight);
  }
}

TEST_P(Engines, HeldPoseOnASlopeIsTrackedOnIt) {
  // The stance-0 pose stood on 10 degrees of pitch (and 3 of roll), held for 1 s in an engine
  // built with that ground, by each tracker: it stays up where it was put, its feet hold, the
  // ground carries its weight along the plane's normal as m g cos(slope).
  SelfCollisionChecker checker(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), checker};
  const GroundPlane slope{10 * M_PI / 180, 3 * M_PI / 180};
  const auto s = stanceSnapshot(ctx, 0, slope);
  ASSERT_TRUE(s);
  const Eigen::Isometry3d placed = baseOnGround(test::robotModel(), *s, slope);
  FootPositions feet;
  forwardKinematics(test::robotModel(), s->q, feet);
  double lowest = 1e9;
  for (int leg = 0; leg < kLegs; ++leg) lowest = std::min(lowest, slope.distanceAbove(placed * Eigen::Vector3d(feet.col(leg))));
  EXPECT_NEAR(lowest, test::robotModel().foot_radius, 1e-9);
  const double weight = test::robotModel().total_mass * test::robotConfig().gravity;
  for (int mode = 0; mode < 2; ++mode) {
    SimulationOptions options;
    options.engine = GetParam();
    options.tracking = mode == 1 ? TrackingMode::Stance : TrackingMode::JointPd;
    options.ground = slope;
    const SimulationResult r = simulateTrajectory(test::robotModel(), test::robotConfig(), heldPose(*s, 200, 200.0), options);
    EXPECT_FALSE(r.fell) << mode;
    EXPECT_LT(r.slip_max_m, 0.003) << mode;
    EXPECT_EQ(r.contact_breaks, 0) << mode;
    EXPECT_LT(r.attitude_error_max_rad, 0.02) << mode;
    EXPECT_LT((r.rows.back().measured.base_in_world.translation() - placed.translation()).norm(), 0.01) << mode;
    EXPECT_GT(r.min_base_height_m, 0.3) << mode;  // above the plane, not above z = 0
    EXPECT_NEAR(r.rows.back().mean_foot_normal_force_n.sum(), weight * slope.normal().z(), 0.03 * weight) << mode;
  }
}

// The reference's attitude is averaged over its own window, the position over the base's: a
// step in the plan's pitch is followed sharply with a short attitude window while the position
// average stays what it was.
TEST(PhysicsSimulation, AttitudeHasItsOwnSmoothingWindow) {
  Trajectory plan = heldPose(nominal(), 201, 200.0);
  for (int k = 0; k <= 200; ++k) {
    Snapshot& s = plan.ticks[std::size_t(k)].state;
    s.base_orientation_in_world = Eigen::Quaterniond::Identity();
    if (k < 100) continue;
    s.base_orientation_in_world = Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitY()));
    s.base_position_in_world.x() += 0.01;
  }
  const auto pitchAt = [](const TrackingController& c, int k) {
    const Eigen::Matrix3d r = c.smoothedPlanBase(k).linear();
    return std::asin(-r(2, 0));
  };
  StanceTrackingGains sharp;
  sharp.attitude_smoothing_ticks = 0;
  StanceTrackingGains soft;
  soft.attitude_smoothing_ticks = 10;
  const TrackingController a(test::robotModel(), test::robotConfig(), plan, sharp);
  const TrackingController b(test::robotModel(), test::robotConfig(), plan, soft);
  EXPECT_NEAR(pitchAt(a, 99), 0.0, 1e-9);
  EXPECT_NEAR(pitchAt(a, 100), 0.02, 1e-9);
  EXPECT_NEAR(pitchAt(b, 100), 0.02 * 11 / 21, 1e-4);  // 11 of the 21 ticks pitched
  EXPECT_NEAR(pitchAt(b, 89), 0.0, 1e-9);
  EXPECT_NEAR(pitchAt(b, 111), 0.02, 1e-9);
  for (int k : {60, 100, 140})  // the position window (40 ticks) is the same in both
    EXPECT_NEAR((a.smoothedPlanBase(k).translation() - b.smoothedPlanBase(k).translation()).norm(), 0.0, 1e-12) << k;
  EXPECT_NEAR(a.smoothedPlanBase(100).translation().x() - a.smoothedPlanBase(50).translation().x(), 0.01 * 41 / 81, 1e-9);
}

// With a support margin the base reference moves the centre of mass into the triangle of the
// other feet while one foot is unloaded (here RH, whose triangle has the nominal pose's centre of
// mass near its RF-LH edge), and leaves the base where it was far from the transition.
TEST(PhysicsSimulation, SupportShiftMovesTheCentreOfMassIntoTheTriangle) {
  const Snapshot s = nominal();
  Trajectory plan = heldPose(s, 500, 200.0);
  constexpr int kLiftedLeg = 3, kLift = 250, kLand = 290;
  for (int k = kLift; k < kLand; ++k) plan.ticks[std::size_t(k)].state.contact[kLiftedLeg] = false;
  StanceTrackingGains off;
  off.support_margin_m = 0;
  off.touchdown_search_ticks = 0;  // the lifted foot stays on the ground in this plan
  StanceTrackingGains on = off;
  on.support_margin_m = 0.02;
  const TrackingController plain(test::robotModel(), test::robotConfig(), plan, off);
  const TrackingController shifted(test::robotModel(), test::robotConfig(), plan, on);

  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = s.base_orientation_in_world.normalized().toRotationMatrix();
  base.translation() = s.base_position_in_world;
  FootPositions feet;
  forwardKinematics(test::robotModel(), s.q, feet);
  std::vector<Eigen::Vector2d> corners;
  for (int leg = 0; leg < kLegs; ++leg)
    if (leg != kLiftedLeg) corners.push_back((base * Eigen::Vector3d(feet.col(leg))).head<2>());
  const Eigen::Vector2d com = (base * centerOfMass(test::robotModel(), s.q)).head<2>();
  const auto leastInside = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d centre = (corners[0] + corners[1] + corners[2]) / 3;
    double least = 1e9;
    for (int e = 0; e < 3; ++e) {
      const Eigen::Vector2d a = corners[std::size_t(e)], edge = corners[std::size_t((e + 1) % 3)] - a;
      Eigen::Vector2d normal = Eigen::Vector2d(-edge.y(), edge.x()).normalized();
      if (normal.dot(centre - a) < 0) normal = -normal;
      least = std::min(least, normal.dot(p - a));
    }
    return least;
  };
  ASSERT_LT(leastInside(com), 0.02);  // the test means something only if the pose needs the shift
  for (int k : {0, 100, 270, 499}) EXPECT_EQ(plain.supportShift(k).norm(), 0.0) << k;
  for (int k : {0, 100, 499}) EXPECT_EQ(shifted.supportShift(k).norm(), 0.0) << k;
  for (int k : {kLift, 270, kLand - 1}) {
    const Eigen::Vector3d shift = shifted.supportShift(k);
    EXPECT_EQ(shift.z(), 0.0);
    EXPECT_GT(leastInside(com + shift.head<2>()), 0.02 - 1e-9) << k;
    EXPECT_LT(shift.norm(), 0.02 - leastInside(com) + 1e-9) << k;  // no further than it must
  }
}

// The base reference starts where the engine's base is and, over the first smoothing window,
// takes back how far the smoothed base leads a plan that sets off: past it, the reference has
// travelled as far as the plan's raw base (else every walk came up short by that lead).
TEST(PhysicsSimulation, BaseReferenceTakesBackTheSmoothingLeadAtTheStart) {
  const RobotModel& robot = test::robotModel();
  const Snapshot s = nominal();
  Trajectory plan = heldPose(s, 300, 200.0);
  for (int k = 0; k < 300; ++k) plan.ticks[std::size_t(k)].state.base_position_in_world.x() += 0.0005 * k;  // 0.1 m/s from the first tick
  StanceTrackingGains g;
  g.support_margin_m = 0;
  const int window = 2 * g.base_smoothing_ticks + 1;
  MeasuredState m;
  m.q = s.q;
  m.base_in_world = Eigen::Isometry3d::Identity();
  m.base_in_world.linear() = s.base_orientation_in_world.normalized().toRotationMatrix();
  m.base_in_world.translation() = s.base_position_in_world + Eigen::Vector3d(0.3, -0.2, 0);  // the engine's world is elsewhere
  FootPositions feet;
  forwardKinematics(robot, s.q, feet);
  for (int leg = 0; leg < kLegs; ++leg) m.feet_in_world.col(leg) = m.base_in_world * Eigen::Vector3d(feet.col(leg));
  m.feet_in_world.row(2).setConstant(robot.foot_radius);
  TrackingController c(robot, test::robotConfig(), plan, g);
  c.start(m);
  const double start_x = m.base_in_world.translation().x();
  EXPECT_NEAR(c.baseTarget().translation().x(), start_x, 1e-12);
  std::vector<double> travelled{0.0};
  for (int k = 1; k < 200; ++k) {
    c.torques(k, 1.0, m);
    travelled.push_back(c.baseTarget().translation().x() - start_x);
  }
  const double lead = 0.0005 * (g.base_smoothing_ticks * (g.base_smoothing_ticks + 1) / 2) / window;  // the centred mean's at tick 0: 5 mm
  for (int k : {window, 120, 199}) EXPECT_NEAR(travelled[std::size_t(k)], 0.0005 * k, 1e-9) << k;
  // Inside the window: ahead of where the smoothed base alone would put it, not yet the plan's.
  EXPECT_GT(travelled[40], 0.0005 * 40 - lead + 1e-3);
  EXPECT_LT(travelled[40], 0.0005 * 40 + lead);
  for (int k = 1; k < 200; ++k) EXPECT_GT(travelled[std::size_t(k)], travelled[std::size_t(k - 1)]) << k;  // never backwards
}

// A simulation's end hold is read by the tracker as the last pose held (withEndHold): a foot
// that landed just before the plan's end takes up its whole load, and the support shift asked
// for while it did settles to zero (frozen at the last tick, it held the base off the plan's).
TEST(PhysicsSimulation, EndHoldLetsTheLastLandingSettle) {
  const Snapshot s = nominal();
  Trajectory plan = heldPose(s, 300, 200.0);
  constexpr int kLiftedLeg = 3, kLift = 250, kLand = 280;
  for (int k = kLift; k < kLand; ++k) plan.ticks[std::size_t(k)].state.contact[kLiftedLeg] = false;
  const Trajectory held = withEndHold(plan, 0.5);
  ASSERT_EQ(held.ticks.size(), 400u);
  for (std::size_t k = 300; k < 400; ++k) {
    EXPECT_NEAR(held.ticks[k].time, double(k) / 200.0, 1e-12);
    EXPECT_EQ(held.ticks[k].tick, int(k));
    EXPECT_EQ(held.ticks[k].state.q, plan.ticks.back().state.q);
    EXPECT_EQ(held.ticks[k].state.contact, plan.ticks.back().state.contact);
  }
  EXPECT_EQ(withEndHold(plan, 0).ticks.size(), 300u);
  const Trajectory one = withEndHold(heldPose(s, 1, 200.0), 0.5);
  ASSERT_EQ(one.ticks.size(), 2u);
  EXPECT_NEAR(one.ticks[1].time, 0.5, 1e-12);
  // Ticks 0.1 ms apart, held at 1 ms steps: 500 held ticks over exactly the hold, not 5,000.
  const Trajectory fine = withEndHold(heldPose(s, 3, 1e4), 0.5, 1e-3);
  ASSERT_EQ(fine.ticks.size(), 503u);
  EXPECT_NEAR(fine.ticks.back().time - fine.ticks[2].time, 0.5, 1e-12);
  // A coarse last spacing keeps the hold's length: 0.3 s ticks over 0.5 s make two of 0.25 s.
  const Trajectory coarse = withEndHold(heldPose(s, 2, 1 / 0.3), 0.5);
  ASSERT_EQ(coarse.ticks.size(), 4u);
  EXPECT_NEAR(coarse.ticks.back().time - coarse.ticks[1].time, 0.5, 1e-12);

  StanceTrackingGains g;
  g.support_margin_m = 0.02;  // this pose needs the shift (SupportShiftMovesTheCentreOfMassIntoTheTriangle)
  g.support_shift_ticks = 20;
  g.touchdown_search_ticks = 0;  // the lifted foot stays on the ground in this plan
  const TrackingController frozen(test::robotModel(), test::robotConfig(), plan, g);
  const TrackingController holding(test::robotModel(), test::robotConfig(), held, g);
  EXPECT_GT(frozen.supportShift(299).norm(), 1e-3);
  EXPECT_EQ(holding.supportShift(399).norm(), 0.0);
}

// In the engines: the base, shifted over the support triangle while the last foot takes up its
// load, comes back to the plan's as the shift settles in the end hold (frozen, it stayed shifted).
TEST_P(Engines, EndHoldBringsTheBaseBackFromTheLastSupportShift) {
  const Snapshot s = nominal();
  Trajectory plan = heldPose(s, 300, 200.0);
  for (int k = 250; k < 280; ++k) plan.ticks[std::size_t(k)].state.contact[3] = false;
  SimulationOptions o;
  o.engine = GetParam();
  o.stance.support_margin_m = 0.02;
  o.stance.support_shift_ticks = 20;
  o.stance.touchdown_search_ticks = 0;  // the lifted foot stays on the ground in this plan
  const TrackingController frozen(test::robotModel(), test::robotConfig(), plan, o.stance);
  const double shift = frozen.supportShift(299).norm();
  ASSERT_GT(shift, 0.004) << "the test means something only if the shift at the end is large";
  const SimulationResult r = simulateTrajectory(test::robotModel(), test::robotConfig(), plan, o);
  EXPECT_FALSE(r.fell);
  const Eigen::Vector2d moved = (r.rest_base_in_world.translation() - r.start_base_in_world.translation()).head<2>();
  EXPECT_LT(moved.norm(), 0.3 * shift) << "rest " << moved.transpose() << ", the shift at the plan's end " << shift;
}

// With feet following, the base reference moves by that share of the standing feet's mean offset
// from the plan's, each foot weighted by its load share: a foot in the air does not count.
TEST(PhysicsSimulation, BaseReferenceFollowsTheStandingFeet) {
  const RobotModel& robot = test::robotModel();
  const Snapshot s = nominal();
  Trajectory plan = heldPose(s, 200, 200.0);
  constexpr int kLeg = 3, kLift = 100, kLand = 140;  // RH in the air for ticks 100-139
  for (int k = kLift; k < kLand; ++k) plan.ticks[std::size_t(k)].state.contact[kLeg] = false;
  FootPositions feet;
  forwardKinematics(robot, s.q, feet);
  // The engine's base is 5 cm ahead of the plan's world; its feet stand 10 mm ahead and 20 mm to
  // the right of where the plan has them under that base, RH 50 mm further ahead and to the left.
  const Eigen::Vector3d drift(0.01, -0.02, 0), rh_extra(0.05, 0.05, 0);
  MeasuredState m;
  m.q = s.q;
  m.base_in_world = Eigen::Isometry3d::Identity();
  m.base_in_world.linear() = s.base_orientation_in_world.normalized().toRotationMatrix();
  m.base_in_world.translation() = s.base_position_in_world + Eigen::Vector3d(0.05, 0, 0);
  for (int leg = 0; leg < kLegs; ++leg) m.feet_in_world.col(leg) = m.base_in_world * Eigen::Vector3d(feet.col(leg)) + drift;
  m.feet_in_world.col(kLeg) += rh_extra;
  m.feet_in_world.row(2).setConstant(robot.foot_radius);

  const auto baseTargets = [&](double following) {
    StanceTrackingGains g;
    g.feet_following = following;
    g.touchdown_search_ticks = 0;  // the lifted foot stays on the ground in this plan
    TrackingController c(robot, test::robotConfig(), plan, g);
    c.start(m);
    std::vector<Eigen::Vector3d> out{c.baseTarget().translation()};
    for (int k = 1; k < int(plan.ticks.size()); ++k) {
      c.torques(k, 1.0, m);
      out.push_back(c.baseTarget().translation());
    }
    return out;
  };
  const auto off = baseTargets(0), half = baseTargets(0.5), full = baseTargets(1);
  const Eigen::Vector3d four_feet = drift + rh_extra / 4;  // every foot fully loaded
  EXPECT_NEAR((half[50] - off[50] - 0.5 * four_feet).norm(), 0.0, 1e-9);
  EXPECT_NEAR((full[50] - off[50] - four_feet).norm(), 0.0, 1e-9);
  EXPECT_NEAR((full[kLift + 20] - off[kLift + 20] - drift).norm(), 0.0, 1e-9);  // RH in the air
  // Shedding its load before the lift, RH counts by its share: between the two.
  const double shedding = (full[kLift - 10] - off[kLift - 10] - drift).norm();
  EXPECT_GT(shedding, 1e-3);
  EXPECT_LT(shedding, (rh_extra / 4).norm() - 1e-3);
  StanceTrackingGains bad;
  bad.feet_following = 1.5;
  EXPECT_THROW(TrackingController(robot, test::robotConfig(), plan, bad), std::invalid_argument);
}

// A robot config's stance settings (tracking.stance_settings) set the tracker's defaults by their
// keys in the settings table; a key the table lacks or a value out of its range is refused.
TEST(PhysicsSimulation, RobotConfigSetsItsStanceTrackerDefaults) {
  RobotConfig config = test::robotConfig();
  EXPECT_EQ(simulationOptionsFor(config).stance.feet_following, 0.0);
  config.tracking.stance_settings = {{"feet_following", 0.5}, {"touchdown_search_ticks", 30}, {"friction_active_set", 0}};
  const SimulationOptions o = simulationOptionsFor(config);
  EXPECT_EQ(o.stance.feet_following, 0.5);
  EXPECT_EQ(o.stance.touchdown_search_ticks, 30);
  EXPECT_FALSE(o.stance.friction_active_set);
  EXPECT_EQ(o.stance.base_position_kp, StanceTrackingGains{}.base_position_kp);  // the rest as the table has them
  config.tracking.stance_settings = {{"feet_folowing", 0.5}};
  EXPECT_THROW(simulationOptionsFor(config), std::invalid_argument);
  config.tracking.stance_settings = {{"feet_following", 2}};
  EXPECT_THROW(simulationOptionsFor(config), std::invalid_argument);
  config.tracking.stance_settings = {{"touchdown_search_ticks", 30.5}};
  EXPECT_THROW(simulationOptionsFor(config), std::invalid_argument);
  config.tracking.stance_settings = {{"touchdown_search_ticks", -0.5}};  // not cast to 0 first
  EXPECT_THROW(simulationOptionsFor(config), std::invalid_argument);
}

// A swing foot that lifted off 10 mm to the side of the plan's foot lands the foot-placement
// gain's share of the way back to the plan's; a foot the plan sets down 10 mm above the ground
// is lowered onto it at the touch-down speed, not in one tick.
TEST(PhysicsSimulation, SwingFootLandsTowardsThePlanAndSoftly) {
  const RobotModel& robot = test::robotModel();
  const Snapshot s = nominal();
  constexpr double kHz = 200, kRaise = 0.01, kOff = 0.01;
  Trajectory plan = heldPose(s, 140, kHz);
  constexpr int kLeg = 3, kLift = 50, kLand = 90;  // RH in the air for ticks 50-89, 10 mm up
  FootPositions feet;
  forwardKinematics(robot, s.q, feet);
  const Eigen::Vector3d up_in_base = -s.gravity_force_in_base.normalized();
  const auto raised = inverseKinematicsLeg(robot, kLeg, Eigen::Vector3d(feet.col(kLeg)) + kRaise * up_in_base);
  ASSERT_TRUE(raised);
  for (int k = kLift; k < kLand; ++k) {
    plan.ticks[std::size_t(k)].state.contact[kLeg] = false;
    plan.ticks[std::size_t(k)].state.q.segment<3>(kJointsPerLeg * kLeg) = *raised;
  }
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = s.base_orientation_in_world.normalized().toRotationMatrix();
  base.translation() = s.base_position_in_world;
  // The engine holds the plan's pose 5 cm ahead and 3 cm to the right of the plan's world (the
  // plan maps to the engine by that offset), but with RH 10 mm to the left of the plan's foot.
  const Eigen::Vector3d world_offset(0.05, -0.03, 0);
  MeasuredState m;
  m.q = s.q;
  m.base_in_world = base;
  m.base_in_world.translation() += world_offset;
  for (int leg = 0; leg < kLegs; ++leg) m.feet_in_world.col(leg) = m.base_in_world * Eigen::Vector3d(feet.col(leg));
  m.feet_in_world.row(2).setConstant(robot.foot_radius);
  const Eigen::Vector2d plan_foot = m.feet_in_world.col(kLeg).head<2>();
  m.feet_in_world(1, kLeg) += kOff;

  // The target of RH per tick, for a foot-placement gain and a touch-down speed.
  const auto targets = [&](double gain, double speed) {
    StanceTrackingGains g;
    g.foot_placement_gain = gain;
    g.touchdown_speed_mps = speed;
    g.touchdown_search_ticks = 0;  // stands at the flag: the swing hangs 10 mm up, near enough to stand early
    TrackingController c(robot, test::robotConfig(), plan, g);
    c.start(m);
    std::vector<Eigen::Vector3d> out{c.footTargets().col(kLeg)};
    for (int k = 1; k < int(plan.ticks.size()); ++k) {
      c.torques(k, 1.0, m);
      out.push_back(c.footTargets().col(kLeg));
    }
    return out;
  };
  const auto none = targets(0, 0), half = targets(0.5, 0), full = targets(1, 0), soft = targets(0.5, 0.2);
  // Lift-off: where the engine has the foot, whatever the gain.
  for (const auto* t : {&none, &half, &full}) EXPECT_NEAR(((*t)[kLift] - Eigen::Vector3d(m.feet_in_world.col(kLeg))).head<2>().norm(), 0.0, 1e-3);
  // The last tick in the air: 0, 1/2 and all of the 10 mm taken back (smoothstep at 40 / 41).
  const double blend = [] { const double p = 40.0 / 41.0; return p * p * (3 - 2 * p); }();
  EXPECT_NEAR(none[kLand - 1].y() - plan_foot.y(), kOff, 1e-9);
  EXPECT_NEAR(half[kLand - 1].y() - plan_foot.y(), kOff * (1 - 0.5 * blend), 1e-9);
  EXPECT_NEAR(full[kLand - 1].y() - plan_foot.y(), kOff * (1 - blend), 1e-9);
  EXPECT_NEAR(full[kLand - 1].x(), plan_foot.x(), 1e-9);  // only the error is corrected
  // Half way through the swing, half of the correction (smoothstep at 21 / 41, just past 1/2).
  EXPECT_GT(kOff - (full[70].y() - plan_foot.y()), 0.45 * kOff);
  EXPECT_LT(kOff - (full[70].y() - plan_foot.y()), 0.6 * kOff);
  // Touch-down: the swing is 10 mm up; at once it is on the ground, at 0.2 m/s it comes down 1 mm a tick.
  EXPECT_NEAR(none[kLand - 1].z(), robot.foot_radius + kRaise, 1e-4);
  EXPECT_NEAR(none[kLand].z(), robot.foot_radius, 1e-12);
  for (int k = kLand; k < kLand + 12; ++k)
    EXPECT_NEAR(soft[std::size_t(k)].z(), std::max(robot.foot_radius, soft[std::size_t(k - 1)].z() - 0.2 / kHz), 1e-12) << k;
  EXPECT_GT(soft[kLand + 5].z(), robot.foot_radius + 0.003);
  EXPECT_NEAR(soft[kLand + 12].z(), robot.foot_radius, 1e-12);
  // A foot the plan sets down while the engine has it 10 mm up keeps the stiff swing PD until it
  // is within landing_height_m of the ground; on the ground, the standing legs' soft PD either way.
  MeasuredState in_air = m;
  in_air.q.segment<3>(kJointsPerLeg * kLeg) = *raised;
  in_air.feet_in_world(2, kLeg) = robot.foot_radius + kRaise;
  const auto landing = [&](double height, const MeasuredState& at_touch_down) {
    StanceTrackingGains g;
    g.landing_height_m = height;
    g.touchdown_search_ticks = 0;
    g.least_load_counts_pd = g.pd_in_distribution = false;  // the feet's forces then do not depend on the PD
    TrackingController c(robot, test::robotConfig(), plan, g);
    c.start(m);
    for (int k = 1; k < kLand; ++k) c.torques(k, 1.0, k < kLift ? m : in_air);
    return c.torques(kLand, 1.0, at_touch_down);
  };
  const JointVector soft_in_air = landing(0, in_air), stiff_in_air = landing(0.002, in_air);
  EXPECT_GT((stiff_in_air - soft_in_air).segment<3>(kJointsPerLeg * kLeg).norm(), 1.0);
  EXPECT_LT((stiff_in_air - soft_in_air).head<kJointsPerLeg * kLeg>().norm(), 1e-9) << "only the landing leg's gains change";
  EXPECT_LT((landing(0, m) - landing(0.002, m)).norm(), 1e-9) << "a foot on the ground has landed";
  // Out of range: refused.
  StanceTrackingGains bad;
  bad.foot_placement_gain = 1.5;
  EXPECT_THROW(TrackingController(robot, test::robotConfig(), plan, bad), std::invalid_argument);
  bad = StanceTrackingGains{};
  bad.touchdown_speed_mps = -0.1;
  EXPECT_THROW(TrackingController(robot, test::robotConfig(), plan, bad), std::invalid_argument);
  bad = StanceTrackingGains{};
  bad.landing_height_m = -0.001;
  EXPECT_THROW(TrackingController(robot, test::robotConfig(), plan, bad), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(PhysicsSimulation, Engines, ::testing::Values(PhysicsEngineKind::Bullet, PhysicsEngineKind::Mujoco),
                         engineParamName);

TEST(PhysicsSimulation, RollingIsNotSlip) {
  // A 3 cm sphere rolling 1 mm along x turns by 1/30 rad about y: its contact point stays put.
  const double r = 0.03, dx = 0.001;
  MeasuredState a, b;
  b.time_s = 0.001;
  for (int leg = 0; leg < kLegs; ++leg) a.shank_rotation_in_world[std::size_t(leg)].setIdentity();
  b.shank_rotation_in_world = a.shank_rotation_in_world;
  b.shank_rotation_in_world[0] = Eigen::AngleAxisd(dx / r, Eigen::Vector3d::UnitY()).toRotationMatrix();
  b.feet_in_world.col(0).x() = dx;
  EXPECT_NEAR(contactPointSlide(a, b, 0, r), 0.0, 1e-9);
  // Turned the other way, it skids twice the distance; sliding without turning, once.
  b.shank_rotation_in_world[0] = Eigen::AngleAxisd(-dx / r, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_NEAR(contactPointSlide(a, b, 0, r), 2 * dx, 1e-9);
  b.shank_rotation_in_world[0].setIdentity();
  EXPECT_NEAR(contactPointSlide(a, b, 0, r), dx, 1e-12);
  // Lifting straight up slides nothing.
  b.feet_in_world.col(0) = Eigen::Vector3d(0, 0, 0.01);
  EXPECT_NEAR(contactPointSlide(a, b, 0, r), 0.0, 1e-12);
}

TEST(PhysicsSimulation, ContactDropoutsShorterThanTheBridgeAreOneContact) {
  // Foot 0 slides 1 mm per step along x under 100 N; its force drops to 0 for `drop` steps.
  auto run = [](int bridge, int drop, int& phases, double& first_slip) {
    ContactTracker contacts(0.03, 20, 5, {}, bridge);
    MeasuredState m;
    for (int leg = 0; leg < kLegs; ++leg) m.shank_rotation_in_world[std::size_t(leg)].setIdentity();
    m.foot_normal_force_n = Eigen::Vector4d::Constant(100);
    contacts.reset(m);
    phases = 0;
    first_slip = -1;
    auto ended = [&](int leg, double slip) {
      if (leg != 0) return;
      if (phases++ == 0) first_slip = slip;
    };
    for (int step = 1; step <= 20; ++step) {
      m.time_s = 0.001 * step;
      m.feet_in_world.col(0).x() = 0.001 * step;
      m.foot_normal_force_n[0] = step > 10 && step <= 10 + drop ? 0.0 : 100.0;
      contacts.update(m, ended);
    }
    m.foot_normal_force_n[0] = 0;
    for (int step = 0; step < bridge; ++step) contacts.update(m, ended);
  };
  int phases = 0;
  double slip = 0;
  // Bridged: one phase, every step's slide counted (20 steps and the bridge's, all 1 mm).
  run(5, 1, phases, slip);
  EXPECT_EQ(phases, 1);
  EXPECT_NEAR(slip, 0.020, 1e-9);
  run(5, 4, phases, slip);
  EXPECT_EQ(phases, 1);
  // As long as the bridge: the phase ends at the dropout's first step, its slide not counted.
  run(5, 5, phases, slip);
  EXPECT_EQ(phases, 2) << "the force came back over 20 N after the dropout: a second phase";
  EXPECT_NEAR(slip, 0.010, 1e-9);
  // No bridge (1 step): a single step at 0 N ends the contact.
  run(1, 1, phases, slip);
  EXPECT_EQ(phases, 2);
  EXPECT_NEAR(slip, 0.010, 1e-9);
}

TEST(PhysicsSimulation, StandingPdShareKeepsTheFootInsideTheFrictionCone) {
  // A leg whose Jacobian is the identity: the PD's ground force is -tau. 20 N on the foot, mu 0.5.
  const Eigen::Matrix3d j = Eigen::Matrix3d::Identity(), r = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d f(0, 0, 20);
  EXPECT_EQ(jointPdShareWithinFriction(j, r, Eigen::Vector3d(-5, 0, 0), f, 0.5), 1.0) << "5 N along the ground fits";
  EXPECT_NEAR(jointPdShareWithinFriction(j, r, Eigen::Vector3d(-20, 0, 0), f, 0.5), 0.5, 1e-5) << "20 N: half of it reaches the cone";
  EXPECT_NEAR(jointPdShareWithinFriction(j, r, Eigen::Vector3d(0, 0, 30), f, 0.5), 2.0 / 3.0, 1e-5) << "lifting the foot off";
  EXPECT_EQ(jointPdShareWithinFriction(j, r, Eigen::Vector3d(-5, 0, 0), Eigen::Vector3d(15, 0, 20), 0.5), 1.0)
      << "the distribution's force alone slides: the PD is left alone";
  EXPECT_EQ(jointPdShareWithinFriction(Eigen::Matrix3d::Zero(), r, Eigen::Vector3d(-20, 0, 0), f, 0.5), 1.0) << "singular leg";
  // On a slope the cone is about the ground's normal: 20 N along the plane's normal, the same cases.
  GroundPlane slope;
  slope.pitch_rad = 0.2;
  const Eigen::Vector3d n = slope.normal(), t = Eigen::Vector3d::UnitY().cross(n).normalized();
  EXPECT_NEAR(jointPdShareWithinFriction(j, r, Eigen::Vector3d(-20 * t), 20 * n, 0.5, slope), 0.5, 1e-5);
}

TEST(PhysicsSimulation, JointPdInTheDistributionKeepsEveryStandingFootInsideItsCone) {
  // The nominal pose held; the engine's base 3 cm to the left of the plan's with the feet where
  // they stood. The standing legs' PD and the base's wrench both pull it back: added on top of the
  // distribution (the default) the feet's forces leave their cones; counted inside it, with the
  // friction active set, every foot's force (what the torques ask of the ground) stays inside.
  const RobotModel& robot = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  const Snapshot s = nominal();
  const Trajectory plan = heldPose(s, 20, 200);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = s.base_orientation_in_world.normalized().toRotationMatrix();
  base.translation() = s.base_position_in_world;
  FootPositions feet;
  forwardKinematics(robot, s.q, feet);
  MeasuredState m;
  m.q = s.q;
  m.base_in_world = base;
  for (int leg = 0; leg < kLegs; ++leg) m.feet_in_world.col(leg) = base * Eigen::Vector3d(feet.col(leg));
  MeasuredState pushed = m;
  pushed.base_in_world.translation().y() += 0.03;
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto q = inverseKinematicsLeg(robot, leg, pushed.base_in_world.inverse() * Eigen::Vector3d(m.feet_in_world.col(leg)));
    ASSERT_TRUE(q.has_value());
    pushed.q.segment<3>(kJointsPerLeg * leg) = *q;
  }
  // The ground force on each foot that torques tau ask for: -J^-T (tau - the legs' own weight).
  LegJacobians jacobians;
  forwardKinematics(robot, pushed.q, feet, &jacobians);
  const Eigen::Matrix3d rotation = pushed.base_in_world.linear();
  const JointVector legs_weight = contactFeedforwardTorques(robot, config, pushed.q, rotation, ContactForces::Zero());
  const double mu = StanceTrackingGains{}.friction_margin * config.friction_coefficient;
  const auto worst_friction_ratio = [&](bool in_distribution) {
    StanceTrackingGains g;
    g.pd_in_distribution = g.friction_active_set = in_distribution;
    TrackingController c(robot, config, plan, g);
    c.start(m);
    const JointVector tau = c.torques(5, 1.0, pushed);
    double worst = 0;
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d t = (tau - legs_weight).segment<3>(kJointsPerLeg * leg);
      const Eigen::Vector3d f = rotation * Eigen::Vector3d(-jacobians[std::size_t(leg)].transpose().partialPivLu().solve(t));
      EXPECT_GT(f.z(), 0) << "leg " << leg;
      worst = std::max(worst, f.head<2>().norm() / (mu * f.z()));
    }
    return worst;
  };
  EXPECT_GT(worst_friction_ratio(false), 1.05) << "on top of the distribution the PD pushes a foot out of its cone";
  EXPECT_LE(worst_friction_ratio(true), 1 + 1e-6);
}

TEST(PhysicsSimulation, SimCsvRoundTrips) {
  SimulationOptions options;
  options.settle_seconds = 0.05;
  const SimulationResult r = simulateTrajectory(test::robotModel(), test::robotConfig(), heldPose(nominal(), 20, 200.0), options);
  const std::string path = (std::filesystem::temp_directory_path() / ("latentwalk-sim-" + std::to_string(getpid()) + ".csv")).string();
  std::ofstream(path) << simulationCsv(r);
  const std::vector<SimulationRow> rows = readSimulationCsv(path);
  ASSERT_EQ(rows.size(), r.rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].tick, r.rows[k].tick);
    EXPECT_LT((rows[k].measured.q - r.rows[k].measured.q).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((rows[k].measured.base_in_world.matrix() - r.rows[k].measured.base_in_world.matrix()).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((rows[k].mean_foot_force_in_world - r.rows[k].mean_foot_force_in_world).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_EQ(rows[k].contact, r.rows[k].contact);
    EXPECT_EQ(rows[k].plan_standing, r.rows[k].plan_standing);
  }
  // A damaged file is one clear error naming the file, line and column.
  std::string text = simulationCsv(r);
  text.replace(text.find('\n') + 1, 1, "x");
  std::ofstream(path) << text;
  try {
    readSimulationCsv(path);
    ADD_FAILURE() << "a damaged sim.csv was read";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find(":2: column 'tick'"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "tick,t\n0,0\n";
  EXPECT_THROW(readSimulationCsv(path), CsvError);
  std::filesystem::remove(path);
}

TEST(PhysicsSimulation, EngineNamesRoundTrip) {
  EXPECT_EQ(engineFromName("bullet"), PhysicsEngineKind::Bullet);
  EXPECT_EQ(engineFromName("mujoco"), PhysicsEngineKind::Mujoco);
  EXPECT_FALSE(engineFromName("ode").has_value());
}

TEST(PhysicsSimulation, RejectsTimesThatDoNotIncrease) {
  Trajectory traj = heldPose(nominal(), 3, 200.0);
  traj.ticks[2].time = traj.ticks[1].time;
  EXPECT_THROW(simulateTrajectory(test::robotModel(), test::robotConfig(), traj, SimulationOptions{}), std::invalid_argument);
}

}  // namespace lw
