#include "studio_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "help_overlay.h"
#include "kinematics.h"
#include "latent_map.h"
#include "live_plots.h"
#include "scene.h"
#include "stance_picker.h"
#include "status_bar.h"
#include "studio_session.h"
#include "timeline.h"
#include "widget_style.h"

namespace lw::app {
namespace {

constexpr float kStatusBarHeight = 26.0f;
constexpr float kPanelWidthFraction = 0.34f;
constexpr float kPanelMinWidth = 380.0f;
constexpr float kBodyPickRadiusFraction = 0.16f;  // of the viewport height, around the base
constexpr double kOrbitRadPerPixel = 0.008;
constexpr float kTwoRowStancePickerMinHeight = 900.0f;  // viewport px

Eigen::Matrix4d viewProjection(const StudioState& s, const StudioLayout& l) {
  const double aspect = double(l.viewport_w) / std::max(1.0, double(l.viewport_h));
  return (s.ui.camera.projection(aspect) * s.ui.camera.view()).cast<double>();
}

// The ray under a window pixel hits the plane through `point` with normal `normal` at the
// returned point (none when it runs along the plane or away from it).
std::optional<Eigen::Vector3d> pickOnPlaneThrough(const StudioState& s, const StudioLayout& l, float mx, float my, const Eigen::Vector3d& point,
                                                  const Eigen::Vector3d& normal) {
  const Eigen::Matrix4d inv = viewProjection(s, l).inverse();
  const double nx = 2.0 * mx / l.viewport_w - 1.0, ny = 1.0 - 2.0 * my / l.viewport_h;
  Eigen::Vector4d a = inv * Eigen::Vector4d(nx, ny, -1, 1), b = inv * Eigen::Vector4d(nx, ny, 1, 1);
  const Eigen::Vector3d p0 = a.head<3>() / a.w(), p1 = b.head<3>() / b.w();
  const Eigen::Vector3d d = p1 - p0;
  const double along = d.dot(normal);
  if (std::abs(along) < 1e-9) return std::nullopt;
  const double t = (point - p0).dot(normal) / along;
  if (t < 0 || !std::isfinite(t)) return std::nullopt;
  return p0 + t * d;
}

// The ray under a window pixel hits the horizontal plane z = height at the returned point.
std::optional<Eigen::Vector3d> pickOnPlane(const StudioState& s, const StudioLayout& l, float mx, float my, double height) {
  return pickOnPlaneThrough(s, l, mx, my, Eigen::Vector3d(0, 0, height), Eigen::Vector3d::UnitZ());
}

const std::vector<widgets::Shortcut>& shortcuts() {
  static const std::vector<widgets::Shortcut> list{
      {"Left drag on body", "drag-perturb: move the base, feet stay"},
      {"Release", "latent-AM recovers at 200 Hz (if unstable)"},
      {"Left drag elsewhere", "orbit the camera"},
      {"Right drag / wheel", "pan / zoom"},
      {"Space", "run AM from the current pose"},
      {"I", "switch latent-AM / input-AM"},
      {"C", "map colours: stance / stable"},
      {"R", "reset to the nominal stance (standing again in physics)"},
      {"T", "play / pause the walk plan"},
      {"W", "plan a walk (windows set in the panel)"},
      {"Shift + click / drag on ground", "the walk's goal / its heading"},
      {"L", "live physics on / off (Bullet; --physics mujoco)"},
      {"Ctrl + left drag on body", "live physics: pull the body with a spring"},
      {"K", "live physics: push (the panel's impulse and direction)"},
      {"F9", "start / stop recording (MP4)"},
      {"F12 or P", "screenshot (PNG)"},
      {"H or F1", "this help"},
      {"Esc", "quit"},
  };
  return list;
}

void handleKeys(StudioState& s, const StudioInput& in) {
  for (int k : in.keys_pressed) {
    switch (k) {
      case kKeyHelp: s.ui.show_help = !s.ui.show_help; break;
      case kKeyScreenshot: s.capture.screenshot_requested = true; break;
      case kKeyRecord: s.capture.recording = !s.capture.recording; break;
      case kKeyReset:
        if (physicsOn(s)) resetPhysics(s);
        else resetToNominal(s);
        break;
      case kKeyPhysics: togglePhysics(s); break;
      case kKeyPush: pushPhysics(s); break;
      case kKeyAmSpace:
        s.am.space = s.am.space == AmSpace::Latent ? AmSpace::Input : AmSpace::Latent;
        showToast(s, s.am.space == AmSpace::Latent ? "Latent-AM" : "Input-AM");
        break;
      case kKeyColouring: s.latent.colour_by_stance = !s.latent.colour_by_stance; break;
      case kKeyPlay:
        if (s.timeline.walk) s.timeline.shown = true, s.timeline.playing = !s.timeline.playing;
        break;
      case kKeyQuit: s.ui.quit = true; break;
      case kKeyRecover: startAm(s); break;
      case kKeyPlanWalk: startWalkPlanning(s); break;
      default: break;
    }
  }
}

void handleViewportMouse(StudioState& s, const StudioInput& in, const StudioLayout& l) {
  const bool inside = in.mouse_x >= 0 && in.mouse_y >= 0 && in.mouse_x < l.viewport_w && in.mouse_y < l.viewport_h;
  const bool over_ui = ImGui::GetIO().WantCaptureMouse;
  const double base_h = s.pose.current.base_position_in_world.z();
  const bool pressed = in.mouse_down[0] && !s.drag.active && !s.drag.orbiting;
  StudioTimeline::Goal& goal = s.timeline.goal;
  if (pressed && in.shift && inside && !over_ui && !s.drag.last_down_left) {
    // Shift+click on the ground: the walk's goal; the drag that follows turns its heading.
    if (auto hit = pickOnPlane(s, l, in.mouse_x, in.mouse_y, 0.0)) {
      goal.set = goal.aiming = true;
      goal.x = hit->x(), goal.y = hit->y(), goal.yaw = 0;
    }
  } else if (goal.aiming) {
    if (!in.mouse_down[0]) goal.aiming = false;
    else if (auto hit = pickOnPlane(s, l, in.mouse_x, in.mouse_y, 0.0); hit && std::hypot(hit->x() - goal.x, hit->y() - goal.y) > 0.05)
      goal.yaw = std::atan2(hit->y() - goal.y, hit->x() - goal.x);
  } else if (pressed && inside && !over_ui && !s.timeline.shown && !s.drag.last_down_left) {
    const ImVec2 b = worldToWindow(s, s.pose.current.base_position_in_world, int(l.panel_x + l.panel_w), int(l.viewport_h + l.status_h));
    const float dx = in.mouse_x - b.x, dy = in.mouse_y - b.y;
    const float r = kBodyPickRadiusFraction * l.viewport_h;
    auto hit = pickOnPlane(s, l, in.mouse_x, in.mouse_y, base_h);
    if (dx * dx + dy * dy < r * r && hit) {
      // Ctrl+drag pulls in live physics (starting it); in physics a plain drag pulls too.
      if (in.ctrl && !physicsOn(s)) togglePhysics(s);
      if (physicsOn(s)) beginPull(s, *hit);
      else beginDrag(s, *hit);
    } else {
      s.drag.orbiting = true;
    }
  }
  if (physicsOn(s) && s.physics->pulling) {
    if (!in.mouse_down[0]) endPull(s);
    // The cursor's point in the grabbed point's depth plane (facing the camera: MuJoCo's viewer's
    // convention), so that a pull can lift as well as drag.
    else if (auto p = pickOnPlaneThrough(s, l, in.mouse_x, in.mouse_y, pullPointWorld(s), (s.ui.camera.eye() - s.ui.camera.target).normalized()))
      updatePull(s, *p);
  }
  if (s.drag.active) {
    if (in.mouse_down[0]) {
      if (auto p = pickOnPlane(s, l, in.mouse_x, in.mouse_y, s.drag.start.base_position_in_world.z())) updateDrag(s, *p);
    } else {
      endDrag(s);
    }
  }
  if (s.drag.orbiting) {
    if (in.mouse_down[0]) s.ui.camera.orbit(-(in.mouse_x - s.drag.last_mouse_x) * kOrbitRadPerPixel, (in.mouse_y - s.drag.last_mouse_y) * kOrbitRadPerPixel);
    else s.drag.orbiting = false;
  }
  if (in.mouse_down[1] && s.drag.last_down_right && inside && !over_ui)
    s.ui.camera.pan(-(in.mouse_x - s.drag.last_mouse_x) / l.viewport_h, (in.mouse_y - s.drag.last_mouse_y) / l.viewport_h);
  if (in.wheel != 0 && inside && !over_ui) s.ui.camera.zoom(std::pow(0.9, double(in.wheel)));
  s.drag.last_mouse_x = in.mouse_x, s.drag.last_mouse_y = in.mouse_y;
  s.drag.last_down_left = in.mouse_down[0];
  s.drag.last_down_right = in.mouse_down[1];
}

// The map's points as one texture (widgets::latentScatterImage), remade when the points, their
// colouring or the map's size change: a few thousand quads a frame cost the software
// rasteriser more than the rest of the panel.
ImTextureID scatterTexture(StudioLatentMap& map, const widgets::LatentMapView& view, ImVec2 size) {
  if (map.points.empty() || size.x < 16 || size.y < 16) return nullptr;
  char key[96];
  std::snprintf(key, sizeof key, "%d %d %.0f %.0f", map.revision, int(view.colour_by_stance), std::floor(size.x), std::floor(size.y));
  if (map.scatter_key != key || !map.scatter.id()) {
    const widgets::LatentScatterImage image = widgets::latentScatterImage(view, size);
    map.scatter.update(image.width, image.height, image.rgba);
    map.scatter_key = key;
  }
  return reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(map.scatter.id()));
}

void drawViewport(StudioState& s, const StudioLayout& l, render::Renderer& renderer) {
  const Snapshot& pose = s.timeline.shown && s.timeline.walk ? shownWalk(s)->ticks[std::size_t(s.timeline.tick)].state : s.pose.current;
  render::SceneOptions options;
  options.tint_unstable = false;
  render::Scene scene = render::sceneFromSnapshot(s.robot.model, pose, options);
  if (!pose.stable) {
    scene.tint = Eigen::Vector3f(0.95f, 0.12f, 0.08f);
    scene.tint_strength = 0.55f;
  }
  scene.overlays.trail = s.history.com_trail;
  if (s.timeline.shown && s.timeline.walk) scene.ground = s.timeline.ground;  // a walk planned on a slope walks on it
  if (s.timeline.goal.set) {
    scene.overlays.show_goal = true;
    scene.overlays.goal = Eigen::Vector3d(s.timeline.goal.x, s.timeline.goal.y, scene.ground.heightAt(s.timeline.goal.x, s.timeline.goal.y));
    scene.overlays.goal_heading = Eigen::Vector3d(std::cos(s.timeline.goal.yaw), std::sin(s.timeline.goal.yaw), 0.0);
  }
  if (physicsOn(s) && !(s.timeline.shown && s.timeline.walk)) {
    // The pull from the grabbed point, or the push at the base (the render's red arrow).
    scene.overlays.push_force = physicsForce(s);
    scene.overlays.push_at = s.physics->pulling ? pullPointWorld(s) : pose.base_position_in_world;
  }
  s.ui.camera.target.head<2>() = 0.9 * s.ui.camera.target.head<2>() + 0.1 * pose.base_position_in_world.head<2>();
  if (s.ui.camera_snap) s.ui.camera.target.head<2>() = pose.base_position_in_world.head<2>(), s.ui.camera_snap = false;
  renderer.draw(scene, s.ui.camera, 0, int(l.status_h), int(l.viewport_w), int(l.viewport_h));
}

// Live physics in the indicator: engine, controller, time, contacts, force; a fall in red.
void physicsReadout(const StudioState& s) {
  const StudioPhysics& p = *s.physics;
  const ClosedLoopSession& session = *p.session;
  const ContactSet& c = session.contactEstimate();
  const double real_time = p.wall_s > 0 ? p.simulated_s / p.wall_s : 1.0;
  ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "LIVE %s  %s  t = %.2f s (x%.2f real time)", p.engine == PhysicsEngineKind::Mujoco ? "MuJoCo" : "Bullet",
                     p.controller.c_str(), session.time(), real_time);
  ImGui::Text("contacts: %s %s %s %s   force on base %.0f N", c[0] ? "LF" : "--", c[1] ? "RF" : "--", c[2] ? "LH" : "--", c[3] ? "RH" : "--",
              physicsForce(s).norm());
  if (session.fell() || !p.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.3f, 0.25f, 1));
    ImGui::SetWindowFontScale(1.6f);
    ImGui::TextUnformatted("FELL");
    ImGui::SetWindowFontScale(1.0f);
    ImGui::PopStyleColor();
    ImGui::TextDisabled("%s", p.error.empty() ? "R stands it up again" : p.error.c_str());
  } else {
    ImGui::TextDisabled("Ctrl+drag the body to pull, K to push");
  }
}

