// Live plots: scrolling line charts of values over robot time (p_stable, max joint velocity
// with its limit line, the AM loss terms). Draw only; the series are owned by the caller.
#pragma once
#include <imgui.h>
#include <string>
#include <vector>

namespace lw::widgets {

struct PlotSeries {
  std::string name;
  const std::vector<float>* values = nullptr;  // oldest first
  ImU32 colour = IM_COL32(255, 255, 255, 255);
};

struct PlotView {
  std::string title;
  std::vector<PlotSeries> series;
  float y_min = 0, y_max = 1;
  bool auto_max = false;     // grow y_max to the data
  float limit = -1;          // a dashed horizontal line (negative: none)
  std::string limit_label;
  int capacity = 600;        // samples across the width
};

// Returns true while hovered.
bool linePlot(const char* id, const PlotView& view, ImVec2 size);

}  // namespace lw::widgets
