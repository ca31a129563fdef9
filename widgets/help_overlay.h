// The help overlay: a centred panel listing the studio's keyboard and mouse shortcuts.
// Returns false once the user closes it.
#pragma once
#include <imgui.h>
#include <string>
#include <vector>

namespace lw::widgets {

struct Shortcut {
  std::string keys, action;
};

bool helpOverlay(const std::vector<Shortcut>& shortcuts, ImVec2 display);

}  // namespace lw::widgets