void viewportOverlay(StudioState& s, const StudioLayout& l) {
  ImGui::SetNextWindowPos(ImVec2(12, 12));
  ImGui::SetNextWindowBgAlpha(0.82f);
  ImGui::Begin("##indicator", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
  const bool showing_walk = s.timeline.shown && s.timeline.walk;
  const Snapshot& pose = showing_walk ? shownWalk(s)->ticks[std::size_t(s.timeline.tick)].state : s.pose.current;
  const double p = showing_walk ? s.timeline.walk->ticks[std::size_t(s.timeline.tick)].p_stable : s.pose.p_stable;
  const bool stable_pred = p >= 0.5;
  ImGui::TextDisabled("STABILITY");
  ImGui::PushStyleColor(ImGuiCol_PlotHistogram, widgets::toVec4(widgets::stableColour(stable_pred)));
  char label[48];
  std::snprintf(label, sizeof label, "p_stable %.3f", p);
  ImGui::ProgressBar(float(p), ImVec2(220, 18), s.model ? label : "no model");
  ImGui::PopStyleColor();
  if (showing_walk && shownWalk(s) != &*s.timeline.walk)
    ImGui::Text("engine contacts: %s %s %s %s", pose.contact[0] ? "LF" : "--", pose.contact[1] ? "RF" : "--", pose.contact[2] ? "LH" : "--",
                pose.contact[3] ? "RH" : "--");
  else
    ImGui::TextColored(widgets::toVec4(widgets::stableColour(pose.stable)), "LP verdict: %s", pose.stable ? "STABLE" : "UNSTABLE");
  if (physicsOn(s) && !showing_walk) {
    physicsReadout(s);
  } else if (s.drag.active) ImGui::TextColored(ImVec4(1, 0.8f, 0.4f, 1), s.drag.clamped ? "dragging (clamped: out of reach)" : "dragging");
  else if (s.am.session)
    ImGui::TextColored(ImVec4(0.5f, 0.8f, 1, 1), "%s running  t = %.3f s", s.am.space == AmSpace::Latent ? "latent-AM" : "input-AM",
                       s.am.tick / kStudioTickHz);
  else if (s.am.done && s.am.recovered_tick >= 0)
    ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.6f, 1), "recovered in %.3f s (max %.1f rad/s)", s.am.recovered_tick / kStudioTickHz,
                       s.am.max_velocity_episode);
  else if (s.am.done)
    ImGui::TextColored(ImVec4(1, 0.55f, 0.45f, 1), "AM stopped without an LP-stable pose");
  else if (showing_walk && shownWalk(s) == &*s.timeline.walk)
    ImGui::TextDisabled("walk plan, tick %d", s.timeline.tick);
  else if (showing_walk)
    ImGui::TextDisabled("physics run, tick %d (engine contacts and forces)", s.timeline.tick);
  else
    ImGui::TextDisabled("drag the body to perturb");
  if (!s.model_message.empty()) {
    ImGui::Separator();
    ImGui::PushTextWrapPos(320);
    ImGui::TextColored(ImVec4(1, 0.5f, 0.4f, 1), "%s", s.model_message.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::End();
  if (!s.ui.toast.empty() && s.clock < s.ui.toast_until) {
    ImGui::SetNextWindowPos(ImVec2(l.viewport_w * 0.5f, l.viewport_h - 16), ImGuiCond_Always, ImVec2(0.5f, 1.0f));
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("##toast", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoInputs |
                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav);
    ImGui::TextUnformatted(s.ui.toast.c_str());
    ImGui::End();
  }
  if (physicsOn(s) && physicsForce(s).norm() > 1 && !(s.timeline.shown && s.timeline.walk)) {
    const Eigen::Vector3d at = s.physics->pulling ? pullPointWorld(s) : s.pose.current.base_position_in_world;
    const ImVec2 px = worldToWindow(s, at, int(l.panel_x + l.panel_w), int(l.viewport_h + l.status_h));
    char newtons[32];
    std::snprintf(newtons, sizeof newtons, "%.0f N", physicsForce(s).norm());
    if (std::isfinite(px.x) && std::isfinite(px.y)) {
      ImDrawList* draw = ImGui::GetForegroundDrawList();
      const ImVec2 at_px(px.x + 12, px.y - 28), size = ImGui::CalcTextSize(newtons);
      draw->AddRectFilled(ImVec2(at_px.x - 4, at_px.y - 2), ImVec2(at_px.x + size.x + 4, at_px.y + size.y + 2), IM_COL32(20, 24, 30, 210), 3.0f);
      draw->AddText(at_px, IM_COL32(255, 120, 110, 255), newtons);
    }
  }
  if (s.capture.recording) {
    ImGui::GetForegroundDrawList()->AddCircleFilled(ImVec2(l.viewport_w - 22, 22), 8, IM_COL32(230, 40, 40, 255));
    ImGui::GetForegroundDrawList()->AddText(ImVec2(l.viewport_w - 62, 14), IM_COL32(230, 40, 40, 255), "REC");
  }
}

// Every control says what it does and its shortcut.
void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

void sectionHeader(const char* text) {
  ImGui::Spacing();
  ImGui::TextColored(ImVec4(0.55f, 0.75f, 0.95f, 1), "%s", text);
  ImGui::Separator();
}

// Plan a walk here (a worker thread, a progress bar), check it in Bullet, and play either on
// the timeline with the plan's curves along it.
void walkSection(StudioState& s, float w) {
  sectionHeader(s.timeline.walk ? ("Walk: " + s.timeline.source).c_str() : "Walk (plan one in latent space)");
  const bool busy = bool(s.job);
  ImGui::BeginDisabled(busy);
  ImGui::SetNextItemWidth(std::min(150.0f, w * 0.35f));
  ImGui::SliderInt("##windows", &s.timeline.plan_windows, 1, kStudioMaxPlanWindows, s.timeline.plan_windows == 1 ? "%d window" : "%d windows");
  tooltip("Windows of the walk to plan: 400 ticks (2 s, two steps) each");
  ImGui::SameLine();
  if (ImGui::Button("Plan walk")) startWalkPlanning(s);
  tooltip("Plan a walk of that many windows in latent space, on a worker thread, then play it (W)");
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.timeline.walk);
  if (ImGui::Button("Simulate")) startWalkSimulation(s);
  tooltip("Track the shown walk in Bullet with the stance controller, then play the physics run");
  ImGui::EndDisabled();
  if (s.timeline.goal.set) {
    // Only with a goal (Shift+click on the ground), so the panel reads as before without one.
    ImGui::Text("goal %.2f m, %.2f m, %.0f deg", s.timeline.goal.x, s.timeline.goal.y, s.timeline.goal.yaw * 180 / M_PI);
    tooltip("Plan walk walks here: Shift+click the ground to move it, Shift+drag to turn it");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(std::min(110.0f, w * 0.25f));
    ImGui::SliderFloat("##slope", &s.timeline.goal.slope_deg, -15.0f, 15.0f, "slope %.0f deg");
    tooltip("The ground's pitch the walk is planned on, with a model of that slope (made once and kept in out/models; docs/experiments.md, \"One model per slope\")");
    ImGui::SameLine();
    if (ImGui::SmallButton("clear")) s.timeline.goal = {};
  }
  ImGui::EndDisabled();
  if (busy) {
    const bool planning = s.job->kind == StudioJob::Kind::PlanWalk;
    char label[96];
    if (const char* making = s.job->making.load(); planning && making)
      std::snprintf(label, sizeof label, "a model of this goal: %s", making);
    else if (planning)
      std::snprintf(label, sizeof label, "planning: window %d of %d", std::min(s.job->windows, s.job->window.load() + 1),
                    s.job->windows);
    else
      std::snprintf(label, sizeof label, "tracking in Bullet ...");
    ImGui::ProgressBar(planning ? float(studioJobProgress(s)) : float(std::fmod(0.5 * s.clock, 1.0)), ImVec2(w - 70, 0), label);
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) s.job->cancel = true;
    tooltip(planning ? "Stop planning (the shown walk stays)" : "Stop the Bullet run (the shown walk stays)");
  }
  if (!s.timeline.walk) return;
  if (ImGui::Checkbox("show", &s.timeline.shown)) s.ui.camera_snap = true;
  tooltip("Show the walk in the viewport instead of the robot you drag (T plays it)");
  ImGui::SameLine();
  if (s.timeline.physics) {
    if (ImGui::Checkbox("physics", &s.timeline.show_physics)) s.timeline.shown = true;
    tooltip("Play the walk as the physics engine ran it: the robot where it went, its contacts and forces");
    ImGui::SameLine();
  }
  const auto& tick = s.timeline.walk->ticks[std::size_t(s.timeline.tick)];
  const widgets::TimelineEvents te =
      widgets::timeline("walk", s.timeline.tick, int(s.timeline.walk->ticks.size()), tick.time - s.timeline.walk->ticks.front().time, s.timeline.playing);
  int scrub = te.scrubbed_to;
  widgets::TimelineCurves curves;
  curves.p_stable = &s.timeline.curve_p_stable;
  for (int b = 0; b < kStanceOutputs; ++b)
    if (!s.timeline.curve_stance[std::size_t(b)].empty()) curves.stance_bits[std::size_t(b)] = &s.timeline.curve_stance[std::size_t(b)];
  curves.tick = s.timeline.tick;
  curves.ticks = int(s.timeline.walk->ticks.size());
  curves.ticks_per_window = s.timeline.ticks_per_window;
  const int curve_scrub = widgets::timelineCurves("curves", curves, ImVec2(w, 58));
  if (curve_scrub >= 0) scrub = curve_scrub;
  if (te.toggle_play) {
    s.timeline.shown = true;
    s.timeline.playing = !s.timeline.playing;
    if (s.timeline.tick + 1 >= int(s.timeline.walk->ticks.size())) s.timeline.tick = 0;
    s.timeline.clock = s.timeline.walk->ticks[std::size_t(s.timeline.tick)].time - s.timeline.walk->ticks.front().time;
  }
  if (scrub >= 0) {
    s.timeline.shown = true;
    s.timeline.playing = false;
    s.timeline.tick = scrub;
    s.timeline.clock = s.timeline.walk->ticks[std::size_t(s.timeline.tick)].time - s.timeline.walk->ticks.front().time;
  }
  // The plan's loss per term (metrics.json loss_terms) for the window of the shown tick.
  if (!s.timeline.loss_terms.empty() && ImGui::TreeNode("walk loss terms")) {
    const std::size_t window = std::size_t(s.timeline.tick / std::max(1, s.timeline.ticks_per_window));
    for (const auto& term : s.timeline.loss_terms)
      if (window < term.per_window.size()) ImGui::Text("%-13s %10.1f", term.name.c_str(), term.per_window[window]);
    ImGui::TextDisabled("window %zu", window + 1);
    ImGui::TreePop();
  }
}

