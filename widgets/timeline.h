// The timeline of a walk plan: play/pause and a scrubbing slider over its ticks, and the plan's
// curves along it (p_stable and the four stance-bit probabilities per tick, the shown tick as
// a cursor), on which a click or a drag scrubs too. They return what the user did.
#pragma once
#include <imgui.h>

#include <array>
#include <vector>

namespace lw::widgets {

struct TimelineEvents {
  int scrubbed_to = -1;
  bool toggle_play = false;
};

TimelineEvents timeline(const char* id, int tick, int ticks, double time_s, bool playing);

struct TimelineCurves {
  const std::vector<float>* p_stable = nullptr;             // per tick; null or empty: not drawn
  std::array<const std::vector<float>*, 4> stance_bits{};   // per tick; null: not drawn
  int tick = 0, ticks = 0;
  int ticks_per_window = 0;  // > 0: window boundaries drawn
};

// Returns the tick under the mouse while the left button is held on the curves, else -1.
int timelineCurves(const char* id, const TimelineCurves& curves, ImVec2 size);

}  // namespace lw::widgets
