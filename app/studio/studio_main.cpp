// latentwalk-studio: the studio in a GLFW window (libGL), with Dear ImGui's GLFW platform
// backend from libimgui.a and our compiled OpenGL3 renderer backend. `--frames N` closes it
// after N frames and prints the frame rate (used by the Xvfb test and the fps figure).
#include <imgui.h>

#include "asset_paths.h"
#include "gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <vector>
#include <cstdio>

#include "process_setup.h"
#include "resolution_governor.h"
#include "studio_capture.h"
#include "studio_frame.h"
#include "studio_options.h"
#include "studio_session.h"
#include "widget_style.h"

namespace {

constexpr double kAutoPerturbPauseS = 0.0;  // after AM has recovered, before the next drag
constexpr double kRecordFps = 30.0;

struct KeyBinding {
  int glfw_key;
  int studio_key;
};
constexpr KeyBinding kKeys[] = {{GLFW_KEY_H, lw::app::kKeyHelp},       {GLFW_KEY_F1, lw::app::kKeyHelp},
                                {GLFW_KEY_F12, lw::app::kKeyScreenshot}, {GLFW_KEY_P, lw::app::kKeyScreenshot},
                                {GLFW_KEY_F9, lw::app::kKeyRecord},      {GLFW_KEY_R, lw::app::kKeyReset},
                                {GLFW_KEY_I, lw::app::kKeyAmSpace},      {GLFW_KEY_C, lw::app::kKeyColouring},
                                {GLFW_KEY_T, lw::app::kKeyPlay},         {GLFW_KEY_ESCAPE, lw::app::kKeyQuit},
                                {GLFW_KEY_SPACE, lw::app::kKeyRecover},  {GLFW_KEY_W, lw::app::kKeyPlanWalk},
                                {GLFW_KEY_L, lw::app::kKeyPhysics},      {GLFW_KEY_K, lw::app::kKeyPush}};

// Key presses as GLFW reports them, between two frames: a tap shorter than a frame is not lost
// (polling glfwGetKey once a frame missed quick taps). Installed before Dear ImGui's callbacks,
// which chain to it.
std::vector<int> g_pressed_keys;
void onKey(GLFWwindow*, int key, int, int action, int) {
  if (action == GLFW_PRESS) g_pressed_keys.push_back(key);
}

// GLFW started and an OpenGL 3.3 core window made current, without vsync.
GLFWwindow* openWindow(const lw::app::StudioOptions& o) {
  glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "latentwalk-studio: GLFW error %d: %s\n", code, text); });
  if (!glfwInit()) throw std::runtime_error("GLFW could not start (is $DISPLAY set? try `latentwalk studio --headless`)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "LatentWalk Studio", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    throw std::runtime_error("no OpenGL 3.3 core window could be created");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);
  return window;
}

int runWindow(lw::app::StudioOptions o) {
  using namespace lw::app;
  GLFWwindow* window = openWindow(o);
  StudioState s;
  s.options = o;
  loadStudio(s);
  const lw::render::RobotGeometry geometry =
      o.primitives ? lw::render::primitiveGeometry(s.robot.model) : lw::render::loadRobotGeometry(s.robot.model);
  if (geometry.fallback || !geometry.notice.empty()) s.ui.geometry_notice = geometry.notice.empty() ? "primitives" : geometry.notice;
  lw::render::Renderer renderer(geometry, lw::render::primitiveGeometry(s.robot.model), lw::app::shaderDirectory());
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  lw::widgets::applyStudioStyle();
  glfwSetKeyCallback(window, onKey);
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  const std::string out = o.out.empty() ? "out/studio" : o.out;
  auto last = std::chrono::steady_clock::now();
  const auto start = last;
  auto fps_window_start = last;
  int frames = 0, fps_window_frames = 0, perturbs = 0, am_frames = 0;
  std::ofstream state_log;
  if (!o.state_log.empty()) {
    state_log.open(o.state_log, std::ios::trunc);
    if (!state_log) throw std::runtime_error("cannot write the state log '" + o.state_log + "'");
  }
  double next_perturb = 0.5;
  // The 3D view's resolution: fixed by --render-scale, or held at --target-fps by the governor.
  lw::render::ResolutionGovernorOptions governor_options;
  governor_options.target_fps = o.target_fps;
  lw::render::ResolutionGovernor governor(governor_options);
  if (o.render_scale > 0) renderer.setResolutionScale(o.render_scale);
  while (!glfwWindowShouldClose(window) && !s.ui.quit && (o.frames == 0 || frames < o.frames)) {
    glfwPollEvents();
    const auto now = std::chrono::steady_clock::now();
    StudioInput input;
    input.dt = std::chrono::duration<double>(now - last).count();
    last = now;
    double mx, my;
    glfwGetCursorPos(window, &mx, &my);
    input.mouse_x = float(mx), input.mouse_y = float(my);
    for (int b = 0; b < 3; ++b) input.mouse_down[b] = glfwGetMouseButton(window, b) == GLFW_PRESS;
    input.ctrl = glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(window, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
    input.shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    input.wheel = ImGui::GetIO().MouseWheel;
    if (!ImGui::GetIO().WantTextInput)
      for (int pressed : g_pressed_keys)
        for (const KeyBinding& binding : kKeys)
          if (binding.glfw_key == pressed) input.keys_pressed.push_back(binding.studio_key);
    g_pressed_keys.clear();
    if (o.auto_perturb && !s.drag.active) {
      if (s.am.session) next_perturb = s.clock + kAutoPerturbPauseS;
      else if (s.clock >= next_perturb) {
        autoPerturb(s, std::uint64_t(++perturbs));
        next_perturb = s.clock + kAutoPerturbPauseS;
      }
    }
    am_frames += s.am.session != nullptr;
    int fb_w, fb_h;
    glfwGetFramebufferSize(window, &fb_w, &fb_h);
    studioFrame(s, input, fb_w, fb_h, renderer);
    ImGui::Render();
    glViewport(0, 0, fb_w, fb_h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    serviceCapture(s, fb_w, fb_h, out, kRecordFps);
    glfwSwapBuffers(window);
    ++frames, ++fps_window_frames;
    if (o.render_scale == 0 && o.target_fps > 0) renderer.setResolutionScale(governor.frame(input.dt));
    s.ui.render_scale = renderer.resolutionScale();
    if (state_log.is_open()) state_log << studioStateJson(s, frames, fb_w, fb_h) << std::endl;  // flushed: a test reads it live
    const double window_s = std::chrono::duration<double>(now - fps_window_start).count();
    if (window_s >= 1.0) {
      s.ui.fps = fps_window_frames / window_s;
      fps_window_frames = 0;
      fps_window_start = now;
    }
  }
  stopRecording(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("latentwalk-studio: %d frames in %.2f s: %.1f fps (%s, %s; AM running in %.0f %% of frames, %d drags)\n", frames, seconds,
              frames / seconds, geometry.fallback || o.primitives ? "primitives" : "meshes", o.auto_perturb ? "auto-perturb" : "interactive",
              frames ? 100.0 * am_frames / frames : 0.0, perturbs);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  lw::app::keepFreedMemoryForReuse();
  lw::app::sendMujocoWarningsToStderr();
  CLI::App app{"LatentWalk Studio: explore the latent space, drag-perturb the robot (--robot NAME), watch latent-AM live", "latentwalk-studio"};
  lw::app::StudioOptions o;
  lw::app::addStudioFlags(app, o);
  try {
    app.parse(argc, argv);
    return runWindow(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "latentwalk-studio: error: %s\n", e.what());
    return 1;
  }
}
