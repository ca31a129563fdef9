// Headless screenshot tests of the renderer: named scenes drawn off-screen with OSMesa and
// compared with the references in screenshots/ (see screenshot_compare.h for the tolerance).
#include <gtest/gtest.h>

#include "gl.h"
#include "image_compare.h"
#include "offscreen_context.h"
#include "renderer.h"
#include "sampling.h"
#include "screenshot_compare.h"
#include "test_support.h"

namespace lw {
namespace {
constexpr int kWidth = 640, kHeight = 360;

struct RenderFixture {
  render::OffscreenContext context{kWidth, kHeight};
  render::RobotGeometry meshes = render::loadRobotGeometry(test::robotModel());
  render::RobotGeometry primitives = render::primitiveGeometry(test::robotModel());
  render::Renderer full{meshes, primitives, app::shaderDirectory()};
  render::Renderer fallback{primitives, primitives, app::shaderDirectory()};
};

RenderFixture& fixture() {
  static RenderFixture f;
  return f;
}

Snapshot snapshotFor(int stance, bool want_stable, std::uint64_t seed) {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  Rng rng(seed);
  for (int attempt = 0; attempt < 10000; ++attempt)
    if (auto s = drawSnapshot(ctx, stance, rng); s && s->stable == want_stable) return *s;
  throw std::runtime_error("no such snapshot");
}

Snapshot nominal() {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  return *nominalSnapshot(ctx);
}

cv::Mat draw(render::Renderer& renderer, const Snapshot& s, const std::string& camera, double margin = 0) {
  render::SceneOptions options;
  options.margin = margin;
  const render::Scene scene = render::sceneFromSnapshot(test::robotModel(), s, options);
  render::OrbitCamera cam = render::cameraPreset(camera, Eigen::Vector3d(s.base_position_in_world.x(), s.base_position_in_world.y(), 0.3));
  renderer.draw(scene, cam, 0, 0, kWidth, kHeight);
  return fixture().context.readBgr();
}

void expectMatches(const cv::Mat& img, const std::string& name) {
  const test::ScreenshotResult r = test::compareWithReference(img, name);
  EXPECT_TRUE(r.match) << r.message;
}
}  // namespace

TEST(RenderScreenshot, NominalStance) {
  ASSERT_FALSE(fixture().meshes.fallback) << fixture().meshes.notice;
  expectMatches(draw(fixture().full, nominal(), "three-quarter"), "render-nominal.png");
}

TEST(RenderScreenshot, UnstablePoseWithSupportPolygonAndCom) {
  const Snapshot s = snapshotFor(3, false, 11);  // LF in the air, CoM outside the triangle
  const render::Scene scene = render::sceneFromSnapshot(test::robotModel(), s);
  EXPECT_FALSE(scene.overlays.com_inside);
  EXPECT_GT(scene.tint_strength, 0.0f);  // drawn in red
  EXPECT_EQ(scene.overlays.support_polygon.size(), 3u);
  expectMatches(draw(fixture().full, s, "front", 0.31), "render-unstable.png");
}

TEST(RenderScreenshot, WalkFrameThreeQuarter) {
  const Snapshot s = snapshotFor(5, true, 5);  // RH swinging, stable
  expectMatches(draw(fixture().full, s, "three-quarter"), "render-walk-frame.png");
}

TEST(RenderScreenshot, PrimitiveFallback) {
  expectMatches(draw(fixture().fallback, nominal(), "side"), "render-fallback.png");
}

TEST(RenderScreenshot, ImageIsNotBlank) {
  // A guard against a reference that was itself captured blank.
  const cv::Mat img = draw(fixture().full, nominal(), "front");
  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 20.0);
}


// Every other robot of assets/robots/ at its nominal stance, framed by its size: its own meshes
// with collision primitives for the bodies whose mesh the description lacks (ANYmal B's base,
// Go1's trunk), named in the geometry's notice.
class RobotNominalScreenshot : public ::testing::TestWithParam<std::string> {};

