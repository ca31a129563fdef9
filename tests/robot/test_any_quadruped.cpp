// Any quadruped: every config in assets/robots/ through the robot room and the sampler.
// FK against the URDF walked independently, IK round trips on the configured knee branch,
// the nominal stance, the sampler's acceptance per stance, the LP against the support polygon
// (and the LP's torque threshold with Go1's per-joint-type limits), a sampler that gives up instead of hanging, and
// models refused for another robot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "dataset.h"
#include "inverse_kinematics.h"
#include "kinematics.h"
#include "model_file.h"
#include "model_setup.h"
#include "random.h"
#include "sampling.h"
#include "stability_lp.h"
#include "stance.h"
#include "statics.h"
#include "support_polygon.h"
#include "test_support.h"

namespace lw {
namespace {

class AnyQuadruped : public ::testing::TestWithParam<std::string> {
 protected:
  const RobotConfig& config() const { return test::robotConfig(GetParam()); }
  const RobotModel& model() const { return test::robotModel(GetParam()); }
};

TEST(AnyQuadrupedConfigs, EveryConfigLoadsUnderItsOwnName) {
  const std::vector<std::string> names = knownRobots(app::assetsDirectory());
  for (const char* shipped : {"anymal_b", "anymal_c", "go1"})  // and any config a user adds
    EXPECT_NE(std::find(names.begin(), names.end(), shipped), names.end()) << shipped;
  std::set<std::uint64_t> hashes;
  for (const std::string& name : names) {
    const RobotConfig c = loadRobotConfig(robotConfigPath(app::assetsDirectory(), name));
    EXPECT_EQ(c.name, name);
    EXPECT_FALSE(c.display_name.empty());
    hashes.insert(c.hash);
    EXPECT_EQ(robotNamedByHash(app::assetsDirectory(), c.hash), name);
  }
  EXPECT_EQ(hashes.size(), names.size());
  try {
    robotConfigPath(app::assetsDirectory(), "spot");
    ADD_FAILURE() << "an unknown robot name must be refused";
  } catch (const RobotConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown robot 'spot' (known: "), std::string::npos) << e.what();
  }
}

TEST(AnyQuadrupedConfigs, NamingThatGivesTwoSlotsOneNameIsRefused) {
  std::ifstream in(robotConfigPath(app::assetsDirectory(), "go1"));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string from = "\"HFE\": \"thigh_joint\"";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "\"HFE\": \"hip_joint\"");
  try {
    parseRobotConfig(text, "twin.json");
    ADD_FAILURE() << "HAA and HFE named alike must be refused";
  } catch (const RobotConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("the naming gives two slots the URDF name 'FL_hip_joint'"), std::string::npos) << e.what();
  }
}

TEST(AnyQuadrupedConfigs, Go1IsNamedAndBentItsOwnWay) {
  const RobotConfig& c = test::robotConfig("go1");
  EXPECT_EQ(c.naming.jointName(LF, 0), "FL_hip_joint");
  EXPECT_EQ(c.naming.jointName(RH, 2), "RR_calf_joint");
  EXPECT_EQ(c.naming.footName(LH), "RL_foot");
  const RobotModel& m = test::robotModel("go1");
  EXPECT_NEAR(m.total_mass, 13.1, 0.05);
  EXPECT_EQ(m.joints[3 * LH + 2].name, "RL_calf_joint");
  for (int leg = 0; leg < kLegs; ++leg) {
    EXPECT_EQ(m.kfe_sign[std::size_t(leg)], -1.0) << "Go1's knees all bend backwards";
    EXPECT_LT(m.upper_limit[3 * leg + 2], 0.0);
  }
  EXPECT_DOUBLE_EQ(c.torqueLimit(1), 23.7);
  EXPECT_DOUBLE_EQ(c.torqueLimit(2), 35.55);
}

TEST_P(AnyQuadruped, FeetAndBodiesMatchTheUrdf) {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    JointVector q;
    for (int j = 0; j < kJoints; ++j) q[j] = rng.uniform(model().lower_limit[j], model().upper_limit[j]);
    FootPositions feet;
    forwardKinematics(model(), q, feet);
    BodyPoses poses;
    bodyPoses(model(), q, poses);
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Isometry3d foot = test::urdfLinkPose(model(), config(), config().naming.footName(leg), q);
      EXPECT_LT((foot.translation() - feet.col(leg)).norm(), 1e-12) << kLegNames[leg];
      for (int k = 0; k < kJointsPerLeg; ++k) {
        const int body = 1 + kJointsPerLeg * leg + k;
        const Eigen::Isometry3d link = test::urdfLinkPose(model(), config(), model().body_names[std::size_t(body)], q);
        EXPECT_LT((link.matrix() - poses[std::size_t(body)].matrix()).norm(), 1e-12) << model().body_names[std::size_t(body)];
      }
    }
  }
}

