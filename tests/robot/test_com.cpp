// Whole-body CoM against an independent sum over every URDF link (parsed here with urdfdom).
#include <gtest/gtest.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "kinematics.h"
#include "random.h"
#include "test_support.h"

namespace lw {
namespace {
Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() << p.position.x, p.position.y, p.position.z;
  return t;
}

// Mass-weighted inertial origins of every link, each link's chain walked up to the base.
std::pair<double, Eigen::Vector3d> urdfCenterOfMass(const urdf::ModelInterface& urdf, const JointVector& q) {
  double mass = 0;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  for (const auto& [name, link] : urdf.links_) {
    if (!link->inertial) continue;
    const Eigen::Isometry3d base_to_link = test::urdfLinkPose(name, q);
    EXPECT_EQ(urdf.getRoot()->name, "base");
    mass += link->inertial->mass;
    weighted += link->inertial->mass * (base_to_link * toIsometry(link->inertial->origin).translation());
  }
  return {mass, weighted / mass};
}
}  // namespace

TEST(CenterOfMass, MatchesDirectSumOverUrdfLinks) {
  const RobotModel& m = test::robotModel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(m.urdf_path);
  ASSERT_TRUE(urdf);
  Rng rng(42);
  for (int i = 0; i < 50; ++i) {
    JointVector q = JointVector::Zero();
    if (i > 0)
      for (int j = 0; j < kJoints; ++j) q[j] = rng.uniform(-3.0, 3.0);
    const auto [mass, com] = urdfCenterOfMass(*urdf, q);
    EXPECT_NEAR(mass, m.total_mass, 1e-12);
    const Eigen::Vector3d model_com = centerOfMass(m, q);
    EXPECT_LT((model_com - com).norm(), 1e-12) << "q " << q.transpose() << "\nmodel " << model_com.transpose()
                                               << "\nurdf  " << com.transpose();
  }
}

TEST(CenterOfMass, LegsMoveIt) {
  // Swinging every HFE by the same angle moves the CoM: the legs carry about a fifth of the mass.
  const RobotModel& m = test::robotModel();
  JointVector q = JointVector::Zero();
  const Eigen::Vector3d c0 = centerOfMass(m, q);
  for (int leg = 0; leg < kLegs; ++leg) q[kJointsPerLeg * leg + 1] = 1.0;
  EXPECT_GT((centerOfMass(m, q) - c0).norm(), 0.01);
}
}  // namespace lw
