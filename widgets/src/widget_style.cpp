#include "widget_style.h"

namespace lw::widgets {

void applyStudioStyle() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.ChildRounding = 3.0f;
  s.WindowBorderSize = 0.0f;
  s.FramePadding = ImVec2(6, 4);
  s.ItemSpacing = ImVec2(8, 5);
  s.WindowPadding = ImVec2(10, 8);
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = ImVec4(0.105f, 0.115f, 0.135f, 1.0f);
  c[ImGuiCol_ChildBg] = ImVec4(0.085f, 0.093f, 0.11f, 1.0f);
  c[ImGuiCol_PopupBg] = ImVec4(0.12f, 0.13f, 0.15f, 0.97f);
  c[ImGuiCol_Header] = ImVec4(0.20f, 0.32f, 0.45f, 1.0f);
  c[ImGuiCol_HeaderHovered] = ImVec4(0.25f, 0.40f, 0.56f, 1.0f);
  c[ImGuiCol_Button] = ImVec4(0.20f, 0.28f, 0.38f, 1.0f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.27f, 0.39f, 0.53f, 1.0f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.32f, 0.47f, 0.64f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.16f, 0.18f, 0.21f, 1.0f);
  c[ImGuiCol_CheckMark] = ImVec4(0.45f, 0.78f, 0.95f, 1.0f);
  c[ImGuiCol_Text] = ImVec4(0.88f, 0.90f, 0.93f, 1.0f);
  c[ImGuiCol_TextDisabled] = ImVec4(0.52f, 0.56f, 0.62f, 1.0f);
  c[ImGuiCol_Separator] = ImVec4(0.25f, 0.28f, 0.33f, 1.0f);
}

ImU32 stanceColour(int stance, float alpha) {
  static const ImVec4 palette[8] = {
      {0.90f, 0.36f, 0.33f, 1}, {0.96f, 0.62f, 0.25f, 1}, {0.93f, 0.85f, 0.30f, 1}, {0.52f, 0.80f, 0.35f, 1},
      {0.28f, 0.75f, 0.70f, 1}, {0.35f, 0.60f, 0.95f, 1}, {0.62f, 0.45f, 0.90f, 1}, {0.90f, 0.45f, 0.75f, 1}};
  ImVec4 c = palette[((stance % 8) + 8) % 8];
  c.w = alpha;
  return ImGui::ColorConvertFloat4ToU32(c);
}

ImU32 stableColour(bool stable, float alpha) {
  return ImGui::ColorConvertFloat4ToU32(stable ? ImVec4(0.30f, 0.80f, 0.55f, alpha) : ImVec4(0.92f, 0.30f, 0.28f, alpha));
}

ImVec4 toVec4(ImU32 colour) { return ImGui::ColorConvertU32ToFloat4(colour); }

}  // namespace lw::widgets
