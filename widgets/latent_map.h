// The latent map widget: the kernel-PCA projection of test-set codes as a scatter coloured by
// stance or by stable/unstable, the current code and the AM trail on it, a tooltip for the
// point under the cursor; returns the point clicked. Draws what it is given; owns nothing.
#pragma once
#include <imgui.h>
#include <string>
#include <vector>

namespace lw::widgets {

struct LatentMapPoint {
  float x = 0, y = 0;  // map coordinates
  int stance = 0;
  bool stable = false;
};

struct LatentMapView {
  const std::vector<LatentMapPoint>* points = nullptr;  // null or empty: `message` is shown
  bool colour_by_stance = true;
  bool has_current = false;
  ImVec2 current{0, 0};
  const std::vector<ImVec2>* trail = nullptr;  // oldest first
  std::string message;                         // why there is no map
};

struct LatentMapEvents {
  int picked = -1;   // index of the point clicked
  int hovered = -1;  // index of the point under the cursor
  bool toggle_colouring = false;
};

LatentMapEvents latentMap(const char* id, const LatentMapView& view, ImVec2 size);

}  // namespace lw::widgets
