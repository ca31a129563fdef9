#include "stance_picker.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "stance.h"
#include "widget_style.h"

namespace lw::widgets {

void drawStanceDiagram(ImDrawList* dl, ImVec2 min, ImVec2 max, int stance, ImU32 accent) {
  const float w = max.x - min.x, h = max.y - min.y;
  const ImVec2 c(min.x + 0.5f * w, min.y + 0.5f * h);
  const float body_l = 0.46f * w, body_w = 0.22f * h;
  dl->AddRectFilled(ImVec2(c.x - body_l / 2, c.y - body_w / 2), ImVec2(c.x + body_l / 2, c.y + body_w / 2),
                    IM_COL32(120, 128, 140, 255), 3.0f);
  dl->AddTriangleFilled(ImVec2(c.x + body_l / 2 + 1, c.y - body_w / 3), ImVec2(c.x + body_l / 2 + 1, c.y + body_w / 3),
                        ImVec2(c.x + body_l / 2 + 6, c.y), IM_COL32(120, 128, 140, 255));
  const auto offsets = lw::nominalFootOffsetSteps(stance);
  const lw::ContactSet contact = lw::stanceContacts(stance);
  const float step_px = 0.14f * w, r = 0.075f * h + 1.0f;
  for (int leg = 0; leg < lw::kLegs; ++leg) {
    const bool front = lw::isFrontLeg(leg), left = lw::isLeftLeg(leg);
    const float x = c.x + (front ? 0.31f : -0.31f) * w + float(offsets[std::size_t(leg)]) * step_px;
    const float y = c.y + (left ? -0.33f : 0.33f) * h;
    if (contact[std::size_t(leg)]) dl->AddCircleFilled(ImVec2(x, y), r, accent, 14);
    else dl->AddCircle(ImVec2(x, y), r, accent, 14, 1.6f);
  }
}

int stancePicker(const char* id, const StancePickerView& view, float cell_width, int columns) {
  int clicked = -1;
  ImGui::PushID(id);
  const float cell_h = cell_width * 0.62f;
  for (int s = 0; s < lw::kStances; ++s) {
    if (s % std::max(1, columns) != 0) ImGui::SameLine(0, 6);
    ImGui::PushID(s);
    const ImVec2 p = ImGui::GetCursorScreenPos();
    if (ImGui::InvisibleButton("##stance", ImVec2(cell_width, cell_h + 16))) clicked = s;
    const bool hovered = ImGui::IsItemHovered();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const ImVec2 q(p.x + cell_width, p.y + cell_h + 16);
    const bool is_goal = view.goal == s;
    dl->AddRectFilled(p, q, is_goal ? IM_COL32(38, 62, 88, 255) : hovered ? IM_COL32(40, 45, 54, 255) : IM_COL32(28, 31, 37, 255),
                      4.0f);
    if (is_goal) dl->AddRect(p, q, IM_COL32(90, 170, 255, 255), 4.0f, 0, 2.0f);
    drawStanceDiagram(dl, ImVec2(p.x + 2, p.y + 2), ImVec2(q.x - 2, p.y + cell_h), s, stanceColour(s));
    char label[24];
    std::snprintf(label, sizeof label, "%d%s", s, view.predicted == s ? " *" : "");
    dl->AddText(ImVec2(p.x + 5, p.y + cell_h), view.predicted == s ? IM_COL32(255, 255, 255, 255) : IM_COL32(150, 156, 166, 255),
                label);
    if (hovered) {
      const int swing = lw::swingLeg(s);
      ImGui::SetTooltip("stance %d: %s\nclick: make it the goal of AM (adds a stance term to the loss)", s,
                        swing < 0 ? "four feet on the ground" : (std::string(lw::kLegNames[std::size_t(swing)]) + " in the air").c_str());
    }
    ImGui::PopID();
  }
  ImGui::PopID();
  return clicked;
}

}  // namespace lw::widgets