TEST_P(AnyQuadruped, IkRoundTripsOnTheConfiguredKneeBranch) {
  Rng rng(12);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    JointVector q;
    for (int j = 0; j < kJoints; ++j) q[j] = rng.uniform(model().lower_limit[j], model().upper_limit[j]);
    FootPositions feet;
    forwardKinematics(model(), q, feet);
    const auto back = inverseKinematics(model(), feet);
    ASSERT_TRUE(back.has_value());
    FootPositions again;
    forwardKinematics(model(), *back, again);
    EXPECT_LT((again - feet).norm(), 1e-9);
    for (int leg = 0; leg < kLegs; ++leg) EXPECT_GT((*back)[3 * leg + 2] * model().kfe_sign[std::size_t(leg)], 0.0) << kLegNames[leg];
    // Of the two HAA solutions IK may return the other one, but always one within the limits
    // when the sampled angles were.
    EXPECT_TRUE(withinJointLimits(model(), *back)) << GetParam() << " trial " << trial;
    checked += (*back - q).norm() < 1e-7;
  }
  EXPECT_GE(checked, 100) << "IK returns the sampled angles themselves for most poses";
}

TEST_P(AnyQuadruped, NominalStanceStandsAndEveryStanceIsSampled) {
  SelfCollisionChecker collisions(model(), config().self_collision_excluded_pairs);
  SamplingContext ctx{model(), config(), collisions};
  const auto nominal = nominalSnapshot(ctx);
  ASSERT_TRUE(nominal.has_value()) << GetParam() << ": the nominal stance must be reachable, in limits and collision-free";
  EXPECT_TRUE(nominal->stable);
  // The sampler's acceptance per stance (docs/robots.md: the check that the config fits).
  Rng rng(13);
  for (int stance = 0; stance < kStances; ++stance) {
    int accepted = 0;
    for (int draw = 0; draw < 200; ++draw) accepted += drawSnapshot(ctx, stance, rng).has_value();
    EXPECT_GE(accepted, 150) << GetParam() << " stance " << stance << ": acceptance " << accepted << "/200";
  }
}

TEST_P(AnyQuadruped, LpAgreesWithTheSupportPolygonWhereNothingElseBinds) {
  GenerationOptions options;
  options.samples = 1500;
  options.seed = 5;
  const Dataset data = generateDataset(model(), config(), options);
  int agree = 0, unstable = 0, torque_bound = 0, boundary = 0;
  for (int i = 0; i < data.rows; ++i) {
    const Snapshot s = loadSnapshot(data.row(i));
    const bool polygon = comInSupportPolygon(s.feet_in_base, s.contact, s.com_in_base, s.gravity_force_in_base, 0.0);
    unstable += !s.stable;
    if (polygon == s.stable) {
      ++agree;
      continue;
    }
    // A disagreement is a pose the polygon calls stable that the torque limits forbid (with
    // 100 times the limits the LP agrees again), or a CoM within rounding of the polygon's edge.
    StabilityProblem p;
    LegJacobians jacobians;
    FootPositions feet;
    forwardKinematics(model(), s.q, feet, &jacobians);
    p.feet_in_base = feet;
    p.jacobians_in_base = jacobians;
    p.contact = s.contact;
    p.com_in_base = s.com_in_base;
    p.gravity_force_in_base = s.gravity_force_in_base;
    p.ground_normal_in_base = -s.gravity_force_in_base.normalized();
    p.friction_coefficient = config().friction_coefficient;
    p.torque_limit_nm = 100.0 * torqueLimits(config());
    const bool bound = polygon && !s.stable && isStaticallyStable(p);
    torque_bound += bound;
    boundary += !bound;
  }
  EXPECT_GE(unstable, 100) << "the comparison is not trivial";
  EXPECT_LE(boundary, data.rows / 400) << "disagreements not explained by a binding torque limit";
  // Within the sampling ranges no robot's torque limits bind, Go1's included: its 23.7 N m on a
  // ~0.2 m lever carry nearly the whole 129 N weight on one leg (docs/experiments.md).
  EXPECT_EQ(torque_bound, 0);
}

