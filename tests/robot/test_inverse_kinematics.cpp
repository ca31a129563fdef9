// Inverse kinematics: FK -> IK -> FK round trips on the configured knee branch, and reach.
#include <gtest/gtest.h>

#include <cmath>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "random.h"
#include "test_support.h"

namespace lw {
namespace {
JointVector randomInLimits(Rng& rng, const RobotModel& m) {
  JointVector q;
  for (int j = 0; j < kJoints; ++j) q[j] = rng.uniform(m.lower_limit[j], m.upper_limit[j]);
  return q;
}
bool legWithinLimits(const RobotModel& m, int leg, const Eigen::Vector3d& q_leg) {
  const int j = kJointsPerLeg * leg;
  return (q_leg.array() >= m.lower_limit.segment<3>(j).array()).all() &&
         (q_leg.array() <= m.upper_limit.segment<3>(j).array()).all();
}
}  // namespace

TEST(InverseKinematics, RoundTripWithinLimits) {
  const RobotModel& m = test::robotModel();
  Rng rng(1234);
  int failures = 0, standing = 0;
  for (int i = 0; i < 5000; ++i) {
    const JointVector q = randomInLimits(rng, m);
    ASSERT_TRUE(withinJointLimits(m, q));
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d q_leg = legJoints(q, leg);
      const Eigen::Vector3d foot = footPosition(m, leg, q_leg);
      const auto solved = inverseKinematicsLeg(m, leg, foot);
      ASSERT_TRUE(solved.has_value()) << kLegNames[leg] << " q " << q_leg.transpose();
      const double foot_error = (footPosition(m, leg, *solved) - foot).norm();
      const double angle_error = (*solved - q_leg).cwiseAbs().maxCoeff();
      // With the foot 0.25 m or more below the hip (every standing pose: the body is 0.45-0.56 m
      // up) the in-limit solution is unique and must come back. Higher feet have a second HAA
      // solution; the documented choice is then the one nearest zero.
      const bool low_foot = foot.z() < m.ik[leg].base_to_haa.translation().z() - 0.25;
      standing += low_foot;
      bool ok = foot_error < 1e-9;
      if (low_foot) ok = ok && angle_error < 1e-7;
      else if (std::abs((*solved)[0] - q_leg[0]) > 1e-7) ok = ok && std::abs((*solved)[0]) < std::abs(q_leg[0]);
      if (!ok && ++failures <= 5)
        ADD_FAILURE() << kLegNames[leg] << " q " << q_leg.transpose() << " -> " << solved->transpose()
                      << " foot error " << foot_error;
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(standing, 5000);  // the unique-solution check covers a good share of the draws
}

// Near full knee flexion (|KFE| > pi - 2 * 0.2546 = 2.632, inside the practical range up to
// 2.7) both planar candidates have the X sign of KFE; the knee branch must still be the same.
// A regression test: choosing by the sign of KFE once returned LF (0, 0, -2.7) as
// (0, 1.681, -3.074), the same foot on the other branch.
TEST(InverseKinematics, KneeBranchNearFullFlexion) {
  const RobotModel& m = test::robotModel();
  for (int leg = 0; leg < kLegs; ++leg)
    for (int step = 0; step <= 15; ++step) {
      const double magnitude = 2.55 + 0.01 * step;
      const Eigen::Vector3d q_leg(0.0, 0.0, isFrontLeg(leg) ? -magnitude : magnitude);
      const auto solved = inverseKinematicsLeg(m, leg, footPosition(m, leg, q_leg));
      ASSERT_TRUE(solved.has_value());
      EXPECT_LT((*solved - q_leg).cwiseAbs().maxCoeff(), 1e-7) << kLegNames[leg] << " " << q_leg.transpose()
                                                               << " -> " << solved->transpose();
    }
}

// Of two HAA solutions, one within the limits must win over "nearest zero": RF
// q = (0.5870, -1.3962, -0.4333) once came back with HAA = -0.521 < -0.49.
TEST(InverseKinematics, ReturnsAnInLimitSolutionWhenOneExists) {
  const RobotModel& m = test::robotModel();
  Rng rng(1234);
  int outside = 0;
  for (int i = 0; i < 5000; ++i) {
    const JointVector q = randomInLimits(rng, m);
    for (int leg = 0; leg < kLegs; ++leg) {
      const auto solved = inverseKinematicsLeg(m, leg, footPosition(m, leg, legJoints(q, leg)));
      ASSERT_TRUE(solved.has_value());
      outside += !legWithinLimits(m, leg, *solved);
    }
  }
  EXPECT_EQ(outside, 0);
}

TEST(InverseKinematics, WholeBodyMatchesPerLeg) {
  const RobotModel& m = test::robotModel();
  Rng rng(77);
  JointVector q = randomInLimits(rng, m);
  for (int leg = 0; leg < kLegs; ++leg) q.segment<2>(kJointsPerLeg * leg + 1) << 0.8 * (isFrontLeg(leg) ? 1 : -1), isFrontLeg(leg) ? -1.2 : 1.2;
  FootPositions feet;
  forwardKinematics(m, q, feet);
  const auto solved = inverseKinematics(m, feet);
  ASSERT_TRUE(solved.has_value());
  EXPECT_LT((*solved - q).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(InverseKinematics, UnreachableFootIsNullopt) {
  const RobotModel& m = test::robotModel();
  FootPositions feet;
  forwardKinematics(m, JointVector::Zero(), feet);
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d far = feet.col(leg) + Eigen::Vector3d(0, 0, -2.0);
    EXPECT_FALSE(inverseKinematicsLeg(m, leg, far).has_value()) << kLegNames[leg];
    EXPECT_FALSE(inverseKinematicsLeg(m, leg, Eigen::Vector3d(2.0, 2.0, 0.0)).has_value()) << kLegNames[leg];
  }
  FootPositions bad = feet;
  bad.col(RH) += Eigen::Vector3d(-2.0, 0, 0);
  EXPECT_FALSE(inverseKinematics(m, bad).has_value());
}

TEST(InverseKinematics, JointLimitCheck) {
  const RobotModel& m = test::robotModel();
  JointVector q = 0.5 * (m.lower_limit + m.upper_limit);
  EXPECT_TRUE(withinJointLimits(m, q));
  q[5] = m.upper_limit[5] + 1e-6;  // RF KFE just above -0.1
  EXPECT_FALSE(withinJointLimits(m, q));
  EXPECT_FALSE(withinJointLimits(m, JointVector::Zero()));  // KFE = 0 is off both knee branches
}
}  // namespace lw
