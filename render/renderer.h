// The one OpenGL 3.3 core renderer of LatentWalk, shared by the studio window and by
// off-screen export: robot meshes placed by forward kinematics, a ground grid, a planar shadow
// of the collision primitives, and the overlays of a Scene. Needs a current GL context.
#pragma once
#include <memory>
#include <string>

#include "camera.h"
#include "robot_geometry.h"
#include "scene.h"

namespace lw::render {

class Renderer {
 public:
  // `robot` is drawn; `shadow_casters` (usually primitiveGeometry) casts the ground shadow.
  Renderer(const RobotGeometry& robot, const RobotGeometry& shadow_casters, const std::string& shader_dir);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws into the current framebuffer's viewport (x, y, width, height in pixels).
  void draw(const Scene& scene, const OrbitCamera& camera, int x, int y, int width, int height);
  // Below 1, draw() renders into an off-screen target of `scale` times the viewport's size and
  // stretches it (linear filtering) onto the viewport: a software rasteriser's cost is mostly
  // per pixel, so a window can hold its frame rate (ResolutionGovernor). Clamped to [0.25, 1].
  void setResolutionScale(double scale);
  double resolutionScale() const;
  bool fallback() const;
  const std::string& notice() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lw::render
