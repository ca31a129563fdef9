// The support-polygon stability test: the CoM projected along gravity must lie inside the
// convex hull of the contact feet, shrunk about its centroid to (1 - margin) of its area.
#pragma once
#include <vector>

#include "robot_model.h"

namespace lw {

using Polygon2d = std::vector<Eigen::Vector2d>;  // counter-clockwise

// Coordinates of `point` in a plane perpendicular to `gravity` (fixed, right-handed basis).
Eigen::Vector2d projectAlongGravity(const Eigen::Vector3d& point, const Eigen::Vector3d& gravity);
Polygon2d convexHull(Polygon2d points);
double polygonArea(const Polygon2d& polygon);
Eigen::Vector2d polygonCentroid(const Polygon2d& polygon);
// Scaled about the centroid so that its area is (1 - area_margin) of the original.
Polygon2d shrinkPolygon(const Polygon2d& polygon, double area_margin);
bool insideConvexPolygon(const Polygon2d& polygon, const Eigen::Vector2d& point);
// The point moved the least way towards the centroid of a convex, counter-clockwise polygon that
// puts it at least margin_m inside every edge (the centroid itself when none does; the point
// unchanged when it already is).
Eigen::Vector2d pullInsidePolygon(const Polygon2d& polygon, const Eigen::Vector2d& point, double margin_m);

Polygon2d supportPolygon(const FootPositions& feet, const ContactSet& contact, const Eigen::Vector3d& gravity);
bool comInSupportPolygon(const FootPositions& feet, const ContactSet& contact, const Eigen::Vector3d& com,
                         const Eigen::Vector3d& gravity, double area_margin);

}  // namespace lw
