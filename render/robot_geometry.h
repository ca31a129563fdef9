// What the renderer draws of the robot, on the CPU side: the robot's COLLADA meshes loaded
// with assimp (simplified for display, each texture decoded once, at a quarter resolution), or, when a mesh cannot
// be loaded, the URDF's collision primitives with a notice saying so.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "robot_model.h"

namespace lw::render {

struct MeshData {
  std::vector<float> vertices;  // interleaved x y z, nx ny nz, u v
  std::vector<std::uint32_t> indices;
  int texture = -1;  // index into RobotGeometry::textures, -1 for a plain colour
  Eigen::Vector3f colour{0.62f, 0.62f, 0.64f};
  std::size_t vertexCount() const { return vertices.size() / 8; }
};

struct TextureData {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // rows bottom-up, as OpenGL expects
  std::string source;
};

struct VisualInstance {
  int mesh = 0;
  int body = 0;
  Eigen::Isometry3d body_to_visual = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

struct RobotGeometry {
  std::vector<MeshData> meshes;
  std::vector<TextureData> textures;
  std::vector<VisualInstance> visuals;
  bool fallback = false;  // the whole robot drawn with collision primitives
  // Why the fallback is shown, or which bodies lack a mesh (empty with the full meshes).
  std::string notice;
  std::size_t vertexCount() const;
  std::size_t triangleCount() const;
};

// Unit primitives centred at the origin: a box of edge 1, a cylinder of radius 1 and height 1
// along z, a sphere of radius 1.
MeshData boxMesh();
MeshData cylinderMesh(int segments = 24);
MeshData sphereMesh(int rings = 12, int segments = 24);

// The meshes' flat panels carry far more triangles than they show, and a software rasteriser
// transforms and bins every one on the drawing thread. simplifiedForDisplay() collapses edges
// while the surface moves by at most tolerance_m (UV and normal seams kept; meshoptimizer),
// orders the triangles for the vertex cache and drops the unused vertices. loadRobotGeometry()
// applies it with kDisplayToleranceM, a third of a pixel at 1280 x 720 with the robot filling
// the view: ANYmal C's 58,320 triangles become 34,218 (docs/experiments.md, "Studio frame time").
constexpr float kDisplayToleranceM = 0.0005f;
MeshData simplifiedForDisplay(const MeshData& mesh, float tolerance_m);

// The URDF collision primitives as visuals (also the robot's shadow casters).
RobotGeometry primitiveGeometry(const lw::RobotModel& model);
// The full meshes; a body whose mesh file is absent gets its collision primitives (and a
// notice names it); falls back to primitiveGeometry() with a notice when a mesh fails to load.
RobotGeometry loadRobotGeometry(const lw::RobotModel& model, int threads = 2);

}  // namespace lw::render
