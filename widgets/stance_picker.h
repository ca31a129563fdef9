// The stance picker: the eight walk-gait stances as small top-view foot diagrams (as in the
// paper's Fig. 3; filled feet in contact, a ring for the foot in the air, front to the right).
// Returns the stance clicked, or -1.
#pragma once
#include <imgui.h>

namespace lw::widgets {

struct StancePickerView {
  int goal = -1;       // highlighted as the goal
  int predicted = -1;  // marked as the current predicted stance
};

// `columns` cells a row: 4 (two rows) or 8 (one row, for short windows).
int stancePicker(const char* id, const StancePickerView& view, float cell_width, int columns = 4);
// One diagram into a rectangle of the current window's draw list.
void drawStanceDiagram(ImDrawList* dl, ImVec2 min, ImVec2 max, int stance, ImU32 accent);

}  // namespace lw::widgets