// Live physics: on / off and the engine, the controller, the pull's cap and the push button.
void physicsSection(StudioState& s, float w) {
  sectionHeader(physicsOn(s) ? "Live physics (Ctrl+drag the body pulls it)" : "Live physics (L)");
  const bool on = physicsOn(s);
  const PhysicsEngineKind engine = on ? s.physics->engine : (s.options.physics == "mujoco" ? PhysicsEngineKind::Mujoco : PhysicsEngineKind::Bullet);
  if (ImGui::Button(on ? "Stop physics" : "Start physics")) togglePhysics(s);
  tooltip("Run the robot in the engine in real time under the controller below (L)");
  ImGui::SameLine();
  if (ImGui::RadioButton("Bullet", engine == PhysicsEngineKind::Bullet)) startPhysics(s, PhysicsEngineKind::Bullet);
  tooltip("Bullet multibody (restarts standing)");
  ImGui::SameLine();
  if (ImGui::RadioButton("MuJoCo", engine == PhysicsEngineKind::Mujoco)) startPhysics(s, PhysicsEngineKind::Mujoco);
  tooltip("MuJoCo (restarts standing)");
  if (!on) return;
  StudioPhysics& p = *s.physics;
  std::vector<std::string> names;
  for (const FeedbackControllerEntry& e : feedbackControllers()) names.push_back(e.name);
  names.push_back("off");
  ImGui::SetNextItemWidth(w * 0.45f);
  if (ImGui::BeginCombo("##controller", p.controller.c_str())) {
    for (const std::string& name : names) {
      if (ImGui::Selectable(name.c_str(), p.controller == name)) setPhysicsController(s, name);
      const FeedbackControllerEntry* e = findFeedbackController(name);
      tooltip(e ? e->description.c_str() : "no controller: the joints go limp");
    }
    ImGui::EndCombo();
  }
  tooltip("The feedback controller on the observed state (the push experiment's)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w * 0.5f);
  ImGui::SliderFloat("##pull", &p.max_pull_n, 50, 2000, "pull at most %.0f N");
  tooltip("The cap of the mouse's spring force");
  ImGui::SetNextItemWidth(w * 0.32f);
  ImGui::SliderFloat("##impulse", &p.push_impulse_mps, 0.1f, 4.0f, "%.2f m/s");
  tooltip("The push: force x 0.1 s / robot mass (the push experiment's impulse)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(w * 0.32f);
  ImGui::SliderFloat("##direction", &p.push_direction_deg, 0, 359, "%.0f deg");
  tooltip("The push's direction in the ground plane: 0 the robot's front at start, 90 its left");
  ImGui::SameLine();
  if (ImGui::Button("Push")) pushPhysics(s);
  tooltip("Push the base now for 0.1 s (K)");
}

void livePlots(StudioState& s, const StudioLayout& l, float w);

void rightPanel(StudioState& s, const StudioLayout& l) {
  ImGui::SetNextWindowPos(ImVec2(l.panel_x, 0));
  ImGui::SetNextWindowSize(ImVec2(l.panel_w, l.viewport_h));
  // Scrolls (wheel or scrollbar) when the window is too short for every section (1024 x 600).
  ImGui::Begin("##panel", nullptr, ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                       ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                                       ImGuiWindowFlags_NoBringToFrontOnFocus);
  const float w = ImGui::GetContentRegionAvail().x;
  ImGui::Text("LatentWalk Studio");
  const std::string badge = s.robot.config.display_name + "  |  200 Hz AM";
  ImGui::SameLine(w - ImGui::CalcTextSize(badge.c_str()).x - 8);
  ImGui::TextDisabled("%s", badge.c_str());
  sectionHeader(s.latent.notice.empty() ? "Latent space (kernel PCA of test poses)" : "Latent space (kernel PCA of poses sampled now)");
  widgets::LatentMapView view;
  view.points = &s.latent.points;
  view.colour_by_stance = s.latent.colour_by_stance;
  view.has_current = s.history.has_z && !s.latent.points.empty();
  view.current = s.history.z_now;
  view.trail = &s.history.z_trail;
  view.message = s.latent.message;
  const float map_h = std::clamp(l.viewport_h * 0.30f, 120.0f, 300.0f);
  view.scatter_texture = scatterTexture(s.latent, view, ImVec2(w, map_h));
  const widgets::LatentMapEvents map_events = widgets::latentMap("map", view, ImVec2(w, map_h));
  if (map_events.picked >= 0) loadMapPoint(s, map_events.picked);
  if (ImGui::RadioButton("by stance", s.latent.colour_by_stance)) s.latent.colour_by_stance = true;
  tooltip("Colour the map's poses by their stance (C toggles)");
  ImGui::SameLine();
  if (ImGui::RadioButton("stable / unstable", !s.latent.colour_by_stance)) s.latent.colour_by_stance = false;
  tooltip("Colour the map's poses by the LP's label: green stable, red unstable (C toggles)");
  ImGui::SameLine(w - 86);
  ImGui::TextDisabled("%zu poses", s.latent.points.size());

  sectionHeader("Activation maximisation");
  int space = s.am.space == AmSpace::Latent ? 0 : 1;
  ImGui::RadioButton("latent-AM", &space, 0);
  tooltip("Recover by gradient steps on the latent code z (the paper's method; I toggles)");
  ImGui::SameLine();
  ImGui::RadioButton("input-AM", &space, 1);
  tooltip("Recover by gradient steps on the input x itself (the paper's baseline; I toggles)");
  s.am.space = space == 0 ? AmSpace::Latent : AmSpace::Input;
  // The buttons right-aligned beside the mode, or on their own line where the panel is narrow.
  constexpr float kAmButtonsWidth = 196;
  if (ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x + 8 < w - kAmButtonsWidth) ImGui::SameLine(w - kAmButtonsWidth);
  if (ImGui::Button("Recover", ImVec2(64, 0))) startAm(s);
  tooltip("Run AM from the current pose at 200 Hz (Space)");
  ImGui::SameLine();
  if (ImGui::Button("Reset", ImVec2(56, 0))) resetToNominal(s);
  tooltip("Back to the nominal stance (R)");
  ImGui::SameLine();
  ImGui::PushStyleColor(ImGuiCol_Button, s.capture.recording ? ImVec4(0.75f, 0.18f, 0.16f, 1) : ImGui::GetStyle().Colors[ImGuiCol_Button]);
  if (ImGui::Button(s.capture.recording ? "Stop" : "Record", ImVec2(58, 0))) s.capture.recording = !s.capture.recording;
  ImGui::PopStyleColor();
  tooltip("Start / stop recording the window to an MP4 (F9)");

  sectionHeader("Stance goal (adds a stance term to the AM loss)");
  widgets::StancePickerView sv;
  sv.goal = s.am.goal_stance;
  sv.predicted = s.pose.predicted_stance;
  // One row of eight below 900 px of height, so that the walk and the live plots fit too.
  const int columns = l.viewport_h < kTwoRowStancePickerMinHeight ? 8 : 4;
  const int picked = widgets::stancePicker("stances", sv, (w - 6.0f * float(columns - 1)) / float(columns), columns);
  if (picked >= 0) setGoalStance(s, picked);

  physicsSection(s, w);
  // The walk section above the live plots: at 720 px they shrink, it stays in view.
  walkSection(s, w);
  livePlots(s, l, w);
  ImGui::End();
}

// p_stable, the joints' fastest speed, and the loss terms (the force on the base in live physics).
void livePlots(StudioState& s, const StudioLayout& l, float w) {
  sectionHeader("Live plots (robot time, last 3 s)");
  const float plot_h = std::clamp((l.viewport_h - ImGui::GetCursorPosY() - 16) / 3.0f - 5, 40.0f, 110.0f);
  widgets::PlotView pp;
  pp.title = "p_stable";
  pp.series = {{"", &s.history.p_stable, IM_COL32(90, 200, 140, 255)}};
  pp.limit = 0.5f;
  pp.limit_label = "0.5";
  pp.capacity = kPlotCapacity;
  widgets::linePlot("p", pp, ImVec2(w, plot_h));
  widgets::PlotView pv;
  pv.title = "max joint velocity (rad/s)";
  pv.series = {{"", &s.history.velocity, IM_COL32(120, 170, 250, 255)}};
  pv.y_max = 1;
  pv.auto_max = true;
  pv.limit = float(s.robot.config.velocity_limit_paper);
  pv.limit_label = "limit " + std::to_string(int(std::lround(s.robot.config.velocity_limit_paper))) + " rad/s";
  pv.capacity = kPlotCapacity;
  widgets::linePlot("v", pv, ImVec2(w, plot_h));
  widgets::PlotView pl;
  pl.title = physicsOn(s) ? "force on the base (N)" : "loss terms";
  if (physicsOn(s)) pl.series = {{"", &s.history.force, IM_COL32(235, 80, 70, 255)}};
  else
    pl.series = {{"stability", &s.history.loss_stability, IM_COL32(240, 170, 80, 255)},
                 {"stance", &s.history.loss_stance, IM_COL32(200, 120, 230, 255)}};
  pl.y_max = physicsOn(s) ? 100.0f : 0.5f;
  pl.auto_max = true;
  pl.capacity = kPlotCapacity;
  widgets::linePlot("l", pl, ImVec2(w, plot_h));
}

}  // namespace

StudioLayout studioLayout(int width, int height) {
  StudioLayout l;
  l.status_h = kStatusBarHeight;
  l.panel_w = std::min(float(width) * 0.6f, std::max(kPanelMinWidth, float(width) * kPanelWidthFraction));
  l.panel_x = float(width) - l.panel_w;
  l.viewport_w = l.panel_x;
  l.viewport_h = std::max(1.0f, float(height) - l.status_h);
  return l;
}

ImVec2 worldToWindow(const StudioState& s, const Eigen::Vector3d& p, int width, int height) {
  const StudioLayout l = studioLayout(width, height);
  const Eigen::Vector4d c = viewProjection(s, l) * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  if (c.w() <= 0) return ImVec2(-1, -1);
  return ImVec2(float((c.x() / c.w() + 1) * 0.5 * l.viewport_w), float((1 - c.y() / c.w()) * 0.5 * l.viewport_h));
}

std::string studioStateJson(const StudioState& s, int frame, int width, int height) {
  ImVec2 base = worldToWindow(s, s.pose.current.base_position_in_world, width, height);
  if (!std::isfinite(base.x) || !std::isfinite(base.y)) base = ImVec2(-1, -1);  // behind the camera: not on screen
  auto flag = [](bool b) { return b ? "true" : "false"; };
  const bool physics = physicsOn(s);
  char line[1400];
  std::snprintf(line, sizeof line,
                "{\"frame\":%d,\"t\":%.4f,\"width\":%d,\"height\":%d,\"show_help\":%s,\"dragging\":%s,\"am_running\":%s,"
                "\"am_space\":\"%s\",\"am_starts\":%d,\"resets\":%d,\"p_stable\":%.6f,\"lp_stable\":%s,\"predicted_stance\":%d,"
                "\"stance_goal\":%d,\"colour_by_stance\":%s,\"walk_shown\":%s,\"walk_playing\":%s,\"walk_tick\":%d,"
                "\"recording\":%s,\"screenshots\":%d,\"camera_distance\":%.4f,\"fps\":%.2f,\"base_px\":[%.1f,%.1f],"
                "\"planning\":%s,\"job_progress\":%.3f,\"walks_planned\":%d,\"simulations\":%d,\"walk_ticks\":%d,"
                "\"show_physics\":%s,\"physics\":%s,\"controller\":\"%s\",\"push_force_n\":%.1f,\"fell\":%s,"
                "\"pulling\":%s,\"pushes\":%d,\"physics_time\":%.3f,\"real_time_factor\":%.3f,\"physics_ms\":%.2f,"
                "\"walk_goal\":%s,\"goal_m\":[%.3f,%.3f],\"goal_yaw\":%.3f,\"render_scale\":%.2f}",
                frame, s.clock, width, height, flag(s.ui.show_help), flag(s.drag.active), flag(bool(s.am.session)),
                s.am.space == AmSpace::Latent ? "latent" : "input", s.am.starts, s.am.resets, s.pose.p_stable, flag(s.pose.current.stable),
                s.pose.predicted_stance, s.am.goal_stance, flag(s.latent.colour_by_stance), flag(s.timeline.shown), flag(s.timeline.playing), s.timeline.tick,
                flag(s.capture.recording), s.capture.screenshots_taken, s.ui.camera.distance, s.ui.fps, base.x, base.y,
                flag(s.job && s.job->kind == StudioJob::Kind::PlanWalk), studioJobProgress(s), s.timeline.walks_planned, s.timeline.simulations_run,
                s.timeline.walk ? int(s.timeline.walk->ticks.size()) : 0, flag(s.timeline.show_physics && shownWalk(s) != (s.timeline.walk ? &*s.timeline.walk : nullptr)),
                physics ? (s.physics->engine == PhysicsEngineKind::Mujoco ? "\"mujoco\"" : "\"bullet\"") : "false",
                physics ? s.physics->controller.c_str() : "", physicsForce(s).norm(), flag(physics && s.physics->session->fell()),
                flag(physics && s.physics->pulling), physics ? s.physics->pushes : 0, physics ? s.physics->session->time() : 0.0,
                physics && s.physics->wall_s > 0 ? s.physics->simulated_s / s.physics->wall_s : 0.0, physics ? s.physics->last_frame_ms : 0.0,
                flag(s.timeline.goal.set), s.timeline.goal.x, s.timeline.goal.y, s.timeline.goal.yaw, s.ui.render_scale);
  return line;
}

void studioFrame(StudioState& s, const StudioInput& input, int width, int height, render::Renderer& renderer) {
  const StudioLayout l = studioLayout(width, height);
  handleKeys(s, input);
  handleViewportMouse(s, input, l);
  advanceStudio(s, input.dt);
  drawViewport(s, l, renderer);
  viewportOverlay(s, l);
  rightPanel(s, l);
  widgets::StatusBarView sb;
  char left[256];
  if (physicsOn(s))
    std::snprintf(left, sizeof left, "Live physics in %s under %s: %.1f s simulated%s", s.physics->engine == PhysicsEngineKind::Mujoco ? "MuJoCo" : "Bullet",
                  s.physics->controller.c_str(), s.physics->session->time(), s.physics->session->fell() ? ", fallen (R stands it up)" : "");
  else if (s.drag.active)
    std::snprintf(left, sizeof left, "Dragging: base offset %.0f mm", 1000 * (s.pose.current.base_position_in_world - s.drag.start.base_position_in_world).head<2>().norm());
  else if (s.am.session)
    std::snprintf(left, sizeof left, "%s: tick %d, p_stable %.3f", s.am.space == AmSpace::Latent ? "Latent-AM" : "Input-AM", s.am.tick, s.pose.p_stable);
  else if (s.am.done)
    std::snprintf(left, sizeof left, "Last AM: p_stable %.3f -> %.3f, LP %s -> %s, %s", s.am.p_before, s.am.p_after,
                  s.am.lp_before ? "stable" : "unstable", s.am.lp_after ? "stable" : "unstable",
                  s.am.recovered_tick >= 0 ? ("stable after " + std::to_string(s.am.recovered_tick * 5) + " ms").c_str() : "not recovered");
  else if (!s.latent.notice.empty())
    std::snprintf(left, sizeof left, "%s", s.latent.notice.c_str());
  else
    std::snprintf(left, sizeof left, "Ready. Drag the robot's body to perturb it.");
  sb.left = left;
  char right[160], scale[32] = "";
  if (s.ui.render_scale < 1) std::snprintf(scale, sizeof scale, " at %.0f %%", 100 * s.ui.render_scale);
  std::snprintf(right, sizeof right, "%s  |  %s%s  |  %.1f fps", s.am.space == AmSpace::Latent ? "latent-AM" : "input-AM",
                s.ui.geometry_notice.empty() ? "meshes" : "primitives", scale, s.ui.fps);
  sb.right = right;
  if (!s.latent.message.empty() && s.model) sb.warning = "no latent map";
  if (!s.model_message.empty()) sb.warning = "no model";
  if (widgets::statusBar(sb, ImVec2(0, l.viewport_h), ImVec2(float(width), l.status_h))) s.ui.show_help = !s.ui.show_help;
  if (s.ui.show_help) s.ui.show_help = widgets::helpOverlay(shortcuts(), ImVec2(float(width), float(height)));
}

}  // namespace lw::app
