// Forward kinematics against URDF origins composed by hand, mirror symmetry, and Jacobians.
#include <gtest/gtest.h>

#include <numbers>

#include "kinematics.h"
#include "random.h"
#include "test_support.h"

namespace lw {
namespace {
// A URDF <origin xyz rpy>: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d origin(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX())).toRotationMatrix();
  t.translation() << x, y, z;
  return t;
}
Eigen::Isometry3d revolute(double axis_x, double q) {  // every leg joint axis is +-x in its frame
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(q, Eigen::Vector3d(axis_x, 0, 0)).toRotationMatrix();
  return t;
}
constexpr double kRoll = 2.61799387799, kHalfPi = 1.57079632679, kPi = 3.14159265359;

// LF: base_LF_HAA, LF_HAA (+x), LF_HIP_LF_hip_fixed, LF_hip_fixed_LF_HFE, LF_HFE (+x),
// LF_THIGH_LF_thigh_fixed, LF_thigh_fixed_LF_KFE, LF_KFE (+x), LF_shank_LF_shank_fixed,
// LF_shank_fixed_LF_FOOT.
Eigen::Vector3d handLF(const Eigen::Vector3d& q) {
  return (origin(0.2999, 0.104, 0, kRoll, 0, 0) * revolute(1, q[0]) * origin(0, 0, 0, -kRoll, 0, 0) *
          origin(0.0599, 0.08381, 0, 0, 0, kHalfPi) * revolute(1, q[1]) * origin(0, 0, 0, 0, 0, -kHalfPi) *
          origin(0, 0.1003, -0.285, 0, 0, kHalfPi) * revolute(1, q[2]) * origin(0, 0, 0, 0, 0, -kHalfPi) *
          origin(0.08795, 0.01305, -0.33797, 0, 0, 0)).translation();
}
// RH: base_RH_HAA, RH_HAA (-x), RH_HIP_RH_hip_fixed, RH_hip_fixed_RH_HFE, RH_HFE (-x),
// RH_THIGH_RH_thigh_fixed, RH_thigh_fixed_RH_KFE, RH_KFE (-x), RH_shank_RH_shank_fixed,
// RH_shank_fixed_RH_FOOT.
Eigen::Vector3d handRH(const Eigen::Vector3d& q) {
  return (origin(-0.2999, -0.104, 0, kRoll, 0, -kPi) * revolute(-1, q[0]) * origin(0, 0, 0, kRoll, 0, -kPi) *
          origin(-0.0599, -0.08381, 0, 0, 0, -kHalfPi) * revolute(-1, q[1]) * origin(0, 0, 0, 0, 0, kHalfPi) *
          origin(0, -0.1003, -0.285, 0, 0, -kHalfPi) * revolute(-1, q[2]) * origin(0, 0, 0, 0, 0, kHalfPi) *
          origin(-0.08795, -0.01305, -0.33797, 0, 0, 0)).translation();
}

JointVector randomPose(Rng& rng, const RobotModel& m) {
  JointVector q;
  for (int j = 0; j < kJoints; ++j) q[j] = rng.uniform(m.lower_limit[j], m.upper_limit[j]);
  return q;
}
}  // namespace

TEST(Kinematics, FeetAtZeroMatchUrdf) {
  const RobotModel& m = test::robotModel();
  FootPositions feet;
  forwardKinematics(m, JointVector::Zero(), feet);
  // Sums of the URDF translations (all rotations cancel at q = 0).
  EXPECT_LT((feet.col(LF) - Eigen::Vector3d(0.44775, 0.30116, -0.62297)).norm(), 1e-9) << feet.col(LF).transpose();
  EXPECT_LT((feet.col(RH) - Eigen::Vector3d(-0.44775, -0.30116, -0.62297)).norm(), 1e-9) << feet.col(RH).transpose();
  EXPECT_LT((feet.col(LF) - handLF(Eigen::Vector3d::Zero())).norm(), 1e-9);
  EXPECT_LT((feet.col(RH) - handRH(Eigen::Vector3d::Zero())).norm(), 1e-9);
}

