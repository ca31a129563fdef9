// The latent map widget: the kernel-PCA projection of test-set codes as a scatter coloured by
// stance or by stable/unstable, the current code and the AM trail on it, a tooltip for the
// point under the cursor; returns the point clicked. Draws what it is given; owns nothing.
#pragma once
#include <imgui.h>

#include <cstdint>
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
  // The scatter as a texture of latentScatterImage(this view, the same size), or null: the
  // map then draws two triangles a point (thousands; a software rasteriser's cost is per triangle).
  ImTextureID scatter_texture = nullptr;
};

// The map's points alone as an opaque picture of its inside, blended over its background as the
// draw list blends them, for a caller to keep as a texture while the points, the colouring and
// the size stay the same.
struct LatentScatterImage {
  int x = 0, y = 0, width = 0, height = 0;  // where it goes, in pixels from the map's top-left corner
  std::vector<std::uint32_t> rgba;          // IM_COL32 values (R in the low byte), top row first
};
LatentScatterImage latentScatterImage(const LatentMapView& view, ImVec2 size);

struct LatentMapEvents {
  int picked = -1;   // index of the point clicked
  int hovered = -1;  // index of the point under the cursor
  bool toggle_colouring = false;
};

LatentMapEvents latentMap(const char* id, const LatentMapView& view, ImVec2 size);

}  // namespace lw::widgets
