// The studio's look shared by every widget: the ImGui theme, the stance palette and the
// stable/unstable colours. Colours only; no state.
#pragma once
#include <imgui.h>

namespace lw::widgets {

void applyStudioStyle();                 // call once after ImGui::CreateContext()
ImU32 stanceColour(int stance, float alpha = 1.0f);  // eight distinct hues, stance 0..7
ImU32 stableColour(bool stable, float alpha = 1.0f);  // green-teal / red
ImVec4 toVec4(ImU32 colour);

}  // namespace lw::widgets