TEST(Kinematics, HipFlexionQuarterTurn) {
  const RobotModel& m = test::robotModel();
  // LF HFE = pi/2 about +y (base) at the HFE origin (0.3598, 0.18781, 0): the HFE->foot vector
  // (0.08795, 0.11335, -0.62297) turns into (-0.62297, 0.11335, -0.08795).
  const Eigen::Vector3d q(0, std::numbers::pi / 2, 0);
  const Eigen::Vector3d foot = footPosition(m, LF, q);
  EXPECT_LT((foot - Eigen::Vector3d(-0.26317, 0.30116, -0.08795)).norm(), 1e-9) << foot.transpose();
  EXPECT_LT((foot - handLF(q)).norm(), 1e-9);
}

TEST(Kinematics, GeneralPosesMatchHandComposition) {
  const RobotModel& m = test::robotModel();
  Rng rng(21);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d q(rng.uniform(-1, 1), rng.uniform(-3, 3), rng.uniform(-3, 3));
    EXPECT_LT((footPosition(m, LF, q) - handLF(q)).norm(), 1e-9);
    EXPECT_LT((footPosition(m, RH, q) - handRH(q)).norm(), 1e-9);
  }
}

TEST(Kinematics, MirrorSymmetry) {
  const RobotModel& m = test::robotModel();
  const Eigen::Vector3d lr(1, -1, 1), fb(-1, 1, 1);  // reflections y -> -y and x -> -x
  FootPositions feet;
  forwardKinematics(m, JointVector::Zero(), feet);
  EXPECT_LT((feet.col(RF) - feet.col(LF).cwiseProduct(lr)).norm(), 1e-12);
  EXPECT_LT((feet.col(RH) - feet.col(LH).cwiseProduct(lr)).norm(), 1e-12);
  EXPECT_LT((feet.col(LH) - feet.col(LF).cwiseProduct(fb)).norm(), 1e-12);
  Rng rng(5);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d q(rng.uniform(-0.6, 0.6), rng.uniform(-1.5, 1.5), rng.uniform(-2.7, 2.7));
    // Left-right: HAA changes sign, HFE and KFE keep theirs (their axes are +y on both sides).
    const Eigen::Vector3d q_lr(-q[0], q[1], q[2]);
    EXPECT_LT((footPosition(m, RF, q_lr) - footPosition(m, LF, q).cwiseProduct(lr)).norm(), 1e-12);
    EXPECT_LT((footPosition(m, RH, q_lr) - footPosition(m, LH, q).cwiseProduct(lr)).norm(), 1e-12);
    // Front-back: HAA keeps its sign, HFE and KFE change theirs (1e-9: the URDF rounds pi).
    const Eigen::Vector3d q_fb(q[0], -q[1], -q[2]);
    EXPECT_LT((footPosition(m, LH, q_fb) - footPosition(m, LF, q).cwiseProduct(fb)).norm(), 1e-9);
  }
}

TEST(Kinematics, JacobiansMatchCentralDifferences) {
  const RobotModel& m = test::robotModel();
  Rng rng(8);
  const double h = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const JointVector q = randomPose(rng, m);
    FootPositions feet;
    LegJacobians jac;
    forwardKinematics(m, q, feet, &jac);
    for (int leg = 0; leg < kLegs; ++leg) {
      Eigen::Matrix3d fd;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d plus = legJoints(q, leg), minus = plus;
        plus[k] += h;
        minus[k] -= h;
        fd.col(k) = (footPosition(m, leg, plus) - footPosition(m, leg, minus)) / (2 * h);
      }
      EXPECT_LT((jac[leg] - fd).cwiseAbs().maxCoeff(), 1e-6) << kLegNames[leg];
      Eigen::Matrix3d single;
      EXPECT_LT((footPosition(m, leg, legJoints(q, leg), &single) - feet.col(leg)).norm(), 1e-15);
      EXPECT_LT((single - jac[leg]).norm(), 1e-15);
    }
  }
}

TEST(Kinematics, BodyPosesCarryTheFeet) {
  const RobotModel& m = test::robotModel();
  Rng rng(9);
  const JointVector q = randomPose(rng, m);
  BodyPoses poses;
  bodyPoses(m, q, poses);
  FootPositions feet;
  forwardKinematics(m, q, feet);
  EXPECT_TRUE(poses[0].isApprox(Eigen::Isometry3d::Identity()));
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d via_shank = poses[1 + kJointsPerLeg * leg + 2] * m.shank_to_foot[leg].translation();
    EXPECT_LT((via_shank - feet.col(leg)).norm(), 1e-12);
  }
}
}  // namespace lw
