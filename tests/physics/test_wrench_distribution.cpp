// The force distribution of the stance-aware trackers on its own (wrench_distribution.h): a
// wrench the feet can make comes back exactly, every force stays in its friction cone and above
// its least load, and a wrench the feet cannot make degrades as documented.
#include <gtest/gtest.h>

#include "statics.h"
#include "test_support.h"
#include "ground_plane.h"
#include "wrench_distribution.h"

namespace lw {
namespace {

// Four feet of a standing ANYmal-sized robot around its CoM, each carrying a quarter of 500 N.
std::vector<WrenchFoot> fourStandingFeet(double least_n = 0) {
  std::vector<WrenchFoot> feet;
  for (const auto& [x, y] : {std::pair{0.36, 0.28}, {0.36, -0.28}, {-0.36, 0.28}, {-0.36, -0.28}}) {
    WrenchFoot f;
    f.lever_m = Eigen::Vector3d(x, y, -0.5);
    f.nominal_n = Eigen::Vector3d(0, 0, 125);
    f.least_normal_n = least_n;
    feet.push_back(f);
  }
  return feet;
}

Wrench netGroundWrench(const std::vector<WrenchFoot>& feet, const std::vector<Eigen::Vector3d>& forces) {
  Wrench w = Wrench::Zero();
  for (std::size_t i = 0; i < feet.size(); ++i) {
    w.head<3>() += forces[i];
    w.tail<3>() += feet[i].lever_m.cross(forces[i]);
  }
  return w;
}

TEST(WrenchDistribution, ReproducesAFeasibleWrenchExactly) {
  const std::vector<WrenchFoot> feet = fourStandingFeet();
  Wrench asked;
  asked << 40, -25, 520, 8, -12, 3;  // a push and a twist, well inside the cones
  const auto forces = distributeWrench(asked, feet, {0.0, 0.8, {}});
  ASSERT_EQ(forces.size(), 4u);
  EXPECT_LT((netGroundWrench(feet, forces) - asked).norm(), 1e-9);
  // The default regularisation trades a little of the wrench for smaller corrections.
  const auto regularised = distributeWrench(asked, feet, {1e-3, 0.8, {}});
  EXPECT_LT((netGroundWrench(feet, regularised) - asked).norm(), 0.01 * asked.norm());
  EXPECT_GT((netGroundWrench(feet, regularised) - asked).norm(), 1e-9);
}

TEST(WrenchDistribution, TheNominalForcesComeBackWhenTheyMakeTheWrench) {
  const std::vector<WrenchFoot> feet = fourStandingFeet();
  Wrench asked = Wrench::Zero();
  asked(2) = 500;
  for (const Eigen::Vector3d& f : distributeWrench(asked, feet, {0.0, 0.8, {}})) EXPECT_LT((f - Eigen::Vector3d(0, 0, 125)).norm(), 1e-9);
}

TEST(WrenchDistribution, KeepsEveryForceInItsConeAndAboveItsLeastLoad) {
  const double mu = 0.4, least = 20;
  const std::vector<WrenchFoot> feet = fourStandingFeet(least);
  // A large sideways push with a roll moment that would unload the left feet.
  Wrench asked;
  asked << 0, 350, 500, -120, 0, 0;
  const auto forces = distributeWrench(asked, feet, {1e-3, mu, {}});
  for (const Eigen::Vector3d& f : forces) {
    EXPECT_GE(f.z(), least - 1e-9);
    EXPECT_LE(f.head<2>().norm(), mu * f.z() + 1e-9);
  }
  // The unclipped solve needs more friction than the cones hold: the sideways force comes back short.
  EXPECT_LT(netGroundWrench(feet, forces)(1), 350 - 1);
}

TEST(WrenchDistribution, HoldsAFootAtItsLeastLoadAndSolvesTheRestOverTheOthers) {
  // A nose-down pitch moment that asks the hind feet to pull (about y, a foot at x = +0.36 with
  // f_z up makes -0.36 f_z): they are held at their least load, the front feet carry the rest of
  // the weight, and the weight is still carried.
  const double least = 20;
  const std::vector<WrenchFoot> feet = fourStandingFeet(least);
  Wrench asked = Wrench::Zero();
  asked(2) = 500;
  asked(4) = -250;
  const auto forces = distributeWrench(asked, feet, {1e-3, 10.0, {}});
  for (const Eigen::Vector3d& f : forces) EXPECT_GE(f.z(), least - 1e-9);
  EXPECT_NEAR(forces[2].z(), least, 1e-6);  // LH
  EXPECT_NEAR(forces[3].z(), least, 1e-6);  // RH
  EXPECT_GT(forces[0].z(), 200);
  // With the hind feet held the front ones cannot make both the weight and the moment: the
  // least-squares share comes closer to the asked wrench than the nominal forces do, and the
  // weight is still carried to within 10 %.
  std::vector<Eigen::Vector3d> nominal;
  for (const WrenchFoot& f : feet) nominal.push_back(f.nominal_n);
  EXPECT_LT((netGroundWrench(feet, forces) - asked).norm(), 0.5 * (netGroundWrench(feet, nominal) - asked).norm());
  EXPECT_NEAR(netGroundWrench(feet, forces)(2), 500, 0.1 * 500);
}

TEST(WrenchDistribution, OnASlopeTheConesAndLeastLoadsFollowItsNormal) {
  // Standing on 15 degrees of pitch, the weight held by near-vertical forces: each makes about
  // tan(15) = 0.27 of friction against the plane's normal. With mu 0.6 the wrench comes back exactly,
  // every force above its least load along the normal and inside its cone about it; with mu 0.2
  // the robot would slide, and the slope's cones say so (the result falls short) where cones
  // about world z would not.
  const double least = 20;
  const GroundPlane slope{15 * M_PI / 180, 0};
  std::vector<WrenchFoot> feet = fourStandingFeet(least);
  for (WrenchFoot& f : feet) f.lever_m = slope.rotation() * f.lever_m;
  Wrench asked = Wrench::Zero();
  asked(2) = 500;  // the weight, straight up
  const Eigen::Vector3d n = slope.normal();
  const auto grippy = distributeWrench(asked, feet, {0.0, 0.6, slope});
  EXPECT_LT((netGroundWrench(feet, grippy) - asked).norm(), 1e-6);
  for (const Eigen::Vector3d& f : grippy) {
    const double normal = n.dot(f);
    EXPECT_GE(normal, least - 1e-9);
    EXPECT_LE((f - normal * n).norm(), 0.6 * normal + 1e-9);
  }
  const auto slippery = distributeWrench(asked, feet, {0.0, 0.2, slope});
  for (const Eigen::Vector3d& f : slippery) EXPECT_LE((f - n.dot(f) * n).norm(), 0.2 * n.dot(f) + 1e-9);
  EXPECT_GT((netGroundWrench(feet, slippery) - asked).norm(), 10.0);
  const auto level_cones = distributeWrench(asked, feet, {0.0, 0.2, {}});
  EXPECT_LT((netGroundWrench(feet, level_cones) - asked).norm(), 1e-6);
}

TEST(WrenchDistribution, TheFrictionActiveSetHandsWhatALightFootCannotHoldToTheOthers) {
  // Three feet carry the weight, the fourth (LF) only 20 N, and a 120 N push along y is asked:
  // the least-squares correction gives every foot about the same share of it, 30 N, which LF's
  // cone (mu 0.5: 10 N) cannot hold. Clipped after the solve, LF's excess is lost and the push
  // comes back short; with the active set LF is held at its cone's edge and the others make up
  // the rest, so the wrench comes back whole, every force inside its cone.
  const double mu = 0.5;
  std::vector<WrenchFoot> feet = fourStandingFeet();
  feet[0].nominal_n = Eigen::Vector3d(0, 0, 20);
  for (int i = 1; i < 4; ++i) feet[std::size_t(i)].nominal_n = Eigen::Vector3d(0, 0, 160);
  Wrench asked = netGroundWrench(feet, {feet[0].nominal_n, feet[1].nominal_n, feet[2].nominal_n, feet[3].nominal_n});
  asked(1) += 120;
  asked(3) -= -0.5 * 120;  // the push acts at the feet, 0.5 m under the CoM: its moment about x
  WrenchDistributionOptions options{0.0, mu, {}};
  const auto clipped = distributeWrench(asked, feet, options);
  EXPECT_LT(netGroundWrench(feet, clipped)(1), 120 - 5) << "clipped after the solve, the push comes back short";
  options.friction_active_set = true;
  const auto held = distributeWrench(asked, feet, options);
  EXPECT_LT((netGroundWrench(feet, held) - asked).norm(), 1e-6);
  for (const Eigen::Vector3d& f : held) EXPECT_LE(f.head<2>().norm(), mu * f.z() + 1e-9);
  EXPECT_NEAR(held[0].head<2>().norm(), mu * held[0].z(), 1e-9) << "the light foot is held at its cone's edge";
  // Where no foot leaves its cone the active set changes nothing.
  Wrench gentle = asked;
  gentle(1) = 10, gentle(3) = 5;
  options.friction_active_set = false;
  const auto plain = distributeWrench(gentle, feet, options);
  options.friction_active_set = true;
  const auto same = distributeWrench(gentle, feet, options);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(plain[i], same[i]);
  // A wrench no cone can hold: every foot pinned at its edge, nothing left to solve, no NaN.
  Wrench impossible = asked;
  impossible(1) = 5000;
  for (const Eigen::Vector3d& f : distributeWrench(impossible, feet, options)) {
    EXPECT_TRUE(f.allFinite());
    EXPECT_LE(f.head<2>().norm(), mu * f.z() + 1e-9);
  }
}

TEST(WrenchDistribution, NoFeetNoForces) { EXPECT_TRUE(distributeWrench(Wrench::Zero(), {}, {}).empty()); }

TEST(WrenchDistribution, BasePoseWrenchCarriesTheWeightAndPushesBackTowardsTheReference) {
  const RobotModel& model = test::robotModel();
  const RobotConfig& config = test::robotConfig();
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity(), ref = Eigen::Isometry3d::Identity();
  const Wrench still = basePoseWrench(model, config, {}, at, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ref, Eigen::Vector3d::Zero(),
                                      Eigen::Vector3d::Zero());
  EXPECT_NEAR(still(2), model.total_mass * config.gravity, 1e-9);
  EXPECT_LT(still.tail<3>().norm(), 1e-12);
  at.translation().x() = 0.05;  // 5 cm ahead of the reference, moving further ahead
  const Wrench back = basePoseWrench(model, config, {}, at, Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d::Zero(), ref, Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero());
  EXPECT_NEAR(back(0), model.total_mass * (-100 * 0.05 - 20 * 0.2), 1e-9);
}

}  // namespace
}  // namespace lw
