#include "support_polygon.h"

#include <algorithm>
#include <cmath>

namespace lw {
namespace {
double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}
}  // namespace

Eigen::Vector2d projectAlongGravity(const Eigen::Vector3d& point, const Eigen::Vector3d& gravity) {
  const Eigen::Vector3d up = -gravity.normalized();
  const Eigen::Vector3d e1 = up.unitOrthogonal();
  const Eigen::Vector3d e2 = up.cross(e1);
  return {point.dot(e1), point.dot(e2)};
}

Polygon2d convexHull(Polygon2d pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (pts.size() < 3) return pts;
  Polygon2d hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

double polygonArea(const Polygon2d& poly) {
  double twice = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice;
}

Eigen::Vector2d polygonCentroid(const Polygon2d& poly) {
  const double area = polygonArea(poly);
  if (std::abs(area) < 1e-15) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : poly) mean += p;
    return poly.empty() ? mean : Eigen::Vector2d(mean / double(poly.size()));
  }
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    const double w = a.x() * b.y() - b.x() * a.y();
    c += (a + b) * w;
  }
  return c / (6.0 * area);
}

Polygon2d shrinkPolygon(const Polygon2d& poly, double area_margin) {
  const double scale = std::sqrt(std::max(0.0, 1.0 - area_margin));
  const Eigen::Vector2d centre = polygonCentroid(poly);
  Polygon2d out;
  out.reserve(poly.size());
  for (const auto& p : poly) out.push_back(centre + scale * (p - centre));
  return out;
}

bool insideConvexPolygon(const Polygon2d& poly, const Eigen::Vector2d& point) {
  if (poly.size() < 3) return false;
  for (size_t i = 0; i < poly.size(); ++i)
    if (cross2(poly[i], poly[(i + 1) % poly.size()], point) < 0) return false;
  return true;
}

Eigen::Vector2d pullInsidePolygon(const Polygon2d& poly, const Eigen::Vector2d& point, double margin_m) {
  if (poly.size() < 3) return point;
  const Eigen::Vector2d centre = polygonCentroid(poly);
  // The distance inside each edge is linear along the segment from the point to the centre.
  double share = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % poly.size()];
    const double length = (b - a).norm();
    if (length < 1e-12) continue;
    const double at_point = cross2(a, b, point) / length, at_centre = cross2(a, b, centre) / length;
    if (at_point >= margin_m) continue;
    share = at_centre <= at_point ? 1.0 : std::max(share, std::min(1.0, (margin_m - at_point) / (at_centre - at_point)));
  }
  return point + share * (centre - point);
}

Polygon2d supportPolygon(const FootPositions& feet, const ContactSet& contact, const Eigen::Vector3d& gravity) {
  Polygon2d pts;
  for (int leg = 0; leg < kLegs; ++leg)
    if (contact[leg]) pts.push_back(projectAlongGravity(feet.col(leg), gravity));
  return convexHull(pts);
}

bool comInSupportPolygon(const FootPositions& feet, const ContactSet& contact, const Eigen::Vector3d& com,
                         const Eigen::Vector3d& gravity, double area_margin) {
  const Polygon2d poly = shrinkPolygon(supportPolygon(feet, contact, gravity), area_margin);
  return insideConvexPolygon(poly, projectAlongGravity(com, gravity));
}

}  // namespace lw
