// Loading the ANYmal C meshes with assimp: counts, placement of every visual against an
// independent walk of the URDF, the primitive fallback for missing or corrupt meshes, and
// the display simplification (a flat panel collapses, a curved surface stays within tolerance).
#include <gtest/gtest.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include "kinematics.h"
#include "robot_geometry.h"
#include "test_support.h"

namespace lw {
namespace {
Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() << p.position.x, p.position.y, p.position.z;
  return t;
}

std::string makePackageCopy(const std::string& name, bool corrupt_meshes) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "urdf");
  std::filesystem::copy_file(test::robotModel().urdf_path, dir / "urdf" / "anymal.urdf");
  if (corrupt_meshes) {
    std::filesystem::create_directories(dir / "meshes");
    for (const auto& v : test::robotModel().visuals)
      std::ofstream(dir / "meshes" / std::filesystem::path(v.mesh_file).filename()) << "not a COLLADA file";
  }
  return dir.string();
}

Eigen::Vector3f vertexAt(const render::MeshData& m, std::uint32_t i) { return Eigen::Map<const Eigen::Vector3f>(&m.vertices[8 * std::size_t(i)]); }

// Distance from p to the triangle abc (closest point by the triangle's regions).
float pointTriangleDistance(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  const Eigen::Vector3f n = (b - a).cross(c - a);
  if (n.squaredNorm() > 1e-20f) {
    const Eigen::Vector3f q = p - n.dot(p - a) / n.squaredNorm() * n;  // p projected on the plane
    const bool inside = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 && (a - c).cross(q - c).dot(n) >= 0;
    if (inside) return (p - q).norm();
  }
  auto segment = [&](const Eigen::Vector3f& u, const Eigen::Vector3f& v) {
    const float t = std::clamp((p - u).dot(v - u) / std::max((v - u).squaredNorm(), 1e-20f), 0.0f, 1.0f);
    return (p - (u + t * (v - u))).norm();
  };
  return std::min({segment(a, b), segment(b, c), segment(c, a)});
}

float surfaceArea(const render::MeshData& m) {
  float area = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
    area += 0.5f * (vertexAt(m, m.indices[t + 1]) - vertexAt(m, m.indices[t])).cross(vertexAt(m, m.indices[t + 2]) - vertexAt(m, m.indices[t])).norm();
  return area;
}
}  // namespace

