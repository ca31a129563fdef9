#include "status_bar.h"

namespace lw::widgets {

bool statusBar(const StatusBarView& view, ImVec2 pos, ImVec2 size) {
  ImGui::SetNextWindowPos(pos);
  ImGui::SetNextWindowSize(size);
  ImGui::PushStyleColor(ImGuiCol_WindowBg, IM_COL32(22, 60, 100, 255));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 4));
  ImGui::Begin("##status", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus);
  const bool help = ImGui::SmallButton("? help");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Show or hide the shortcuts (H or F1)");
  ImGui::SameLine();
  ImGui::TextUnformatted(view.left.c_str());
  if (!view.warning.empty()) {
    ImGui::SameLine(0, 18);
    ImGui::TextColored(ImVec4(1.0f, 0.78f, 0.35f, 1.0f), "%s", view.warning.c_str());
  }
  const float w = ImGui::CalcTextSize(view.right.c_str()).x;
  ImGui::SameLine(size.x - w - 10);
  ImGui::TextUnformatted(view.right.c_str());
  ImGui::End();
  ImGui::PopStyleVar();
  ImGui::PopStyleColor();
  return help;
}

}  // namespace lw::widgets
