// One frame of the studio window, the same for the GLFW window and the headless replay: the
// 3D viewport (drawn at once through the shared Renderer) on the left, the latent panel and
// controls on the right, the status bar; handles the viewport's mouse and the shortcuts.
// Call between ImGui::NewFrame() and ImGui::Render(); needs a current GL context.
#pragma once
#include <imgui.h>

#include <string>

#include "renderer.h"
#include "studio_state.h"

namespace lw::app {

struct StudioLayout {
  float viewport_w = 0, viewport_h = 0, panel_x = 0, panel_w = 0, status_h = 0;
};
StudioLayout studioLayout(int width, int height);
void studioFrame(StudioState& s, const StudioInput& input, int width, int height, render::Renderer& renderer);
// Pixel position of a world point in the window (top-left origin), for scripts and tests.
ImVec2 worldToWindow(const StudioState& s, const Eigen::Vector3d& p, int width, int height);
// The studio's state after frame `frame` as one line of JSON (no newline), keys in a fixed
// order: frame, t, width, height, show_help, dragging, am_running, am_space, am_starts, resets,
// p_stable, lp_stable, predicted_stance, stance_goal, colour_by_stance, walk_shown,
// walk_playing, walk_tick, recording, screenshots, camera_distance, fps, base_px [x, y], then the
// planning, physics and goal keys, and render_scale (the 3D view's resolution, 1 = full).
std::string studioStateJson(const StudioState& s, int frame, int width, int height);

}  // namespace lw::app