// Every config in assets/robots/, a user's new one included (docs/robots.md).
INSTANTIATE_TEST_SUITE_P(Robots, AnyQuadruped, ::testing::ValuesIn(knownRobots(app::assetsDirectory())), [](const ::testing::TestParamInfo<std::string>& param_info) {
  std::string name = param_info.param;  // gtest names: letters, digits and _
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

// Three feet carry the robot with the one force distribution the statics allow, so the LP's
// torque limit has a threshold: the largest |tau| of the minimum-norm solution. Bisect it.
TEST(AnyQuadrupedLp, Go1TorqueLimitThresholdIsTheMinimumNormTorque) {
  const RobotModel& m = test::robotModel("go1");
  const RobotConfig& c = test::robotConfig("go1");
  SelfCollisionChecker collisions(m, c.self_collision_excluded_pairs);
  SamplingContext ctx{m, c, collisions};
  Rng rng(21);
  std::optional<Snapshot> s;
  for (int draw = 0; draw < 1000 && (!s || !s->stable); ++draw) s = drawSnapshot(ctx, 3, rng);  // LF up, stable by the LP
  ASSERT_TRUE(s && s->stable);
  StabilityProblem p;
  forwardKinematics(m, s->q, p.feet_in_base, &p.jacobians_in_base);
  p.contact = s->contact;
  p.com_in_base = s->com_in_base;
  p.gravity_force_in_base = s->gravity_force_in_base;
  p.ground_normal_in_base = -s->gravity_force_in_base.normalized();
  // Without friction the three normal forces are the only ones and the statics fix them: the
  // minimum-norm solution is the only one, so its largest torque is the limit's threshold.
  p.friction_coefficient = 0.0;
  const ContactForces forces = minimumNormContactForces(p.feet_in_base, p.contact, p.com_in_base, p.gravity_force_in_base);
  const double needed = staticJointTorques(p.jacobians_in_base, forces).cwiseAbs().maxCoeff();
  double lo = 0.01, hi = 1000.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    p.torque_limit_nm.setConstant(mid);
    (isStaticallyStable(p) ? hi : lo) = mid;
  }
  EXPECT_NEAR(hi, needed, 0.01 * needed) << "threshold " << hi << " N m, minimum-norm torque " << needed << " N m";
  // Go1's own limits differ per joint type (23.7 N m hip and thigh, 35.55 N m calf): scaled by
  // s, the threshold is the largest |tau_j| / limit_j, which a torque row given the wrong
  // joint type's limit would miss.
  const JointVector tau = staticJointTorques(p.jacobians_in_base, forces);
  double needed_scale = 0;
  for (int j = 0; j < kJoints; ++j) needed_scale = std::max(needed_scale, std::abs(tau[j]) / c.torqueLimit(j));
  lo = 1e-4, hi = 100.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    p.torque_limit_nm = mid * torqueLimits(c);
    (isStaticallyStable(p) ? hi : lo) = mid;
  }
  EXPECT_NEAR(hi, needed_scale, 0.01 * needed_scale);
  EXPECT_LT(needed_scale, 0.5) << "this pose uses under half of Go1's torque";
  StabilityLpPath path{};
  p.torque_limit_nm.setConstant(1.1 * needed);
  EXPECT_TRUE(isStaticallyStable(p, &path));
  EXPECT_EQ(path, StabilityLpPath::MinimumNormFeasible) << "within the limits the minimum-norm forces decide";
  p.torque_limit_nm.setConstant(0.9 * needed);
  EXPECT_FALSE(isStaticallyStable(p, &path));
  EXPECT_EQ(path, StabilityLpPath::Solver) << "beyond them Clp must prove infeasibility";
}

TEST(AnyQuadrupedSampler, GivesUpWithOneLineInsteadOfHanging) {
  RobotConfig c = test::robotConfig("anymal_b");
  c.body_height_range = {0.9, 1.0};  // far beyond ANYmal B's legs
  const RobotModel& m = test::robotModel("anymal_b");
  GenerationOptions options;
  options.samples = 50;
  options.max_draws_per_sample = 300;
  int progress_calls = 0;
  options.progress = [&](int, int) { ++progress_calls; };
  try {
    generateDataset(m, c, options);
    ADD_FAILURE() << "an unreachable body height must stop generation";
  } catch (const DatasetError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no valid pose in 300 draws"), std::string::npos) << what;
    EXPECT_NE(what.find("unreachable 300"), std::string::npos) << what;
    EXPECT_NE(what.find("body_height_range"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line";
  }
}

TEST(AnyQuadrupedModels, AModelIsRefusedForAnotherRobotNamingItsOwn) {
  const std::string go1_model = std::string(LATENTWALK_SOURCE_DIR) + "/assets/models/go1.lwmodel";
  EXPECT_NO_THROW(readModel(go1_model, test::robotConfig("go1").hash));
  try {
    app::readModelFor(go1_model, test::robotConfig("anymal_c"));
    ADD_FAILURE() << "the Go1 model must be refused for ANYmal C";
  } catch (const ModelFileError& e) {
    EXPECT_NE(std::string(e.what()).find("robot 'go1'"), std::string::npos) << e.what();
  }
  for (const std::string& name : knownRobots(app::assetsDirectory()))
    EXPECT_LE(std::filesystem::file_size(app::shippedModelPath(name)), 1u << 20) << name << ": shipped models stay under 1 MB";
}

}  // namespace
}  // namespace lw
