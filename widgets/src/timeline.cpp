#include "timeline.h"

#include <algorithm>
#include <cstdio>

namespace lw::widgets {

TimelineEvents timeline(const char* id, int tick, int ticks, double time_s, bool playing) {
  TimelineEvents e;
  ImGui::PushID(id);
  if (ImGui::Button(playing ? "Pause" : "Play", ImVec2(56, 0))) e.toggle_play = true;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Play or pause the walk from the shown tick (T)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-70);
  int t = tick;
  if (ImGui::SliderInt("##tick", &t, 0, ticks > 0 ? ticks - 1 : 0, "tick %d")) e.scrubbed_to = t;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Drag to scrub the walk tick by tick (200 ticks a second)");
  ImGui::SameLine();
  ImGui::Text("%.2f s", time_s);
  ImGui::PopID();
  return e;
}

int timelineCurves(const char* id, const TimelineCurves& c, ImVec2 size) {
  ImGui::PushID(id);
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##curves", size);
  const bool active = ImGui::IsItemActive(), hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 e(o.x + size.x, o.y + size.y);
  dl->AddRectFilled(o, e, IM_COL32(20, 23, 28, 255), 3.0f);
  const float top = o.y + 16, bottom = e.y - 3, left = o.x + 3, right = e.x - 3;
  const int n = std::max(1, c.ticks);
  auto xs = [&](int tick) { return left + (right - left) * float(tick) / float(std::max(1, n - 1)); };
  auto ys = [&](float v) { return bottom - std::clamp(v, 0.0f, 1.0f) * (bottom - top); };
  dl->PushClipRect(o, e, true);
  if (c.ticks_per_window > 0)
    for (int w = c.ticks_per_window; w < n; w += c.ticks_per_window) dl->AddLine(ImVec2(xs(w), top), ImVec2(xs(w), bottom), IM_COL32(52, 58, 68, 255));
  const float half = ys(0.5f);
  for (float x = left; x < right; x += 10) dl->AddLine(ImVec2(x, half), ImVec2(std::min(x + 5, right), half), IM_COL32(70, 76, 86, 255));
  static const ImU32 kBitColours[4] = {IM_COL32(240, 170, 80, 200), IM_COL32(200, 120, 230, 200), IM_COL32(90, 180, 250, 200),
                                       IM_COL32(250, 110, 130, 200)};
  auto polyline = [&](const std::vector<float>& v, ImU32 colour, float thickness) {
    std::vector<ImVec2> line;
    const int count = std::min<int>(int(v.size()), n);
    const int stride = std::max(1, count / std::max(1, int(right - left)));  // about one point per pixel
    for (int i = 0; i < count; i += stride) line.push_back(ImVec2(xs(i), ys(v[std::size_t(i)])));
    if (line.size() > 1) dl->AddPolyline(line.data(), int(line.size()), colour, 0, thickness);
  };
  float legend_x = left + 2;
  auto legend = [&](const char* text, ImU32 colour) {
    dl->AddText(ImVec2(legend_x, o.y + 1), colour, text);
    legend_x += ImGui::CalcTextSize(text).x + 10;
  };
  for (int b = 0; b < 4; ++b)
    if (c.stance_bits[std::size_t(b)]) polyline(*c.stance_bits[std::size_t(b)], kBitColours[b], 1.2f);
  if (c.p_stable) polyline(*c.p_stable, IM_COL32(90, 200, 140, 255), 1.8f);
  if (c.p_stable && !c.p_stable->empty()) legend("p_stable", IM_COL32(90, 200, 140, 255));
  for (int b = 0; b < 4; ++b)
    if (c.stance_bits[std::size_t(b)]) {
      char label[8];
      std::snprintf(label, sizeof label, "s%d", b);
      legend(label, kBitColours[b]);
    }
  const float cursor = xs(std::clamp(c.tick, 0, n - 1));
  dl->AddLine(ImVec2(cursor, o.y), ImVec2(cursor, e.y), IM_COL32(255, 255, 255, 220), 1.5f);
  dl->PopClipRect();
  int scrubbed = -1;
  if (active && c.ticks > 0) {
    const float mx = ImGui::GetIO().MousePos.x;
    scrubbed = std::clamp(int((mx - left) / std::max(1.0f, right - left) * float(n - 1) + 0.5f), 0, n - 1);
  }
  if (hovered && !active)
    ImGui::SetTooltip("The plan along its ticks: p_stable (green) and the stance bits s0-s3.\nClick or drag to scrub the walk.");
  ImGui::PopID();
  return scrubbed;
}

}  // namespace lw::widgets
