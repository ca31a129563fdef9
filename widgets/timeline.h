// The timeline of a walk plan: play/pause and a scrubbing slider over its ticks. Returns the
// tick the user scrubbed to and whether play was toggled.
#pragma once
#include <imgui.h>

namespace lw::widgets {

struct TimelineEvents {
  int scrubbed_to = -1;
  bool toggle_play = false;
};

TimelineEvents timeline(const char* id, int tick, int ticks, double time_s, bool playing);

}  // namespace lw::widgets
