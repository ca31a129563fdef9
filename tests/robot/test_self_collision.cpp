// Self-collision (Bullet on the URDF primitives): nominal stance free, folded/crossed legs caught.
#include <gtest/gtest.h>

#include <algorithm>

#include "inverse_kinematics.h"
#include "kinematics.h"
#include "sampling.h"
#include "test_support.h"

namespace lw {
namespace {
int body(const std::string& name) {
  const auto& names = test::robotModel().body_names;
  return int(std::find(names.begin(), names.end(), name) - names.begin());
}
JointVector nominalPose() {
  SelfCollisionChecker checker(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), checker};
  const auto s = nominalSnapshot(ctx);
  EXPECT_TRUE(s.has_value());
  return s ? s->q : JointVector::Zero();
}
std::vector<std::pair<int, int>> pairsAt(SelfCollisionChecker& checker, const JointVector& q) {
  BodyPoses poses;
  bodyPoses(test::robotModel(), q, poses);
  return checker.collidingPairs(poses);
}
bool contains(const std::vector<std::pair<int, int>>& pairs, int a, int b) {
  return std::find(pairs.begin(), pairs.end(), std::make_pair(std::min(a, b), std::max(a, b))) != pairs.end();
}
}  // namespace

TEST(SelfCollision, NominalStanceAndZeroPoseAreFree) {
  SelfCollisionChecker checker(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  const JointVector q = nominalPose();
  EXPECT_TRUE(withinJointLimits(test::robotModel(), q));
  EXPECT_TRUE(pairsAt(checker, q).empty());
  EXPECT_TRUE(pairsAt(checker, JointVector::Zero()).empty());
}

TEST(SelfCollision, CrossedFrontLegsCollide) {
  // LF HAA strongly inward (negative) and RF HAA strongly inward (positive): the shanks cross.
  SelfCollisionChecker checker(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  JointVector q = nominalPose();
  q[3 * LF] = -0.7;
  q[3 * RF] = 0.7;
  BodyPoses poses;
  bodyPoses(test::robotModel(), q, poses);
  EXPECT_TRUE(checker.inCollision(poses));
  const auto pairs = checker.collidingPairs(poses);
  EXPECT_TRUE(contains(pairs, body("LF_SHANK"), body("RF_SHANK")));
  for (auto [a, b] : pairs)  // only front-leg bodies touch each other
    EXPECT_TRUE(a >= 1 && a <= 3 && b >= 4 && b <= 6) << test::robotModel().body_names[a] << "-" << test::robotModel().body_names[b];
}

TEST(SelfCollision, KneeFoldedBackHitsHindLeg) {
  // LF thigh swung far back (HFE 2 rad) with the knee bent: the LF shank reaches the LH leg.
  SelfCollisionChecker checker(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  JointVector q = nominalPose();
  q.segment<3>(3 * LF) << 0.0, 2.0, -1.0;
  const auto pairs = pairsAt(checker, q);
  ASSERT_FALSE(pairs.empty());
  EXPECT_TRUE(contains(pairs, body("LF_SHANK"), body("LH_SHANK")));
}

TEST(SelfCollision, ExcludedPairIsIgnored) {
  JointVector q = nominalPose();
  q[3 * LF] = -0.6;
  q[3 * RF] = 0.6;
  SelfCollisionChecker plain(test::robotModel(), {});
  const auto pairs = pairsAt(plain, q);
  ASSERT_TRUE(contains(pairs, body("LF_SHANK"), body("RF_SHANK")));
  SelfCollisionChecker excluding(test::robotModel(), {{"RF_SHANK", "LF_SHANK"}});
  const auto left = pairsAt(excluding, q);
  EXPECT_FALSE(contains(left, body("LF_SHANK"), body("RF_SHANK")));
  EXPECT_EQ(left.size(), pairs.size() - 1);
  EXPECT_THROW(SelfCollisionChecker(test::robotModel(), {{"LF_SHANK", "no_such_body"}}), RobotModelError);
}
}  // namespace lw
