// Minimum-norm contact forces: wrench balance, zero for lifted feet, minimality; torques -J^T f.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "kinematics.h"
#include "random.h"
#include "statics.h"
#include "test_support.h"

namespace lw {
namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}
struct Case {
  FootPositions feet;
  Eigen::Vector3d com, gravity;
};
Case randomCase(Rng& rng) {
  Case c;
  for (int leg = 0; leg < kLegs; ++leg)
    c.feet.col(leg) << (isFrontLeg(leg) ? 0.36 : -0.36) + rng.uniform(-0.05, 0.05),
        (isLeftLeg(leg) ? 0.28 : -0.28) + rng.uniform(-0.05, 0.05), -0.5 + rng.uniform(-0.05, 0.05);
  c.com << rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.05, 0.05);
  c.gravity = Eigen::AngleAxisd(rng.uniform(-0.2, 0.2), Eigen::Vector3d::UnitX()) *
              Eigen::AngleAxisd(rng.uniform(-0.2, 0.2), Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, 0, -511.4);
  return c;
}
}  // namespace

TEST(Statics, BalanceZeroSwingAndMinimumNorm) {
  Rng rng(17);
  for (int i = 0; i < 200; ++i) {
    const Case c = randomCase(rng);
    for (int swing = -1; swing < kLegs; ++swing) {  // -1: four contacts, else three
      ContactSet contact{true, true, true, true};
      if (swing >= 0) contact[swing] = false;
      const ContactForces f = minimumNormContactForces(c.feet, contact, c.com, c.gravity);
      Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
      for (int leg = 0; leg < kLegs; ++leg) {
        force += f.col(leg);
        moment += (c.feet.col(leg) - c.com).cross(f.col(leg));
      }
      EXPECT_LT((force + c.gravity).norm(), 1e-9);
      EXPECT_LT(moment.norm(), 1e-9);
      if (swing >= 0) {
        EXPECT_TRUE(f.col(swing).isZero(0.0));
      }
      // Grasp matrix of the contact feet and its null space (internal forces).
      const int n = swing >= 0 ? 3 : 4;
      Eigen::MatrixXd grasp(6, 3 * n);
      Eigen::VectorXd stacked(3 * n);
      for (int leg = 0, k = 0; leg < kLegs; ++leg) {
        if (!contact[leg]) continue;
        grasp.block<3, 3>(0, 3 * k).setIdentity();
        grasp.block<3, 3>(3, 3 * k) = skew(c.feet.col(leg) - c.com);
        stacked.segment<3>(3 * k++) = f.col(leg);
      }
      const Eigen::MatrixXd null = grasp.fullPivLu().kernel();
      ASSERT_EQ(null.cols(), 3 * n - 6);
      EXPECT_LT((null.transpose() * stacked).norm(), 1e-9 * stacked.norm());  // orthogonal to null space
      for (int t = 0; t < 5; ++t) {
        const Eigen::VectorXd v = null * Eigen::VectorXd::Random(null.cols());
        EXPECT_GT((stacked + v).norm(), stacked.norm());
        EXPECT_LT((grasp * (stacked + v) - grasp * stacked).norm(), 1e-9);  // v really is internal
      }
    }
  }
}

TEST(Statics, SymmetricStanceSharesWeightEqually) {
  FootPositions feet;
  feet << 0.35, 0.35, -0.35, -0.35, 0.28, -0.28, 0.28, -0.28, -0.5, -0.5, -0.5, -0.5;
  const ContactForces f = minimumNormContactForces(feet, {true, true, true, true}, Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d(0, 0, -400));
  for (int leg = 0; leg < kLegs; ++leg) EXPECT_LT((f.col(leg) - Eigen::Vector3d(0, 0, 100)).norm(), 1e-9);
  const ContactForces none = minimumNormContactForces(feet, {false, false, false, false}, Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d(0, 0, -400));
  EXPECT_TRUE(none.isZero(0.0));
}

TEST(Statics, TorquesAreMinusJacobianTransposeForces) {
  const RobotModel& m = test::robotModel();
  Rng rng(3);
  JointVector q;
  for (int j = 0; j < kJoints; ++j) q[j] = rng.uniform(m.lower_limit[j], m.upper_limit[j]);
  FootPositions feet;
  LegJacobians jac;
  forwardKinematics(m, q, feet, &jac);
  ContactForces f = ContactForces::Random() * 100;
  const JointVector tau = staticJointTorques(jac, f);
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d expected = -jac[leg].transpose() * f.col(leg);
    EXPECT_LT((tau.segment<3>(3 * leg) - expected).norm(), 1e-12);
    // Virtual work: a small joint motion dq moves the foot by J dq; the force does f.(J dq) = -tau.dq.
    const Eigen::Vector3d dq = Eigen::Vector3d::Random();
    EXPECT_NEAR(f.col(leg).dot(jac[leg] * dq), -tau.segment<3>(3 * leg).dot(dq), 1e-9);
  }
}
TEST(Statics, CrossProductMatrixIsTheCrossProduct) {
  const Eigen::Vector3d v(0.3, -1.2, 2.5), w(-0.7, 0.4, 1.1);
  EXPECT_LT((crossProductMatrix(v) * w - v.cross(w)).norm(), 1e-15);
  EXPECT_LT((crossProductMatrix(v) + crossProductMatrix(v).transpose()).norm(), 1e-15);
}

}  // namespace lw
