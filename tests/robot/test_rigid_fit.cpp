// Rigid fit (Kabsch): exact recovery of a random rotation and translation, noise, few points.
#include <gtest/gtest.h>

#include <cmath>

#include "random.h"
#include "rigid_fit.h"

namespace lw {
namespace {
constexpr ContactSet kAll{true, true, true, true};

Eigen::Isometry3d randomTransform(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.toRotationMatrix();
  t.translation() << rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1);
  return t;
}

// Feet roughly where ANYmal's are, a little off a plane so that four points fix the rotation well.
FootPositions feet(Rng& rng) {
  FootPositions f;
  f << 0.36, 0.36, -0.36, -0.36, 0.28, -0.28, 0.28, -0.28, -0.5, -0.5, -0.5, -0.5;
  for (int leg = 0; leg < kLegs; ++leg) f.col(leg) += Eigen::Vector3d(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
  return f;
}

FootPositions apply(const Eigen::Isometry3d& t, const FootPositions& f) { return t * f.colwise().homogeneous(); }

double transformError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) { return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff(); }
}  // namespace

TEST(RigidFit, RecoversARandomTransformFromFourPoints) {
  Rng rng(21);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d truth = randomTransform(rng);
    const FootPositions from = feet(rng);
    const RigidFit fit = fitRigidTransform(from, apply(truth, from), kAll);
    EXPECT_LT(transformError(fit.transform, truth), 1e-9) << trial;
    EXPECT_LT(fit.rms_residual, 1e-9) << trial;
    EXPECT_NEAR(fit.transform.linear().determinant(), 1.0, 1e-12) << trial;
  }
}

TEST(RigidFit, RecoversItFromThreePoints) {
  Rng rng(22);
  for (int lifted = 0; lifted < kLegs; ++lifted) {
    const Eigen::Isometry3d truth = randomTransform(rng);
    const FootPositions from = feet(rng);
    FootPositions to = apply(truth, from);
    to.col(lifted) += Eigen::Vector3d(0.3, -0.2, 0.5);  // the unused foot must not matter
    ContactSet use = kAll;
    use[lifted] = false;
    const RigidFit fit = fitRigidTransform(from, to, use);
    EXPECT_LT(transformError(fit.transform, truth), 1e-9) << "without leg " << lifted;
    EXPECT_LT(fit.rms_residual, 1e-9) << "without leg " << lifted;
  }
}

TEST(RigidFit, NoiseLeavesAResidual) {
  Rng rng(23);
  const Eigen::Isometry3d truth = randomTransform(rng);
  const FootPositions from = feet(rng);
  FootPositions to = apply(truth, from);
  for (int leg = 0; leg < kLegs; ++leg) to.col(leg) += 0.005 * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  const RigidFit fit = fitRigidTransform(from, to, kAll);
  EXPECT_GT(fit.rms_residual, 1e-4);
  EXPECT_LT(fit.rms_residual, 0.02);
  EXPECT_LT(transformError(fit.transform, truth), 0.1);  // still close to the truth
  // The residual is the RMS of the fitted transform's misses.
  double sq = 0;
  for (int leg = 0; leg < kLegs; ++leg) sq += (fit.transform * from.col(leg) - to.col(leg)).squaredNorm();
  EXPECT_NEAR(fit.rms_residual, std::sqrt(sq / kLegs), 1e-12);
  // And it is the least-squares optimum: the true transform misses by more.
  double sq_truth = 0;
  for (int leg = 0; leg < kLegs; ++leg) sq_truth += (truth * from.col(leg) - to.col(leg)).squaredNorm();
  EXPECT_LE(fit.rms_residual, std::sqrt(sq_truth / kLegs) + 1e-12);
}

TEST(RigidFit, MirroredPointsStillGiveARotation) {
  Rng rng(24);
  const FootPositions from = feet(rng);
  FootPositions to = from;
  to.row(1) *= -1;  // a reflection: the best proper rotation cannot reach it
  const RigidFit fit = fitRigidTransform(from, to, kAll);
  EXPECT_NEAR(fit.transform.linear().determinant(), 1.0, 1e-12);
  EXPECT_GT(fit.rms_residual, 1e-3);
}

TEST(RigidFit, TwoPointsTranslateOnly) {
  Rng rng(25);
  const FootPositions from = feet(rng);
  const Eigen::Vector3d shift(0.1, -0.2, 0.3);
  const FootPositions to = from.colwise() + shift;
  const RigidFit fit = fitRigidTransform(from, to, ContactSet{true, false, false, true});
  EXPECT_TRUE(fit.transform.linear().isIdentity(1e-15));
  EXPECT_LT((fit.transform.translation() - shift).norm(), 1e-12);
  EXPECT_LT(fit.rms_residual, 1e-12);
  const RigidFit none = fitRigidTransform(from, to, ContactSet{false, false, false, false});
  EXPECT_TRUE(none.transform.matrix().isIdentity(0));
  EXPECT_EQ(none.rms_residual, 0.0);
}

TEST(RigidFit, WeightsOfZeroAndOneAreTheUnweightedFitAndASmallWeightPullsLess) {
  Rng rng(26);
  const FootPositions from = feet(rng);
  FootPositions to = from;
  to.col(3) += Eigen::Vector3d(0.0, 0.0, 0.05);  // one foot 5 cm off: the fit tilts towards it
  const ContactSet use{true, true, false, true};
  const RigidFit binary = fitRigidTransform(from, to, use);
  const RigidFit unit = fitRigidTransform(from, to, Eigen::Vector4d(1, 1, 0, 1));
  EXPECT_TRUE(binary.transform.matrix() == unit.transform.matrix());  // bit for bit
  EXPECT_EQ(binary.rms_residual, unit.rms_residual);
  // Scaling every weight changes nothing.
  const RigidFit scaled = fitRigidTransform(from, to, Eigen::Vector4d(3, 3, 0, 3));
  EXPECT_TRUE(scaled.transform.matrix().isApprox(unit.transform.matrix(), 1e-12));
  // The off foot with a small weight among four: the fit follows the other three more closely.
  const Eigen::Vector4d all_full(1, 1, 1, 1), off_light(1, 1, 1, 0.05);
  const RigidFit full = fitRigidTransform(from, to, all_full), light = fitRigidTransform(from, to, off_light);
  auto errorOnTheGoodFeet = [&](const RigidFit& f) {
    double e = 0;
    for (int leg = 0; leg < 3; ++leg) e += (f.transform * Eigen::Vector3d(from.col(leg)) - Eigen::Vector3d(to.col(leg))).norm();
    return e;
  };
  EXPECT_LT(errorOnTheGoodFeet(light), 0.2 * errorOnTheGoodFeet(full));
  EXPECT_GT(errorOnTheGoodFeet(full), 1e-3);
}

}  // namespace lw
