// placeCommandedPose (commanded_placement.h), the studio's live AM's placement in the world: a
// pose that keeps its feet stays put, a lifted foot leaves the base to the other three, a foot
// put down is anchored on the ground, and a goal's lifted feet stay lifted.
#include <gtest/gtest.h>

#include "am_evaluation.h"
#include "commanded_placement.h"
#include "inverse_kinematics.h"
#include "kinematics.h"
#include "test_support.h"

namespace lw {
namespace {

struct Standing {
  Snapshot pose = test::nominalStance();
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  FootPositions feet_base, feet_world;
  Standing() {
    base.linear() = pose.base_orientation_in_world.normalized().toRotationMatrix();
    base.translation() = pose.base_position_in_world;
    forwardKinematics(test::robotModel(), pose.q, feet_base);
    feet_world = base * feet_base.colwise().homogeneous();
  }
  // The joints that put the feet at `feet` (base frame).
  JointVector joints(const FootPositions& feet) const {
    const auto q = inverseKinematics(test::robotModel(), feet);
    EXPECT_TRUE(q.has_value());
    return q ? *q : pose.q;
  }
};

constexpr ContactSet kAll{true, true, true, true};

TEST(CommandedPlacement, APoseThatKeepsItsFeetStaysWhereItStands) {
  Standing s;
  FootPositions anchors = s.feet_world;
  const PlacedPose p = placeCommandedPose(test::robotModel(), test::robotConfig(), s.pose.q, s.base, kAll, anchors, std::nullopt,
                                          kPredictedContactTolerance);
  EXPECT_EQ(p.contact, kAll);
  EXPECT_LT((p.base.translation() - s.base.translation()).norm(), 1e-9);
  EXPECT_TRUE(p.base.linear().isApprox(s.base.linear(), 1e-9));
  EXPECT_LT((anchors - s.feet_world).norm(), 1e-12) << "no touch-down, no new anchor";
}

TEST(CommandedPlacement, ALiftedFootLeavesTheBaseToTheOtherThree) {
  // Lifted 5 mm a tick, as AM moves a pose: the foot counts as lifted once it is more than the
  // 2 cm tolerance above the other three's ground, and the base follows the three that stay. (A
  // fit on all four alone spread the lift: the foot and its diagonal one each showed h / 4, and
  // both crossed the tolerance together at 8 cm, the robot judged on two feet.)
  Standing s;
  FootPositions anchors = s.feet_world;
  PlacedPose p{s.base, kAll};
  FootPositions lifted = s.feet_base;
  for (int tick = 1; tick <= 6; ++tick) {
    lifted(2, LF) = s.feet_base(2, LF) + 0.005 * tick;
    p = placeCommandedPose(test::robotModel(), test::robotConfig(), s.joints(lifted), p.base, p.contact, anchors, std::nullopt,
                           kPredictedContactTolerance);
  }
  EXPECT_EQ(p.contact, (ContactSet{false, true, true, true}));
  for (int leg : {RF, LH, RH}) EXPECT_LT((p.base * lifted.col(leg) - s.feet_world.col(leg)).norm(), 1e-6) << leg;
  EXPECT_NEAR((p.base * lifted.col(LF)).z() - s.feet_world(2, LF), 0.03, 1e-6);
  // At once too: 6 cm in one command.
  lifted(2, LF) = s.feet_base(2, LF) + 0.06;
  FootPositions fresh = s.feet_world;
  const PlacedPose jump = placeCommandedPose(test::robotModel(), test::robotConfig(), s.joints(lifted), s.base, kAll, fresh, std::nullopt,
                                             kPredictedContactTolerance);
  EXPECT_EQ(jump.contact, (ContactSet{false, true, true, true}));
}

TEST(CommandedPlacement, AFootPutDownIsAnchoredOnTheGroundWhereItLands) {
  Standing s;
  FootPositions down = s.feet_base;
  down(0, LF) += 0.04;  // stepped 4 cm forward, 3 mm above the ground (inside the tolerance)
  down(2, LF) += 0.003;
  FootPositions anchors = s.feet_world;
  anchors.col(LF) = Eigen::Vector3d(9, 9, 9);  // the lifted foot's stale anchor
  const ContactSet before{false, true, true, true};
  const PlacedPose p = placeCommandedPose(test::robotModel(), test::robotConfig(), s.joints(down), s.base, before, anchors, std::nullopt,
                                          kPredictedContactTolerance);
  EXPECT_EQ(p.contact, kAll);
  const Eigen::Vector3d landed = p.base * down.col(LF);
  EXPECT_NEAR(anchors(0, LF), landed.x(), 1e-9);
  EXPECT_NEAR(anchors(1, LF), landed.y(), 1e-9);
  EXPECT_DOUBLE_EQ(anchors(2, LF), test::robotModel().foot_radius) << "anchored on the ground, not 3 mm above it";
}

TEST(CommandedPlacement, AGoalsLiftedFeetStayLiftedAndTooFewFeetKeepTheBase) {
  Standing s;
  FootPositions anchors = s.feet_world;
  const PlacedPose goal = placeCommandedPose(test::robotModel(), test::robotConfig(), s.pose.q, s.base, kAll, anchors,
                                             ContactSet{true, false, true, true}, kPredictedContactTolerance);
  EXPECT_EQ(goal.contact, (ContactSet{true, false, true, true}));
  // Two feet cannot place a base: it stays where it was.
  Eigen::Isometry3d moved = s.base;
  moved.translation().x() += 0.1;
  const PlacedPose two = placeCommandedPose(test::robotModel(), test::robotConfig(), s.pose.q, moved, ContactSet{true, true, false, false},
                                            anchors, std::nullopt, kPredictedContactTolerance);
  EXPECT_LT((two.base.translation() - moved.translation()).norm(), 1e-12);
}

}  // namespace
}  // namespace lw