TEST_P(RobotNominalScreenshot, MatchesItsReference) {
  const RobotModel& model = test::robotModel(GetParam());
  const RobotConfig& config = test::robotConfig(GetParam());
  fixture();  // the GL context, before any GL object
  const render::RobotGeometry meshes = render::loadRobotGeometry(model);
  EXPECT_FALSE(meshes.fallback) << meshes.notice;
  EXPECT_NE(meshes.notice.find("drawn as collision primitives"), std::string::npos) << meshes.notice;
  render::Renderer renderer{meshes, render::primitiveGeometry(model), app::shaderDirectory()};
  SelfCollisionChecker collisions(model, config.self_collision_excluded_pairs);
  SamplingContext ctx{model, config, collisions};
  const auto s = nominalSnapshot(ctx);
  ASSERT_TRUE(s.has_value());
  const render::Scene scene = render::sceneFromSnapshot(model, *s);
  EXPECT_TRUE(scene.overlays.com_inside);
  EXPECT_EQ(scene.overlays.support_polygon.size(), 4u);
  const double framing = render::framingScale(config);
  render::OrbitCamera cam = render::cameraPreset("three-quarter", Eigen::Vector3d(s->base_position_in_world.x(), s->base_position_in_world.y(), 0.3 * framing), framing);
  renderer.draw(scene, cam, 0, 0, kWidth, kHeight);
  expectMatches(fixture().context.readBgr(), "render-nominal-" + GetParam() + ".png");
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotNominalScreenshot, ::testing::Values("anymal_b", "go1"),
                         [](const ::testing::TestParamInfo<std::string>& param_info) { return param_info.param; });

// The 3D view drawn at a reduced resolution and stretched onto the viewport (the studio's
// frame-rate governor): the same picture, softer. At half scale it still matches the full-size
// reference within the screenshot tolerance, but it is not the full-size image (fine edges
// blur), and it covers the viewport only (the pixels outside keep their colour).
TEST(RenderScreenshot, ReducedResolutionStretchesOntoTheViewport) {
  render::Renderer& r = fixture().full;
  const cv::Mat full = draw(r, nominal(), "three-quarter");
  r.setResolutionScale(0.5);
  EXPECT_DOUBLE_EQ(r.resolutionScale(), 0.5);
  const cv::Mat half = draw(r, nominal(), "three-quarter");
  r.setResolutionScale(0.1);
  EXPECT_DOUBLE_EQ(r.resolutionScale(), 0.25);
  r.setResolutionScale(1.0);
  EXPECT_TRUE(render::compareImages(half, full, 40, 0.02).match);
  EXPECT_GT(cv::norm(half, full, cv::NORM_L1), 0.0);
  const cv::Mat again = draw(r, nominal(), "three-quarter");
  EXPECT_EQ(cv::norm(again, full, cv::NORM_L1), 0.0);  // back at full size, byte for byte

  // Into a viewport of part of the frame (x 100-419, y 60-239 from the bottom).
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  r.setResolutionScale(0.5);
  const render::Scene scene = render::sceneFromSnapshot(test::robotModel(), nominal());
  r.draw(scene, render::cameraPreset("three-quarter", Eigen::Vector3d(0, 0, 0.3)), 100, 60, 320, 180);
  r.setResolutionScale(1.0);
  const cv::Mat part = fixture().context.readBgr();
  const int top = kHeight - 240;  // the image's rows run top down
  EXPECT_EQ(cv::countNonZero(part.reshape(1)), cv::countNonZero(part(cv::Rect(100, top, 320, 180)).clone().reshape(1)));
  EXPECT_GT(cv::countNonZero(part(cv::Rect(100, top, 320, 180)).clone().reshape(1)), 0.9 * 320 * 180 * 3);  // the sky is not black
}

}  // namespace lw
