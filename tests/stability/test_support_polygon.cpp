// Support polygon: convex hull, area-shrinking about the centroid, inside tests, projection.
#include <gtest/gtest.h>

#include <algorithm>

#include "support_polygon.h"

namespace lw {
namespace {
const Polygon2d kSquare{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
const Polygon2d kTriangle{{0, 0}, {3, 0}, {0.5, 2}};
}  // namespace

TEST(SupportPolygon, HullDropsInteriorAndCollinearPoints) {
  Polygon2d pts{{1, 1}, {0.2, 0.1}, {-1, -1}, {1, -1}, {0, -1}, {-1, 1}};
  const Polygon2d hull = convexHull(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(polygonArea(hull), 4.0, 1e-15);  // positive: counter-clockwise
  for (const auto& v : kSquare) EXPECT_NE(std::find(hull.begin(), hull.end(), v), hull.end());
}

TEST(SupportPolygon, ShrinkScalesArea) {
  for (const Polygon2d& poly : {kSquare, kTriangle}) {
    const double area = polygonArea(poly);
    const Eigen::Vector2d centroid = polygonCentroid(poly);
    for (double m : {0.0, 0.07, 0.13, 0.19, 0.25, 0.31, 0.5, 0.9}) {
      const Polygon2d s = shrinkPolygon(poly, m);
      EXPECT_NEAR(polygonArea(s), (1 - m) * area, 1e-12) << m;
      EXPECT_LT((polygonCentroid(s) - centroid).norm(), 1e-12);
    }
  }
  EXPECT_LT((polygonCentroid(kTriangle) - Eigen::Vector2d(3.5 / 3, 2.0 / 3)).norm(), 1e-12);
}

TEST(SupportPolygon, CentroidInsideNearEdgeOut) {
  for (const Polygon2d& poly : {kSquare, kTriangle})
    for (int k = 0; k <= 99; ++k)
      EXPECT_TRUE(insideConvexPolygon(shrinkPolygon(poly, k / 100.0), polygonCentroid(poly))) << k;
  const Eigen::Vector2d near_edge(0.95, 0.0);
  EXPECT_TRUE(insideConvexPolygon(kSquare, near_edge));
  EXPECT_FALSE(insideConvexPolygon(shrinkPolygon(kSquare, 0.31), near_edge));
  EXPECT_FALSE(insideConvexPolygon(kSquare, Eigen::Vector2d(1.01, 0)));
  EXPECT_FALSE(insideConvexPolygon(Polygon2d{{0, 0}, {1, 0}}, Eigen::Vector2d(0.5, 0)));
}

TEST(SupportPolygon, ComTestProjectsAlongGravity) {
  FootPositions feet;
  feet << 0.35, 0.35, -0.35, -0.35, 0.28, -0.28, 0.28, -0.28, -0.5, -0.5, -0.5, -0.5;
  const ContactSet all{true, true, true, true}, three{true, true, true, false};
  const Eigen::Vector3d down(0, 0, -1);
  EXPECT_TRUE(comInSupportPolygon(feet, all, Eigen::Vector3d(0.3, 0.2, 0), down, 0));
  EXPECT_FALSE(comInSupportPolygon(feet, all, Eigen::Vector3d(0.3, 0.2, 0), down, 0.31));
  EXPECT_TRUE(comInSupportPolygon(feet, three, Eigen::Vector3d(0.01, 0.01, 0), down, 0));
  EXPECT_FALSE(comInSupportPolygon(feet, three, Eigen::Vector3d(-0.01, -0.01, 0), down, 0));
  // Gravity tilted 45 degrees towards +x: a CoM 0.5 m above the feet projects 0.5 m forward.
  const Eigen::Vector3d tilted = Eigen::Vector3d(1, 0, -1).normalized();
  EXPECT_FALSE(comInSupportPolygon(feet, all, Eigen::Vector3d::Zero(), tilted, 0));
  EXPECT_TRUE(comInSupportPolygon(feet, all, Eigen::Vector3d(-0.5, 0, 0), tilted, 0));
  // Points along the gravity line share one projection.
  const Eigen::Vector3d p(0.1, -0.2, 0.3);
  EXPECT_LT((projectAlongGravity(p, tilted) - projectAlongGravity(p + 0.7 * tilted, tilted)).norm(), 1e-15);
}
}  // namespace lw

namespace lw {
TEST(SupportPolygon, PullInsideMovesAPointTheLeastWayToTheMargin) {
  const Polygon2d triangle{{0, 0}, {1, 0}, {0, 1}};
  // Already 0.1 inside every edge: unchanged.
  const Eigen::Vector2d inside(0.2, 0.2);
  EXPECT_EQ(pullInsidePolygon(triangle, inside, 0.1), inside);
  // Outside, below the bottom edge: pulled towards the centroid until 0.05 above it.
  const Eigen::Vector2d pulled = pullInsidePolygon(triangle, {0.3, -0.2}, 0.05);
  const Eigen::Vector2d centre = polygonCentroid(triangle);
  EXPECT_NEAR(pulled.y(), 0.05, 1e-12);
  EXPECT_NEAR((pulled - Eigen::Vector2d(0.3, -0.2)).normalized().dot((centre - Eigen::Vector2d(0.3, -0.2)).normalized()), 1.0, 1e-12);
  EXPECT_TRUE(insideConvexPolygon(triangle, pulled));
  // A margin no point of the triangle has (its inradius is 0.29): the centroid.
  EXPECT_TRUE(pullInsidePolygon(triangle, {2, 2}, 0.5).isApprox(centre));
  // Fewer than three corners: nothing to pull into.
  EXPECT_EQ(pullInsidePolygon({{0, 0}, {1, 0}}, Eigen::Vector2d(3, 3), 0.1), Eigen::Vector2d(3, 3));
}
}  // namespace lw
