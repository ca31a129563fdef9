// Loading the ANYmal C meshes with assimp: counts, placement of every visual against an
// independent walk of the URDF, and the primitive fallback for missing or corrupt meshes.
#include <gtest/gtest.h>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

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
}  // namespace

TEST(RobotGeometry, LoadsEveryMeshAndTexture) {
  const render::RobotGeometry g = render::loadRobotGeometry(test::robotModel());
  ASSERT_FALSE(g.fallback) << g.notice;
  EXPECT_EQ(test::robotModel().visuals.size(), 45u);
  EXPECT_EQ(g.visuals.size(), 50u);  // some COLLADA files hold two meshes
  EXPECT_EQ(g.triangleCount(), 58320u);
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