TEST(RobotGeometry, DisplaySimplificationCollapsesAFlatPanel) {
  render::MeshData panel;  // 0.4 m x 0.4 m in 20 x 20 quads, normal up, UV = xy
  constexpr int kCells = 20;
  for (int i = 0; i <= kCells; ++i)
    for (int j = 0; j <= kCells; ++j) {
      const float x = 0.4f * float(i) / kCells, y = 0.4f * float(j) / kCells;
      panel.vertices.insert(panel.vertices.end(), {x, y, 0.0f, 0.0f, 0.0f, 1.0f, x, y});
    }
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j) {
      const auto a = std::uint32_t(i * (kCells + 1) + j), b = a + std::uint32_t(kCells + 1);
      panel.indices.insert(panel.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  const render::MeshData s = render::simplifiedForDisplay(panel, render::kDisplayToleranceM);
  EXPECT_LT(s.indices.size() / 3, panel.indices.size() / 3 / 10) << "800 triangles of one plane";
  EXPECT_NEAR(surfaceArea(s), surfaceArea(panel), 1e-5f) << "no hole, no fold";
  for (std::uint32_t i : s.indices) ASSERT_LT(i, s.vertexCount());
  EXPECT_LE(s.vertexCount(), std::size_t(4 * kCells + 4)) << "unused vertices dropped";
}

TEST(RobotGeometry, DisplaySimplificationKeepsACurvedSurfaceWithinTolerance) {
  render::MeshData sphere = render::sphereMesh(48, 96);  // radius 0.15 m, a robot part's size
  for (std::size_t v = 0; v < sphere.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k) sphere.vertices[8 * v + std::size_t(k)] *= 0.15f;
  const render::MeshData s = render::simplifiedForDisplay(sphere, render::kDisplayToleranceM);
  EXPECT_LT(s.indices.size(), sphere.indices.size()) << "something is within half a millimetre";
  EXPECT_GT(s.indices.size() / 3, 200u) << "a sphere is not a tetrahedron at half a millimetre";
  float worst = 0;
  for (std::size_t v = 0; v < sphere.vertexCount(); v += 7) {  // every 7th original vertex to the simplified surface
    float nearest = std::numeric_limits<float>::max();
    for (std::size_t t = 0; t + 2 < s.indices.size(); t += 3)
      nearest = std::min(nearest, pointTriangleDistance(vertexAt(sphere, std::uint32_t(v)), vertexAt(s, s.indices[t]), vertexAt(s, s.indices[t + 1]),
                                                        vertexAt(s, s.indices[t + 2])));
    worst = std::max(worst, nearest);
  }
  EXPECT_LE(worst, render::kDisplayToleranceM) << "the surface moved by more than the tolerance";
  EXPECT_NEAR(surfaceArea(s), surfaceArea(sphere), 0.01f * surfaceArea(sphere));
}

TEST(RobotGeometry, LoadsEveryMeshAndTexture) {
  const render::RobotGeometry g = render::loadRobotGeometry(test::robotModel());
  ASSERT_FALSE(g.fallback) << g.notice;
  EXPECT_EQ(test::robotModel().visuals.size(), 45u);
  EXPECT_EQ(g.visuals.size(), 50u);  // some COLLADA files hold two meshes
  EXPECT_EQ(g.triangleCount(), 34218u);  // 58,320 in the files, simplified within 0.5 mm
  EXPECT_EQ(g.textures.size(), 17u);
  for (const auto& t : g.textures) {
    EXPECT_EQ(t.width, 512);  // a quarter of the 2048 px sources
    EXPECT_EQ(t.rgb.size(), std::size_t(t.width) * std::size_t(t.height) * 3);
  }
  std::size_t textured = 0;
  for (const auto& v : g.visuals) textured += g.meshes[std::size_t(v.mesh)].texture >= 0;
  EXPECT_EQ(textured, 45u);  // five meshes carry a plain material colour
}

TEST(RobotGeometry, EveryVisualSitsWhereTheUrdfPutsIt) {
  const RobotModel& m = test::robotModel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  const auto urdf = urdf::parseURDFFile(m.urdf_path);
  ASSERT_TRUE(urdf);
  Rng rng(9);
  JointVector q;
  for (int j = 0; j < kJoints; ++j) q[j] = rng.uniform(-1.0, 1.0);
  BodyPoses poses;
  bodyPoses(m, q, poses);
  for (const auto& v : m.visuals) {
    const auto link = urdf->getLink(v.link);
    ASSERT_TRUE(link) << v.link;
    bool found = false;
    for (const auto& vis : link->visual_array) {
      const Eigen::Isometry3d expected = test::urdfLinkPose(v.link, q) * toIsometry(vis->origin);
      const Eigen::Isometry3d actual = poses[std::size_t(v.body)] * v.body_to_visual;
      if ((expected.matrix() - actual.matrix()).norm() < 1e-9) found = true;
    }
    EXPECT_TRUE(found) << v.link;
  }
}

TEST(RobotGeometry, MissingMeshesFallBackToPrimitivesWithANotice) {
  const std::string dir = makePackageCopy("latentwalk_no_meshes", false);
  const RobotModel m = loadRobotModel(dir + "/urdf/anymal.urdf", dir, test::robotConfig());
  const render::RobotGeometry g = render::loadRobotGeometry(m);
  EXPECT_TRUE(g.fallback);
  EXPECT_NE(g.notice.find("no mesh file"), std::string::npos) << g.notice;
  EXPECT_EQ(g.visuals.size(), m.collisions.size());
  std::filesystem::remove_all(dir);
}

// One mesh absent (as ANYmal B's base and Go1's trunk are in ../shared): that body gets its
// collision primitives, every other body keeps its meshes.
TEST(RobotGeometry, OneAbsentMeshFallsBackForItsBodyOnly) {
  const std::string dir = makePackageCopy("latentwalk_one_mesh_absent", false);
  std::filesystem::copy(test::robotModel().package_dir + "/meshes", dir + "/meshes",
                        std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  const RobotModel m = loadRobotModel(dir + "/urdf/anymal.urdf", dir, test::robotConfig());
  std::string base_mesh;  // a mesh file of the base that no other body uses
  for (const auto& v : m.visuals)
    if (v.body == 0 && std::none_of(m.visuals.begin(), m.visuals.end(), [&](const VisualMesh& o) { return o.body != 0 && o.mesh_file == v.mesh_file; }))
      base_mesh = v.mesh_file;
  ASSERT_FALSE(base_mesh.empty());
  std::filesystem::remove(base_mesh);
  const render::RobotGeometry g = render::loadRobotGeometry(m);
  EXPECT_FALSE(g.fallback);
  EXPECT_NE(g.notice.find("base drawn as collision primitives"), std::string::npos) << g.notice;
  std::size_t base_primitives = 0, leg_visuals = 0;
  for (const auto& c : m.collisions) base_primitives += c.body == 0;
  for (const auto& v : g.visuals) leg_visuals += v.body != 0;
  std::size_t base_visuals = g.visuals.size() - leg_visuals;
  EXPECT_EQ(base_visuals, base_primitives);
  const render::RobotGeometry full = render::loadRobotGeometry(test::robotModel());
  std::size_t full_leg_visuals = 0;
  for (const auto& v : full.visuals) full_leg_visuals += v.body != 0;
  EXPECT_EQ(leg_visuals, full_leg_visuals) << "the legs keep their meshes";
  std::filesystem::remove_all(dir);
}

TEST(RobotGeometry, CorruptMeshesFallBackToPrimitivesWithANotice) {
  const std::string dir = makePackageCopy("latentwalk_corrupt_meshes", true);
  const RobotModel m = loadRobotModel(dir + "/urdf/anymal.urdf", dir, test::robotConfig());
  const render::RobotGeometry g = render::loadRobotGeometry(m);
  EXPECT_TRUE(g.fallback);
  EXPECT_FALSE(g.notice.empty());
  std::filesystem::remove_all(dir);
}

}  // namespace lw
