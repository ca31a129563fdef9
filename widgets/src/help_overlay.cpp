#include "help_overlay.h"

namespace lw::widgets {

bool helpOverlay(const std::vector<Shortcut>& shortcuts, ImVec2 display) {
  bool open = true;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.96f);
  // Sized to its text (a fixed 460 px clipped the longest line at 1280 x 720).
  ImGui::Begin("Shortcuts", &open,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_AlwaysAutoResize);
  if (ImGui::BeginTable("##keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
    ImGui::TableSetupColumn("keys", ImGuiTableColumnFlags_WidthFixed);
    ImGui::TableSetupColumn("action", ImGuiTableColumnFlags_WidthFixed);
    for (const Shortcut& s : shortcuts) {
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      ImGui::TextColored(ImVec4(0.55f, 0.80f, 1.0f, 1.0f), "%s", s.keys.c_str());
      ImGui::TableSetColumnIndex(1);
      ImGui::TextUnformatted(s.action.c_str());
    }
    ImGui::EndTable();
  }
  ImGui::Spacing();
  if (ImGui::Button("Close (H)")) open = false;
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Close this help (H, F1 or the window's x)");
  ImGui::End();
  return open;
}

}  // namespace lw::widgets
