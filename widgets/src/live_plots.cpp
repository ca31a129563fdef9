#include "live_plots.h"

#include <algorithm>
#include <cstdio>

namespace lw::widgets {

bool linePlot(const char* id, const PlotView& view, ImVec2 size) {
  ImGui::PushID(id);
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##plot", size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 e(o.x + size.x, o.y + size.y);
  dl->AddRectFilled(o, e, IM_COL32(20, 23, 28, 255), 3.0f);
  float y_max = view.y_max;
  if (view.auto_max)
    for (const auto& s : view.series)
      if (s.values)
        for (float v : *s.values) y_max = std::max(y_max, v * 1.1f);
  if (view.limit > 0) y_max = std::max(y_max, view.limit * 1.15f);
  const float top = o.y + 16, bottom = e.y - 3, left = o.x + 3, right = e.x - 3;
  auto ys = [&](float v) { return bottom - (std::clamp(v, view.y_min, y_max) - view.y_min) / (y_max - view.y_min) * (bottom - top); };
  dl->PushClipRect(o, e, true);
  for (int g = 1; g < 4; ++g) {
    const float y = top + (bottom - top) * float(g) / 4.0f;
    dl->AddLine(ImVec2(left, y), ImVec2(right, y), IM_COL32(45, 50, 58, 255));
  }
  if (view.limit > 0) {
    const float y = ys(view.limit);
    for (float x = left; x < right; x += 10) dl->AddLine(ImVec2(x, y), ImVec2(std::min(x + 5, right), y), IM_COL32(235, 90, 80, 255), 1.5f);
    dl->AddText(ImVec2(right - ImGui::CalcTextSize(view.limit_label.c_str()).x - 2, y - 14), IM_COL32(235, 110, 100, 255),
                view.limit_label.c_str());
  }
  float legend_x = left + ImGui::CalcTextSize(view.title.c_str()).x + 12;
  dl->AddText(ImVec2(left + 2, o.y + 1), IM_COL32(190, 196, 206, 255), view.title.c_str());
  for (const auto& s : view.series) {
    if (!s.values) continue;
    const auto& v = *s.values;
    const int n = int(v.size()), first = std::max(0, n - view.capacity);
    std::vector<ImVec2> line;
    line.reserve(std::size_t(n - first));
    for (int i = first; i < n; ++i)
      line.push_back(ImVec2(left + (right - left) * float(i - first) / float(std::max(1, view.capacity - 1)), ys(v[std::size_t(i)])));
    if (line.size() > 1) dl->AddPolyline(line.data(), int(line.size()), s.colour, 0, 1.6f);
    if (view.series.size() > 1 || !v.empty()) {
      char label[64];
      if (!v.empty()) std::snprintf(label, sizeof label, "%s %.3g", s.name.c_str(), double(v.back()));
      else std::snprintf(label, sizeof label, "%s", s.name.c_str());
      dl->AddText(ImVec2(legend_x, o.y + 1), s.colour, label);
      legend_x += ImGui::CalcTextSize(label).x + 10;
    }
  }
  dl->PopClipRect();
  ImGui::PopID();
  return hovered;
}

}  // namespace lw::widgets
