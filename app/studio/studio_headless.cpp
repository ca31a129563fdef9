#include "studio_headless.h"

#include <imgui.h>

#include <backends/imgui_impl_opengl3.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <variant>

#include "asset_paths.h"
#include "gl.h"
#include "offscreen_context.h"
#include "robot_geometry.h"
#include "studio_capture.h"
#include "studio_frame.h"
#include "studio_script.h"
#include "studio_session.h"
#include "image_compare.h"
#include "widget_style.h"

namespace lw::app {
namespace {
constexpr int kMemorySampleFrames = 100;

// This process's resident set size in MB (Linux /proc; 0 where it cannot be read).
double residentMegabytes() {
  std::ifstream statm("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return 0;
  return double(pages_resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}
}  // namespace

namespace {

constexpr double kHeadlessFps = 30.0;  // simulated wall clock: one frame is 1/30 s

int studioKey(ScriptKey key) {
  switch (key) {
    case ScriptKey::Help: return kKeyHelp;
    case ScriptKey::Screenshot: return kKeyScreenshot;
    case ScriptKey::Record: return kKeyRecord;
    case ScriptKey::Reset: return kKeyReset;
    case ScriptKey::AmSpace: return kKeyAmSpace;
    case ScriptKey::Colouring: return kKeyColouring;
    case ScriptKey::Play: return kKeyPlay;
    case ScriptKey::Quit: return kKeyQuit;
    case ScriptKey::Recover: return kKeyRecover;
    case ScriptKey::PlanWalk: return kKeyPlanWalk;
    case ScriptKey::Physics: return kKeyPhysics;
    case ScriptKey::Push: return kKeyPush;
  }
  return 0;
}

class HeadlessStudio {
 public:
  explicit HeadlessStudio(StudioOptions o) : context_(o.width, o.height) {
    state_.options = std::move(o);
    loadStudio(state_);
    if (!state_.options.state_log.empty()) {
      state_log_.open(state_.options.state_log, std::ios::trunc);
      if (!state_log_) throw std::runtime_error("cannot write the state log '" + state_.options.state_log + "'");
    }
    const render::RobotGeometry geometry =
        state_.options.primitives ? render::primitiveGeometry(state_.robot.model) : render::loadRobotGeometry(state_.robot.model);
    if (geometry.fallback || !geometry.notice.empty()) state_.ui.geometry_notice = geometry.notice.empty() ? "primitives" : geometry.notice;
    renderer_ = std::make_unique<render::Renderer>(geometry, render::primitiveGeometry(state_.robot.model), app::shaderDirectory());
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    widgets::applyStudioStyle();
    if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw std::runtime_error("the ImGui OpenGL3 backend did not start");
  }
  ~HeadlessStudio() {
    stopRecording(state_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext();
  }

  void frame() {
    const int w = state_.options.width, h = state_.options.height;
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(float(w), float(h));
    io.DeltaTime = float(1.0 / kHeadlessFps);
    io.MousePos = ImVec2(input_.mouse_x, input_.mouse_y);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = input_.mouse_down[b];
    io.MouseWheel = input_.wheel;
    input_.dt = 1.0 / kHeadlessFps;
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    state_.ui.fps = kHeadlessFps;
    studioFrame(state_, input_, w, h, *renderer_);
    ImGui::Render();
    glViewport(0, 0, w, h);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glFinish();
    serviceCapture(state_, w, h, out_dir_, kHeadlessFps);
    // Whatever the user did, the robot's state stays finite (the monkey test relies on it).
    const Snapshot& c = state_.pose.current;
    if (!c.q.allFinite() || !c.base_position_in_world.allFinite() || !c.com_in_base.allFinite() || !std::isfinite(state_.pose.p_stable))
      throw std::runtime_error("internal error: NaN or infinity in the studio state at frame " + std::to_string(frames_));
    input_.keys_pressed.clear();
    input_.wheel = 0;
    ++frames_;
    if (state_log_.is_open()) state_log_ << studioStateJson(state_, frames_, w, h) << '\n';
    if (frames_ % kMemorySampleFrames == 0) rss_samples_mb_.push_back(residentMegabytes());
  }

  // Resident memory sampled every kMemorySampleFrames frames, MB.
  const std::vector<double>& rssSamplesMb() const { return rss_samples_mb_; }

  // Returns the number of screenshots that differ from their references plus the number of
  // failed expectations (each printed with its line).
  int run(const std::vector<ScriptEvent>& events, const std::string& out_dir, const std::string& origin) {
    out_dir_ = out_dir;
    origin_ = origin;
    std::filesystem::create_directories(out_dir);
    failures_ = 0;
    for (const ScriptEvent& event : events) {
      if (state_.options.frames > 0 && frames_ >= state_.options.frames) break;
      line_ = event.line;
      std::visit([this](const auto& action) { play(action); }, event.action);
    }
    return failures_;
  }

 private:
  // One overload per script command (studio_script.h), each drawing the frames it takes.
  void play(const script::Wait& a) {
    for (int i = 0; i < a.frames; ++i) frame();
  }
  void play(const script::Move& a) {
    input_.mouse_x = float(a.x_px), input_.mouse_y = float(a.y_px);
    frame();
  }
  void play(const script::Button& a) {
    input_.mouse_down[a.button] = a.down;
    frame();
  }
  void play(const script::Click& a) {
    input_.mouse_x = float(a.x_px), input_.mouse_y = float(a.y_px);
    frame();
    input_.mouse_down[0] = true;
    frame();
    input_.mouse_down[0] = false;
    frame();
  }
  void play(const script::Shift& a) {
    input_.shift = a.down;
    frame();
  }
  void play(const script::Wheel& a) {
    input_.wheel = float(a.steps);
    frame();
  }
  void play(const script::Drag& a) { drag(float(a.x0_px), float(a.y0_px), float(a.x1_px), float(a.y1_px), a.frames); }
  void play(const script::DragBody& a) {
    const Eigen::Vector3d b = state_.pose.current.base_position_in_world;
    const ImVec2 p0 = worldToWindow(state_, b, state_.options.width, state_.options.height);
    const ImVec2 p1 = worldToWindow(state_, b + Eigen::Vector3d(a.dx_m, a.dy_m, 0), state_.options.width, state_.options.height);
    drag(p0.x, p0.y, p1.x, p1.y, a.frames);
  }
  void play(const script::Key& a) {
    input_.keys_pressed.push_back(studioKey(a.key));
    frame();
  }
  void play(const script::Controller& a) {
    setPhysicsController(state_, a.name);
    if (!state_.physics || state_.physics->controller != a.name) {
      std::fprintf(stderr, "latentwalk: %s:%zu: controller %s failed: %s\n", origin_.c_str(), line_, a.name.c_str(),
                   state_.physics ? state_.ui.toast.c_str() : "live physics is off");
      ++failures_;
    }
    frame();
  }
  void play(const script::Push& a) {
    if (state_.physics) state_.physics->push_impulse_mps = float(a.impulse_mps), state_.physics->push_direction_deg = float(a.direction_deg);
    pushPhysics(state_);
    frame();
  }
  void play(const script::WaitAm& a) {
    for (int i = 0; i < a.max_frames && state_.am.session; ++i) frame();
  }
  // Frames while the worker plans or simulates (a real window would keep drawing), then the
  // rest of the job waited for: a script's next line sees its result however slow the build.
  void play(const script::WaitPlan& a) {
    for (int i = 0; i < a.max_frames && state_.job; ++i) frame();
    if (state_.job) {
      pollStudioJob(state_, true);
      frame();
    }
  }
  void play(const script::Record& a) {
    state_.capture.recording = a.start;
    if (!a.start) {
      frame();
      stopRecording(state_);
    }
  }
  void play(const script::Pose& a) {
    const int i = stablePoseOfStance(state_, a.stance, a.nth);
    if (i >= 0) resetToPose(state_, state_.latent.snapshots[std::size_t(i)]);
    frame();
  }
  void play(const script::Screenshot& a) { failures_ += screenshot(a.file_name) ? 0 : 1; }
  void play(const script::Expect& a) {
    using What = script::Expect::What;
    const StudioState& s = state_;
    char observed[160];
    std::snprintf(observed, sizeof observed, "LP %s, p_stable %.4f, AM %s, predicted stance %d", s.pose.current.stable ? "stable" : "unstable",
                  s.pose.p_stable, s.am.session ? "running" : "idle", s.pose.predicted_stance);
    bool ok = false;
    std::string wanted;
    switch (a.what) {
      case What::Stable: ok = s.pose.current.stable, wanted = "stable"; break;
      case What::Unstable: ok = !s.pose.current.stable, wanted = "unstable"; break;
      case What::AmRunning: ok = bool(s.am.session), wanted = "am-running"; break;
      case What::AmIdle: ok = !s.am.session, wanted = "am-idle"; break;
      case What::Stance: ok = s.pose.predicted_stance == int(a.value), wanted = "stance " + std::to_string(int(a.value)); break;
      case What::PStableAbove: ok = s.pose.p_stable > a.value, wanted = "p-stable-above " + std::to_string(a.value); break;
      case What::PStableBelow: ok = s.pose.p_stable < a.value, wanted = "p-stable-below " + std::to_string(a.value); break;
      case What::PhysicsShown:
        ok = s.timeline.walk && shownWalk(s) != &*s.timeline.walk, wanted = "physics-shown";
        std::snprintf(observed, sizeof observed, "the timeline plays %s", s.timeline.walk ? (shownWalk(s) == &*s.timeline.walk ? "the plan" : "a physics run") : "nothing");
        break;
      case What::MapPoints:
        ok = int(s.latent.points.size()) == int(a.value), wanted = "map-points " + std::to_string(int(a.value));
        std::snprintf(observed, sizeof observed, "the map has %zu points", s.latent.points.size());
        break;
      case What::MapSampled:
        ok = !s.latent.notice.empty() && !s.latent.points.empty(), wanted = "map-sampled";
        std::snprintf(observed, sizeof observed, "%s", s.latent.notice.empty() ? "the map's poses come from the dataset" : "the map is empty");
        break;
      case What::Fell:
      case What::Standing: {
        const bool fell = state_.physics && (state_.physics->session->fell() || !state_.physics->error.empty());
        ok = state_.physics && (a.what == What::Fell ? fell : !fell), wanted = a.what == What::Fell ? "fell" : "standing";
        std::snprintf(observed, sizeof observed, "%s", !state_.physics ? "live physics is off" : fell ? "the robot fell" : "the robot stands");
        break;
      }
      case What::WalkTicks:
        ok = s.timeline.walk && int(s.timeline.walk->ticks.size()) == int(a.value), wanted = "walk-ticks " + std::to_string(int(a.value));
        std::snprintf(observed, sizeof observed, "the walk has %d ticks", s.timeline.walk ? int(s.timeline.walk->ticks.size()) : 0);
        break;
    }
    if (ok) return;
    std::fprintf(stderr, "latentwalk: %s:%zu: expect %s failed: %s\n", origin_.c_str(), line_, wanted.c_str(), observed);
    ++failures_;
  }

  // Press at (x0, y0) and move to (x1, y1) in `frames` frames; the button stays down: `up` releases it.
  void drag(float x0, float y0, float x1, float y1, int frames) {
    input_.mouse_x = x0, input_.mouse_y = y0;
    frame();
    input_.mouse_down[0] = true;
    frame();
    for (int i = 1; i <= frames; ++i) {
      const float t = float(i) / float(frames);
      input_.mouse_x = x0 + t * (x1 - x0), input_.mouse_y = y0 + t * (y1 - y0);
      frame();
    }
  }

 public:
  bool screenshot(const std::string& name) {
    const int w = state_.options.width, h = state_.options.height;
    const cv::Mat img = readWindowBgr(w, h);
    const std::string& refs = state_.options.reference_dir;
    const std::string actual = out_dir_ + "/" + name;
    render::writePng(actual, img);
    written_.push_back(actual);
    if (refs.empty()) return true;
    const std::string ref_path = refs + "/" + name;
    if (state_.options.update_references) {
      render::writePng(ref_path, img);
      std::printf("Updated %s\n", ref_path.c_str());
      return true;
    }
    const cv::Mat ref = cv::imread(ref_path, cv::IMREAD_COLOR);
    if (ref.empty()) {
      std::printf("FAIL %s: no reference %s (refresh with --update-references)\n", name.c_str(), ref_path.c_str());
      return false;
    }
    cv::Mat diff;
    const render::ImageComparison r = render::compareImages(img, ref, int(state_.options.tolerance), state_.options.max_fraction, &diff);
    if (!r.match) {
      const std::string stem = out_dir_ + "/" + std::filesystem::path(name).stem().string();
      render::writePng(stem + "-diff.png", diff);
      std::printf("FAIL %s: %.2f %% of pixels differ by more than %.0f (allowed %.2f %%); actual %s, diff %s-diff.png\n", name.c_str(),
                  100 * r.fraction_differing, state_.options.tolerance, 100 * state_.options.max_fraction, actual.c_str(), stem.c_str());
      return false;
    }
    std::printf("ok   %s: %.2f %% of pixels differ\n", name.c_str(), 100 * r.fraction_differing);
    return true;
  }

  StudioState& state() { return state_; }
  const std::vector<std::string>& written() const { return written_; }
  int frames() const { return frames_; }

 private:
  render::OffscreenContext context_;
  StudioState state_;
  std::unique_ptr<render::Renderer> renderer_;
  StudioInput input_;
  std::string out_dir_;
  std::vector<std::string> written_;
  int frames_ = 0;
  int failures_ = 0;
  std::ofstream state_log_;
  std::string origin_;
  std::size_t line_ = 0;
  std::vector<double> rss_samples_mb_;
};

}  // namespace

int runHeadlessStudio(StudioOptions o) {
  const bool demo = o.script.empty();
  std::string script = demoReplayScript(), origin = "demo";
  if (!demo) {
    std::ifstream f(o.script);
    if (!f) throw std::runtime_error("cannot read the script '" + o.script + "'");
    std::stringstream ss;
    ss << f.rdbuf();
    script = ss.str();
    origin = o.script;
  }
  const std::string out = o.out.empty() ? (demo ? "out/demo" : "out/studio") : o.out;
  const std::vector<ScriptEvent> events = parseReplayScript(script, origin);  // every line checked before the studio starts
  const auto t0 = std::chrono::steady_clock::now();
  HeadlessStudio studio(o);
  const int failures = studio.run(events, out, origin);
  StudioState& s = studio.state();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (demo) {
    std::string video = out + "/demo.mp4";
    std::error_code ec;
    if (!s.capture.video_path.empty() && std::filesystem::exists(s.capture.video_path)) std::filesystem::rename(s.capture.video_path, video, ec);
    if (ec || s.capture.video_path.empty()) video = "(no video: " + (s.capture.video_path.empty() ? std::string("not recorded") : ec.message()) + ")";
    std::printf("\nHeadless studio demo (no display): drag-perturb and %s recovery\n",
                s.am.space == AmSpace::Latent ? "latent-AM" : "input-AM");
    if (!s.model) std::printf("  %s\n", s.model_message.c_str());
    std::printf("  p_stable before %.3f (LP: %s), after %.3f (LP: %s)\n", s.am.p_before, s.am.lp_before ? "stable" : "unstable", s.am.p_after,
                s.am.lp_after ? "stable" : "unstable");
    if (s.am.recovered_tick >= 0) std::printf("  time to recover: %.3f s of robot time (%d ticks at 200 Hz)\n", s.am.recovered_tick / kStudioTickHz, s.am.recovered_tick);
    else std::printf("  not recovered\n");
    std::printf("  max joint velocity %.2f rad/s (limit %.0f)\n", s.am.max_velocity_episode, s.robot.config.velocity_limit_paper);
    std::printf("  files: %s\n", video.c_str());
    for (const auto& f : studio.written()) std::printf("         %s\n", f.c_str());
    std::printf("  %d frames in %.1f s\n", studio.frames(), seconds);
  } else {
    std::printf("Script %s: %d frames in %.1f s, %zu screenshots in %s%s\n", origin.c_str(), studio.frames(), seconds,
                studio.written().size(), out.c_str(), failures ? ", differences or failed expectations found" : "");
    // Bounded memory: what the second half of a long script adds on top of the first half's
    // peak (the first half loads meshes, GL state, the video encoder and fills every capped
    // history and trail).
    const auto& rss = studio.rssSamplesMb();
    const bool measured = rss.size() >= 4 && rss.front() > 0;
    if (o.max_memory_growth_mb > 0 && !measured)
      std::printf("Memory check skipped: %s\n", rss.size() < 4 ? "the script is shorter than 400 frames" : "/proc/self/statm is not readable");
    if (measured) {
      const auto half = rss.begin() + std::ptrdiff_t(rss.size() / 2);
      const double first = *std::max_element(rss.begin(), half), second = *std::max_element(half, rss.end());
      const double growth = std::max(0.0, second - first);
      std::printf("Resident memory: %.0f MB at frame %d, %.0f MB at most in the first half, %.0f MB in the second (growth %.0f MB)\n",
                  rss.front(), kMemorySampleFrames, first, second, growth);
      if (o.max_memory_growth_mb > 0 && growth > o.max_memory_growth_mb)
        throw std::runtime_error("resident memory grew by " + std::to_string(int(growth)) + " MB in the second half of the script (allowed: " +
                                 std::to_string(int(o.max_memory_growth_mb)) + " MB)");
    }
  }
  return failures ? 1 : 0;
}

}  // namespace lw::app
