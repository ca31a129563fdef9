// The status bar along the bottom of the studio window: a left message, right-aligned facts
// (fps, AM mode, model) and an optional warning. Returns true when the help button is clicked.
#pragma once
#include <imgui.h>
#include <string>

namespace lw::widgets {

struct StatusBarView {
  std::string left;     // what is happening
  std::string right;    // fps, AM mode, files
  std::string warning;  // shown in amber when not empty
};

bool statusBar(const StatusBarView& view, ImVec2 pos, ImVec2 size);

}  // namespace lw::widgets
