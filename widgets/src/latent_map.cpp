#include "latent_map.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "widget_style.h"

namespace lw::widgets {
namespace {
constexpr float kPickRadiusPx = 6.0f;
constexpr float kPointRadiusPx = 1.8f;
constexpr float kPad = 10.0f;       // between the map's edge and its outermost points
constexpr float kScatterInset = 4;  // the scatter image leaves the rounded corners (radius 4) alone
constexpr ImU32 kBackground = IM_COL32(20, 23, 28, 255);

// Map coordinates to pixels from the map's top-left corner: the points' bounds fill it, padded.
struct MapFrame {
  float x0 = 0, y0 = 0, sx = 1, sy = 1, height = 0;
  ImVec2 toLocal(float x, float y) const { return ImVec2(kPad + (x - x0) * sx, height - kPad - (y - y0) * sy); }
};
MapFrame mapFrame(const std::vector<LatentMapPoint>& pts, ImVec2 size) {
  float x0 = FLT_MAX, x1 = -FLT_MAX, y0 = FLT_MAX, y1 = -FLT_MAX;
  for (const auto& p : pts) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  return {x0, y0, (size.x - 2 * kPad) / std::max(1e-6f, x1 - x0), (size.y - 2 * kPad) / std::max(1e-6f, y1 - y0), size.y};
}
// Where the scatter image goes in a map of `size`: inset from the rounded corners, whole pixels.
LatentScatterImage scatterPlacement(ImVec2 size) {
  LatentScatterImage image;
  image.x = image.y = int(kScatterInset);
  image.width = std::max(0, int(std::floor(size.x)) - 2 * int(kScatterInset));
  image.height = std::max(0, int(std::floor(size.y)) - 2 * int(kScatterInset));
  return image;
}
ImU32 pointColour(const LatentMapView& view, const LatentMapPoint& p) {
  return view.colour_by_stance ? stanceColour(p.stance, 0.75f) : stableColour(p.stable, 0.7f);
}
}  // namespace

LatentScatterImage latentScatterImage(const LatentMapView& view, ImVec2 size) {
  LatentScatterImage image = scatterPlacement(size);
  image.rgba.assign(std::size_t(image.width) * std::size_t(image.height), kBackground);
  if (!view.points || view.points->empty()) return image;
  const MapFrame frame = mapFrame(*view.points, size);
  for (const auto& p : *view.points) {
    const ImVec2 c = frame.toLocal(p.x, p.y);
    const ImU32 colour = pointColour(view, p);
    const float alpha = float((colour >> IM_COL32_A_SHIFT) & 0xFF) / 255.0f;
    // The pixels whose centres fall in the square, as the rasteriser fills the draw list's quad.
    const int i0 = std::max(0, int(std::ceil(c.x - kPointRadiusPx - 0.5f)) - image.x);
    const int i1 = std::min(image.width, int(std::ceil(c.x + kPointRadiusPx - 0.5f)) - image.x);
    const int j0 = std::max(0, int(std::ceil(c.y - kPointRadiusPx - 0.5f)) - image.y);
    const int j1 = std::min(image.height, int(std::ceil(c.y + kPointRadiusPx - 0.5f)) - image.y);
    for (int j = j0; j < j1; ++j)
      for (int i = i0; i < i1; ++i) {
        std::uint32_t& dst = image.rgba[std::size_t(j) * std::size_t(image.width) + std::size_t(i)];
        std::uint32_t out = IM_COL32_A_MASK;
        for (int shift : {IM_COL32_R_SHIFT, IM_COL32_G_SHIFT, IM_COL32_B_SHIFT}) {
          const float src = float((colour >> shift) & 0xFF), under = float((dst >> shift) & 0xFF);
          out |= std::uint32_t(std::lround(src * alpha + under * (1 - alpha))) << shift;
        }
        dst = out;
      }
  }
  return image;
}

LatentMapEvents latentMap(const char* id, const LatentMapView& view, ImVec2 size) {
  LatentMapEvents events;
  ImGui::PushID(id);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##map", size);
  const bool hovered = ImGui::IsItemHovered();
  const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 end(origin.x + size.x, origin.y + size.y);
  dl->AddRectFilled(origin, end, kBackground, 4.0f);
  dl->AddRect(origin, end, IM_COL32(60, 66, 76, 255), 4.0f);
  const bool empty = !view.points || view.points->empty();
  if (empty) {
    const char* msg = view.message.empty() ? "no latent map" : view.message.c_str();
    const float wrap = size.x - 24;
    const ImVec2 ts = ImGui::CalcTextSize(msg, nullptr, false, wrap);
    dl->AddText(nullptr, 0.0f, ImVec2(origin.x + 12, origin.y + (size.y - ts.y) * 0.5f), IM_COL32(200, 170, 110, 255), msg,
                nullptr, wrap);
    ImGui::PopID();
    return events;
  }
  const auto& pts = *view.points;
  const MapFrame frame = mapFrame(pts, size);
  auto toScreen = [&](float x, float y) {
    const ImVec2 local = frame.toLocal(x, y);
    return ImVec2(origin.x + local.x, origin.y + local.y);
  };
  dl->PushClipRect(origin, end, true);
  if (view.scatter_texture) {
    const LatentScatterImage place = scatterPlacement(size);
    const ImVec2 at(std::floor(origin.x) + float(place.x), std::floor(origin.y) + float(place.y));
    dl->AddImage(view.scatter_texture, at, ImVec2(at.x + float(place.width), at.y + float(place.height)));
  }
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  float best = kPickRadiusPx * kPickRadiusPx;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const ImVec2 s = toScreen(pts[i].x, pts[i].y);
    if (!view.scatter_texture)
      dl->AddRectFilled(ImVec2(s.x - kPointRadiusPx, s.y - kPointRadiusPx), ImVec2(s.x + kPointRadiusPx, s.y + kPointRadiusPx), pointColour(view, pts[i]));
    if (hovered) {
      const float d = (s.x - mouse.x) * (s.x - mouse.x) + (s.y - mouse.y) * (s.y - mouse.y);
      if (d < best) best = d, events.hovered = int(i);
    }
  }
  if (view.trail && view.trail->size() > 1) {
    std::vector<ImVec2> line;
    line.reserve(view.trail->size());
    for (const ImVec2& t : *view.trail) line.push_back(toScreen(t.x, t.y));
    dl->AddPolyline(line.data(), int(line.size()), IM_COL32(255, 255, 255, 220), 0, 2.0f);
    dl->AddCircle(line.front(), 4.0f, IM_COL32(255, 255, 255, 200), 12, 1.5f);
  }
  if (view.has_current) {
    const ImVec2 c = toScreen(view.current.x, view.current.y);
    dl->AddCircleFilled(c, 6.0f, IM_COL32(255, 255, 255, 255), 16);
    dl->AddCircleFilled(c, 4.0f, IM_COL32(30, 140, 255, 255), 16);
  }
  if (events.hovered >= 0) {
    const auto& p = pts[std::size_t(events.hovered)];
    const ImVec2 s = toScreen(p.x, p.y);
    dl->AddCircle(s, 5.0f, IM_COL32(255, 255, 255, 255), 12, 1.5f);
    ImGui::BeginTooltip();
    ImGui::Text("test pose %d", events.hovered);
    ImGui::TextColored(toVec4(stanceColour(p.stance)), "stance %d", p.stance);
    ImGui::SameLine();
    ImGui::TextColored(toVec4(stableColour(p.stable)), "%s", p.stable ? "stable" : "unstable");
    ImGui::TextDisabled("click to load this pose");
    ImGui::EndTooltip();
    if (clicked) events.picked = events.hovered;
  }
  dl->PopClipRect();
  ImGui::PopID();
  return events;
}

}  // namespace lw::widgets
