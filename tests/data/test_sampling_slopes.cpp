// Poses drawn on inclined ground and with a range of step lengths: the feet on the ground's plane, gravity in the base as the
// slope turns it, the LP label with the ground's normal, the CoM's vertical line where the level
// draw puts it, and the level dataset left as it was.
#include <gtest/gtest.h>

#include <cmath>

#include "dataset.h"
#include "hashing.h"
#include "kinematics.h"
#include "sampling.h"
#include "stability_lp.h"
#include "stance.h"
#include "test_support.h"

#include <Eigen/Eigenvalues>

namespace lw {
namespace {
constexpr double kSamplingTestDeg = M_PI / 180.0;

Eigen::Isometry3d baseOf(const Snapshot& s) {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = s.base_orientation_in_world.toRotationMatrix();
  base.translation() = s.base_position_in_world;
  return base;
}

// The plane through three or four contact feet (least squares): its unit normal, up.
Eigen::Vector3d contactPlaneNormal(const Snapshot& s) {
  const Eigen::Isometry3d base = baseOf(s);
  Eigen::Matrix<double, 3, Eigen::Dynamic> pts(3, 0);
  for (int leg = 0; leg < kLegs; ++leg)
    if (s.contact[std::size_t(leg)]) {
      pts.conservativeResize(3, pts.cols() + 1);
      pts.col(pts.cols() - 1) = base * Eigen::Vector3d(s.feet_in_base.col(leg));
    }
  const Eigen::Vector3d centre = pts.rowwise().mean();
  const Eigen::Matrix3d scatter = (pts.colwise() - centre) * (pts.colwise() - centre).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  return n.z() < 0 ? Eigen::Vector3d(-n) : n;
}
}  // namespace

TEST(SamplingSlopes, StanceSnapshotStandsOnTheGroundWithItsCentreOfMassAboveTheLevelPoint) {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  const GroundPlane ground{10 * kSamplingTestDeg, -4 * kSamplingTestDeg};
  const auto s = stanceSnapshot(ctx, 0, ground);
  ASSERT_TRUE(s);
  const Eigen::Isometry3d base = baseOf(*s);
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d foot = base * Eigen::Vector3d(s->feet_in_base.col(leg));
    EXPECT_NEAR(ground.distanceAbove(foot), test::robotModel().foot_radius, 1e-6) << kLegNames[leg];
  }
  // The CoM's vertical line meets the ground where the level pose has its CoM (the ground
  // frame's origin, the world's), not the point straight below it along the normal.
  const Eigen::Vector3d com = base * s->com_in_base;
  const Eigen::Vector3d on_ground(com.x(), com.y(), ground.heightAt(com.x(), com.y()));
  EXPECT_LT(on_ground.norm(), 1e-4);  // the CoM iteration stops within 0.1 mm
  const Eigen::Vector3d along_normal = com - ground.distanceAbove(com) * ground.normal();
  EXPECT_GT(along_normal.norm(), 0.05);  // 0.45 m up a 10 degree slope: 8 cm apart
  // The base is parallel to the ground; gravity in the base is the slope's.
  EXPECT_LT((base.linear() - ground.rotation()).norm(), 1e-9);
  EXPECT_LT((s->gravity_force_in_base.normalized() - ground.rotation().transpose() * Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
  EXPECT_TRUE(s->stable);
  // On the slope the legs reach differently than on level ground (the CoM moved uphill).
  const auto level = stanceSnapshot(ctx, 0);
  ASSERT_TRUE(level);
  EXPECT_GT((level->q - s->q).cwiseAbs().maxCoeff(), 0.01);
}

TEST(SamplingSlopes, DrawsOnSlopesAreLabelledOnTheirGround) {
  // Friction 0.2 (an 11.3 degree friction angle) on slopes up to 15 degrees: a label taken with
  // the normal against gravity (the level ground's) would pass poses that slide; the label with
  // the ground's own normal (refitted here from the contact feet) agrees with the sampler's.
  RobotConfig slippery = test::robotConfig();
  slippery.friction_coefficient = 0.2;
  SelfCollisionChecker collisions(test::robotModel(), slippery.self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), slippery, collisions, DrawRanges::slopeRange(15 * kSamplingTestDeg)};
  Rng rng(11);
  int drawn = 0, stable = 0, steep = 0, agree_ground = 0, agree_level = 0;
  for (int i = 0; i < 600 && drawn < 200; ++i) {
    const auto s = drawSnapshot(ctx, 2 * (i % 4), rng);  // four-feet stances: the plane is well fitted
    if (!s) continue;
    ++drawn;
    stable += s->stable;
    // The feet share a plane tilted from the horizontal by at most the pitch and roll together
    // (plus the feet's 1 cm noise over 0.6 m).
    const Eigen::Vector3d n = contactPlaneNormal(*s);
    const double tilt = std::acos(std::min(1.0, n.z()));
    EXPECT_LT(tilt, std::hypot(15.0, 15.0) * kSamplingTestDeg + 0.03) << i;
    steep += tilt > 8 * kSamplingTestDeg;
    const Eigen::Vector3d gravity_in_base = s->gravity_force_in_base.normalized();
    const Eigen::Vector3d normal_in_base = s->base_orientation_in_world.conjugate() * n;
    agree_ground += isStaticallyStable(stabilityProblemOf(test::robotModel(), slippery, s->q, gravity_in_base, normal_in_base, s->contact)) ==
                    s->stable;
    agree_level += isStaticallyStable(stabilityProblemOf(test::robotModel(), slippery, s->q, gravity_in_base, s->contact)) == s->stable;
  }
  EXPECT_GE(drawn, 200);
  EXPECT_GT(steep, 50);  // the range is used
  EXPECT_GT(stable, 0);
  EXPECT_LT(stable, drawn - 50);  // friction binds on the steeper grounds
  EXPECT_GE(agree_ground, drawn - 6);  // the refitted normal carries the feet's noise
  EXPECT_LT(agree_level, drawn - 40);
}

TEST(SamplingSlopes, LevelRangeLeavesTheDatasetAsItWas) {
  GenerationOptions o;
  o.samples = 300;
  o.seed = 5;
  o.threads = 1;
  const Dataset level = generateDataset(test::robotModel(), test::robotConfig(), o);
  // Pinned: the digest of this level dataset as the code made it before slopes and step ranges
  // existed (and the LP's bounded columns). The 88,000-sample dataset of today's code trains the
  // shipped model byte for byte (docs/experiments.md "Slopes").
#ifdef LATENTWALK_REFERENCE_BUILD  // the digest holds for the Release build's rounding only
  constexpr std::uint64_t kLevelDatasetDigest = 7411595677668896320ull;  // 300 samples, seed 5, ANYmal C
  EXPECT_EQ(fnv1a64(level.values.data(), level.values.size() * sizeof(double)), kLevelDatasetDigest);
#endif
  o.ranges = DrawRanges::slopeRange(10 * kSamplingTestDeg);
  const Dataset sloped = generateDataset(test::robotModel(), test::robotConfig(), o);
  EXPECT_NE(sloped.values, level.values);
  // Gravity in the base leans further from the level draws' 0.1 rad attitude range.
  double max_level = 0, max_sloped = 0;
  for (int i = 0; i < o.samples; ++i) {
    const auto tiltOf = [](const Dataset& d, int r) {
      const Snapshot s = loadSnapshot(d.row(r));
      return std::acos(std::min(1.0, -s.gravity_force_in_base.normalized().z()));
    };
    max_level = std::max(max_level, tiltOf(level, i));
    max_sloped = std::max(max_sloped, tiltOf(sloped, i));
  }
  EXPECT_LT(max_level, 0.1 * std::sqrt(2.0) + 1e-6);
  EXPECT_GT(max_sloped, 0.2);
}

TEST(SamplingSlopes, StepRangeSpreadsTheFootprint) {
  // Stance 0 puts the feet at offsets of -3/8 .. +3/8 steps (nominalFootOffsetSteps): with steps
  // drawn within 0.10-0.30 m, LH (the most forward hind foot after stepping) spreads over 0.2 m
  // times its offset, around the nominal; the config's 0.14 m alone gives 2 cm of noise.
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext fixed{test::robotModel(), test::robotConfig(), collisions};
  SamplingContext ranged{test::robotModel(), test::robotConfig(), collisions, {0.10, 0.30}};
  const auto spread = [](SamplingContext& ctx) {
    Rng rng(17);
    double lo = 1e9, hi = -1e9;
    const int leg = LH;
    const double offset = nominalFootOffsetSteps(0)[std::size_t(leg)];
    for (int i = 0, n = 0; i < 400 && n < 120; ++i) {
      const auto s = drawSnapshot(ctx, 0, rng);
      if (!s) continue;
      ++n;
      const FootPositions world = baseOf(*s) * s->feet_in_base.colwise().homogeneous();  // the draw's frame: no attitude
      const double x = world(0, leg) - world.row(0).mean();
      lo = std::min(lo, x), hi = std::max(hi, x);
    }
    EXPECT_NE(offset, 0.0);
    return hi - lo;
  };
  const double fixed_spread = spread(fixed), ranged_spread = spread(ranged);
  EXPECT_LT(fixed_spread, 0.03);  // the feet's +-1 cm noise
  // The step's 0.2 m range moves the foot by |offset| x 0.2 m; most of it is drawn in 120 poses.
  EXPECT_GT(ranged_spread, fixed_spread + 0.6 * 0.2 * std::abs(nominalFootOffsetSteps(0)[std::size_t(LH)]));
}

TEST(SamplingSlopes, OneSlopePutsEveryDrawOnThatGround) {
  // `generate --slope 10`: every pose stands on the one ground (the data of a model for that slope).
  // The contact feet's plane is the ground's, whatever the draw's attitude; a range spreads it.
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  DrawRanges one;
  one.pitch_min_rad = one.pitch_max_rad = 10 * kSamplingTestDeg;
  one.roll_min_rad = one.roll_max_rad = -3 * kSamplingTestDeg;
  ASSERT_TRUE(one.sloped());
  EXPECT_FALSE(DrawRanges{}.sloped());
  SamplingContext fixed{test::robotModel(), test::robotConfig(), collisions, one};
  SamplingContext ranged{test::robotModel(), test::robotConfig(), collisions, DrawRanges::slopeRange(10 * kSamplingTestDeg)};
  const Eigen::Vector3d normal = GroundPlane{10 * kSamplingTestDeg, -3 * kSamplingTestDeg}.normal();
  const auto worstAngle = [&normal](SamplingContext& ctx) {
    Rng rng(23);
    double worst = 0;
    for (int i = 0, n = 0; i < 400 && n < 60; ++i) {
      const auto s = drawSnapshot(ctx, 0, rng);  // four feet down: their plane is the ground's
      if (!s) continue;
      ++n;
      worst = std::max(worst, std::acos(std::min(1.0, contactPlaneNormal(*s).dot(normal))));
    }
    return worst;
  };
  EXPECT_LT(worstAngle(fixed), 1e-6);
  EXPECT_GT(worstAngle(ranged), 3 * kSamplingTestDeg);
}

}  // namespace lw
