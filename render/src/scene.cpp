#include "scene.h"

#include "kinematics.h"
#include "support_polygon.h"

namespace lw::render {

Scene sceneFromSnapshot(const lw::RobotModel& model, const lw::Snapshot& s, const SceneOptions& options) {
  Scene scene;
  scene.base_in_world.linear() = s.base_orientation_in_world.normalized().toRotationMatrix();
  scene.base_in_world.translation() = s.base_position_in_world;
  lw::bodyPoses(model, s.q, scene.bodies_in_base);
  lw::FootPositions feet;
  lw::forwardKinematics(model, s.q, feet);
  const Eigen::Vector3d com_in_base = lw::centerOfMass(model, scene.bodies_in_base);
  const Eigen::Vector3d gravity_in_base = s.gravity_force_in_base.norm() > 1e-9
                                              ? Eigen::Vector3d(s.gravity_force_in_base)
                                              : Eigen::Vector3d(scene.base_in_world.linear().transpose() * -Eigen::Vector3d::UnitZ());
  const bool inside = lw::comInSupportPolygon(feet, s.contact, com_in_base, gravity_in_base, 0.0);
  SceneOverlays& o = scene.overlays;
  // The polygon is drawn on the ground under the contact feet (their world x, y).
  auto groundPolygon = [&](double margin) {
    std::vector<Eigen::Vector3d> out;
    lw::Polygon2d pts;
    for (int leg = 0; leg < lw::kLegs; ++leg)
      if (s.contact[leg]) {
        const Eigen::Vector3d w = scene.base_in_world * feet.col(leg);
        pts.emplace_back(w.x(), w.y());
      }
    lw::Polygon2d hull = lw::convexHull(pts);
    if (margin > 0) hull = lw::shrinkPolygon(hull, margin);
    for (const auto& p : hull) out.emplace_back(p.x(), p.y(), options.ground.flat() ? 0.002 : options.ground.heightAt(p.x(), p.y()) + 0.002);
    return out;
  };
  if (options.support_polygon) {
    o.support_polygon = groundPolygon(0.0);
    if (options.margin > 0) o.support_polygon_margin = groundPolygon(options.margin);
  }
  o.show_com = options.com;
  o.com = scene.base_in_world * com_in_base;
  o.com_inside = inside;
  if (!options.ground.flat()) o.com_ground_z = options.ground.heightAt(o.com.x(), o.com.y());
  scene.ground = options.ground;
  if (options.forces)
    for (int leg = 0; leg < lw::kLegs; ++leg)
      if (s.contact[leg] && s.lambda_in_base.col(leg).norm() > 1e-6)
        o.forces.emplace_back(scene.base_in_world * feet.col(leg), scene.base_in_world.linear() * s.lambda_in_base.col(leg));
  if (options.tint_unstable && !inside) scene.tint_strength = 0.45f;
  return scene;
}

}  // namespace lw::render
