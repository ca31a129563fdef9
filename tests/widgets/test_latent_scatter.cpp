// The latent map's scatter as one picture: its pixels are the draw list's quads blended over the
// map's background, and a map given it as a texture draws one image instead of a quad a point.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>

#include "latent_map.h"
#include "widget_style.h"

namespace lw {
namespace {

std::uint32_t blendedOverBackground(ImU32 colour) {
  const float a = float((colour >> IM_COL32_A_SHIFT) & 0xFF) / 255.0f;
  const int background[3] = {20, 23, 28};
  std::uint32_t out = IM_COL32_A_MASK;
  const int shifts[3] = {IM_COL32_R_SHIFT, IM_COL32_G_SHIFT, IM_COL32_B_SHIFT};
  for (int c = 0; c < 3; ++c)
    out |= std::uint32_t(std::lround(float((colour >> shifts[c]) & 0xFF) * a + float(background[c]) * (1 - a))) << shifts[c];
  return out;
}

TEST(LatentScatter, PointsAreSquaresBlendedOverTheBackground) {
  // Two points: the bounds put the first 10 px in from the bottom-left, the second from the top-right.
  const std::vector<widgets::LatentMapPoint> points = {{0, 0, 2, true}, {1, 1, 5, false}};
  widgets::LatentMapView view;
  view.points = &points;
  const widgets::LatentScatterImage image = widgets::latentScatterImage(view, ImVec2(100, 60));
  ASSERT_EQ(image.width, 92);
  ASSERT_EQ(image.height, 52);
  EXPECT_EQ(image.x, 4);
  EXPECT_EQ(image.y, 4);
  auto at = [&](int map_x, int map_y) { return image.rgba[std::size_t(map_y - image.y) * 92 + std::size_t(map_x - image.x)]; };
  const std::uint32_t background = IM_COL32(20, 23, 28, 255);
  // The first point's centre is (10, 50) in the map: the pixels whose centres lie within 1.8 px.
  const std::uint32_t first = blendedOverBackground(widgets::stanceColour(2, 0.75f));
  for (int y = 48; y <= 51; ++y)
    for (int x = 8; x <= 11; ++x) EXPECT_EQ(at(x, y), first) << x << "," << y;
  EXPECT_EQ(at(7, 50), background);
  EXPECT_EQ(at(12, 50), background);
  EXPECT_EQ(at(10, 47), background);
  EXPECT_EQ(at(10, 52), background);
  EXPECT_EQ(at(90, 10), blendedOverBackground(widgets::stanceColour(5, 0.75f)));  // (90, 10)
  EXPECT_EQ(at(50, 30), background);
  view.colour_by_stance = false;
  EXPECT_EQ(widgets::latentScatterImage(view, ImVec2(100, 60)).rgba[std::size_t(50 - 4) * 92 + 10 - 4],
            blendedOverBackground(widgets::stableColour(true, 0.7f)));
  view.points = nullptr;
  const widgets::LatentScatterImage empty = widgets::latentScatterImage(view, ImVec2(100, 60));
  EXPECT_EQ(std::count(empty.rgba.begin(), empty.rgba.end(), background), 92 * 52);
}

// The draw list's vertices for one map of 3,000 points, with and without the scatter's texture.
int mapVertices(const std::vector<widgets::LatentMapPoint>& points, ImTextureID texture) {
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(800, 600);
  io.IniFilename = nullptr;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  widgets::LatentMapView view;
  view.points = &points;
  view.scatter_texture = texture;
  for (int frame = 0; frame < 2; ++frame) {  // a new window shows from its second frame
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(500, 400));
    ImGui::Begin("panel");
    widgets::latentMap("map", view, ImVec2(400, 300));
    ImGui::End();
    ImGui::Render();
  }
  const int vertices = ImGui::GetDrawData()->TotalVtxCount;
  ImGui::DestroyContext();
  return vertices;
}

TEST(LatentScatter, AMapWithItsTextureDrawsOneImage) {
  std::vector<widgets::LatentMapPoint> points;
  for (int i = 0; i < 3000; ++i) points.push_back({std::sin(0.1f * float(i)), std::cos(0.37f * float(i)), i % 8, i % 3 == 0});
  const int quads = mapVertices(points, nullptr);
  const int image = mapVertices(points, reinterpret_cast<ImTextureID>(std::intptr_t(7)));
  EXPECT_GE(quads - image, 4 * 3000 - 4);
  EXPECT_LT(image, 400);
}

}  // namespace
}  // namespace lw
