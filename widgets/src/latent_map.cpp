#include "latent_map.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "widget_style.h"

namespace lw::widgets {
namespace {
constexpr float kPickRadiusPx = 6.0f;
constexpr float kPointRadiusPx = 1.8f;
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
  dl->AddRectFilled(origin, end, IM_COL32(20, 23, 28, 255), 4.0f);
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
  float x0 = FLT_MAX, x1 = -FLT_MAX, y0 = FLT_MAX, y1 = -FLT_MAX;
  for (const auto& p : pts) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const float pad = 10.0f;
  const float sx = (size.x - 2 * pad) / std::max(1e-6f, x1 - x0), sy = (size.y - 2 * pad) / std::max(1e-6f, y1 - y0);
  auto toScreen = [&](float x, float y) {
    return ImVec2(origin.x + pad + (x - x0) * sx, origin.y + size.y - pad - (y - y0) * sy);
  };
  dl->PushClipRect(origin, end, true);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  float best = kPickRadiusPx * kPickRadiusPx;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const ImVec2 s = toScreen(pts[i].x, pts[i].y);
    const ImU32 c = view.colour_by_stance ? stanceColour(pts[i].stance, 0.75f) : stableColour(pts[i].stable, 0.7f);
    dl->AddRectFilled(ImVec2(s.x - kPointRadiusPx, s.y - kPointRadiusPx), ImVec2(s.x + kPointRadiusPx, s.y + kPointRadiusPx), c);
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
