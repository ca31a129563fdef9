#include "timeline.h"

namespace lw::widgets {

TimelineEvents timeline(const char* id, int tick, int ticks, double time_s, bool playing) {
  TimelineEvents e;
  ImGui::PushID(id);
  if (ImGui::Button(playing ? "Pause" : "Play", ImVec2(56, 0))) e.toggle_play = true;
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-70);
  int t = tick;
  if (ImGui::SliderInt("##tick", &t, 0, ticks > 0 ? ticks - 1 : 0, "tick %d")) e.scrubbed_to = t;
  ImGui::SameLine();
  ImGui::Text("%.2f s", time_s);
  ImGui::PopID();
  return e;
}

}  // namespace lw::widgets
