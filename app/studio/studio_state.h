// The studio's state, owned by the app and shared by both backends (window and headless), in
// parts by concern: the latent map, the shown pose, the drag, live AM, the plots' histories,
// the walk timeline, view and UI, capture, live physics and the worker's job. Widgets only
// ever see parts of it.
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "am_session.h"
#include "dataset.h"
#include "camera.h"
#include "command_model.h"
#include "kernel_pca.h"
#include "latent_map.h"
#include "robot_setup.h"
#include "studio_physics.h"
#include "trajectory_io.h"
#include "walk_planner.h"
#include "walk_setup.h"
#include "image_texture.h"
#include "video_export.h"

namespace lw::app {

inline constexpr double kStudioTickHz = 200.0;          // AM control rate (paper IV)
inline constexpr int kPlotCapacity = 600;                // 3 s of ticks in the plots
inline constexpr int kStudioAmMaxTicks = 600;            // AM gives up after 3 s of robot time
inline constexpr double kStanceReachedProbability = 0.8;  // each stance bit within 0.2 of the goal
inline constexpr double kStudioDoneProbability = 0.99;  // AM stops: LP stable and p_stable above this
inline constexpr int kMapLandmarks = 600;                // kernel-PCA landmarks of the studio map
inline constexpr int kMapPoints = 2500;                  // test poses drawn on the map
inline constexpr int kStudioMaxPlanWindows = 20;         // the panel's window count goes up to this (40 steps)
// The studio plans on one worker thread: the other core draws the window (>= 20 fps on llvmpipe
// while planning, docs/experiments.md); the plan is the same whatever the thread count.
inline constexpr int kStudioPlanThreads = 1;
inline constexpr int kStudioWorkerNice = 10;  // the worker's nice value (0 is the window's)

struct StudioOptions {
  RobotOptions robot;
  std::string model_path;  // empty: default model
  CommandModelOptions command_model;  // a walk's goal or slope the shipped model does not know: its own model, kept here
  std::string data = "out/dataset.lwds";
  std::string walk = "out/walk/trajectory.csv";
  std::string simulation = "out/simulate/sim.csv";  // the walk's physics run, played on the timeline on request
  std::string script;
  std::string out;  // empty: out/studio (window) or out/demo (headless demo)
  int width = 1280, height = 720;
  int frames = 0;  // 0: until closed / script end
  int plan_windows = 3;  // the walk W plans, until the panel changes it
  int plan_iterations = 0;  // optimiser iterations per window of that walk (0: the walk's default)
  bool headless = false;
  bool primitives = false;
  bool auto_perturb = false;  // drag the robot unstable whenever AM is done, for measuring fps with AM live
  int drag_trials = 0;        // measure recovery over N random drags and exit
  double require_recovered = 0;  // with drag_trials: the fraction below which the run fails
  double max_memory_growth_mb = 0;  // headless script: fail when the second half adds more (0: report only)
  std::string reference_dir;  // compare `screenshot` lines of the script with these images
  bool update_references = false;
  double tolerance = 40, max_fraction = 0.02;
  std::string state_log;  // one JSON object per frame (studioStateJson), "" = none
  std::string physics;    // "bullet" or "mujoco": start in live physics mode ("" = kinematic)
  double target_fps = 30;  // the window draws its 3D view at a lower resolution to hold this (0: never)
  double render_scale = 0;  // a fixed resolution scale of the window's 3D view instead (0: the governor's)
};

struct StudioInput {
  float mouse_x = -1, mouse_y = -1;
  bool mouse_down[3] = {false, false, false};
  bool ctrl = false;   // a Control key is held
  bool shift = false;  // a Shift key is held
  float wheel = 0;
  std::vector<int> keys_pressed;  // StudioKey values
  double dt = 1.0 / 30.0;         // s of wall time since the last frame
};

enum StudioKey : int {
  kKeyHelp = 1, kKeyScreenshot, kKeyRecord, kKeyReset, kKeyAmSpace, kKeyColouring, kKeyPlay, kKeyQuit, kKeyRecover, kKeyPlanWalk,
  kKeyPhysics, kKeyPush
};

// Work the studio does on a worker thread while the window stays interactive: planning a walk
// (the wiring of `latentwalk walk`) or tracking the shown walk in Bullet (that of `latentwalk
// simulate`). The frame loop polls it (pollStudioJob); destroying it cancels and joins.
struct StudioJob {
  enum class Kind { PlanWalk, Simulate } kind = Kind::PlanWalk;
  std::thread worker;
  std::atomic<long> done{0}, total{1};
  std::atomic<int> window{0};  // the window being planned (from 0)
  // Planning with a model of the goal's command that the cache lacks: it is made first (stage
  // "generate" or "train", done of total), then planned with.
  std::atomic<const char*> making{nullptr};
  std::atomic<bool> finished{false}, cancel{false};
  int windows = 0;
  std::optional<PlannedWalk> walk;    // PlanWalk's result
  GroundPlane ground;                 // the ground it is planned on
  std::optional<Trajectory> physics;  // Simulate's result
  std::string summary, error;
  StudioJob() = default;
  StudioJob(const StudioJob&) = delete;
  StudioJob& operator=(const StudioJob&) = delete;
  ~StudioJob() {
    cancel = true;
    if (worker.joinable()) worker.join();
  }
};

// The latent map: the kernel-PCA projection, the dataset's test poses drawn on it, and where
// they came from.
struct StudioLatentMap {
  KernelPcaMap projection;
  std::vector<widgets::LatentMapPoint> points;
  std::vector<Snapshot> snapshots;  // the pose of each map point
  bool colour_by_stance = true;
  std::string message;
  std::string notice;  // the map's poses were sampled now: why, and how to make the full set
  std::optional<Dataset> dataset;  // the dataset the poses came from (nearest_stable's poses in live physics)
  int revision = 0;  // bumped whenever `points` change
  // The points drawn once into a texture, remade when what they look like changes (scatter_key).
  render::ImageTexture scatter;
  std::string scatter_key;
};

// The pose the studio shows and edits (kinematic mode), with the model's verdict on it.
struct StudioPose {
  Snapshot nominal, current;
  FootPositions feet_world = FootPositions::Zero();
  double p_stable = 0;
  int predicted_stance = 0;
};

// A mouse drag in progress: of the base (left), of the camera (right).
struct StudioDrag {
  bool active = false, orbiting = false;
  Snapshot start;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
  float last_mouse_x = 0, last_mouse_y = 0;
  bool last_down_left = false, last_down_right = false;
  bool clamped = false;
};

// Live activation maximisation on the shown pose, and what it did.
struct StudioAm {
  AmSpace space = AmSpace::Latent;
  std::unique_ptr<AmSession> session;
  int goal_stance = -1;
  double accumulator = 0;
  int tick = 0, recovered_tick = -1;
  double p_before = 0, p_after = 0;
  bool lp_before = true, lp_after = true;
  bool done = false;
  int starts = 0, resets = 0;  // counted for the state log (--state-log)
  double last_tick_ms = 0;
  JointVector last_q = JointVector::Zero();
  double max_velocity_episode = 0;
};

// The live plots' histories: one sample per AM tick, or per frame while dragging.
struct StudioHistory {
  std::vector<float> p_stable, velocity, loss_stability, loss_stance;
  std::vector<float> force;  // live physics: the force on the base, N
  std::vector<ImVec2> z_trail;
  std::vector<Eigen::Vector3d> com_trail;
  bool has_z = false;
  ImVec2 z_now{0, 0};
};

// The walk timeline: the walk shown and played, its physics run, and where Plan walk points
// the next one.
struct StudioTimeline {
  std::optional<Trajectory> walk;
  std::optional<Trajectory> physics;  // the same walk as the engine ran it (sim.csv), tick for tick
  std::string physics_engine;
  bool show_physics = false;
  std::vector<WalkTermSeries> loss_terms;  // metrics.json beside the trajectory, if any
  int ticks_per_window = 400;
  bool shown = false, playing = false;
  int tick = 0;
  double clock = 0;
  std::string source;   // the file it came from, or "planned in the studio"
  std::string message;  // why there is no walk, or what was loaded
  GroundPlane ground;   // the ground it was planned on (metrics.json's), drawn under it and simulated
  // The plan's curves along the timeline (p_stable; stance bits for a plan made here).
  std::vector<float> curve_p_stable;
  std::array<std::vector<float>, 4> curve_stance;
  int plan_windows = 3;
  // Where Plan walk points the walk (the Walk issue): Shift+click on the ground sets the goal,
  // Shift+drag from there its heading; the planned walk starts at the world origin facing +x.
  struct Goal {
    bool set = false;
    double x = 0, y = 0, yaw = 0;  // m, m, rad: world, i.e. the start's frame
    float slope_deg = 0;           // the ground's pitch the walk is planned on
    bool aiming = false;           // the Shift+press is held: the drag turns the heading
  } goal;
  int walks_planned = 0, simulations_run = 0;  // counted for the state log
};

// View and UI: the camera, the help overlay, the toast line, the frame rate.
struct StudioUi {
  render::OrbitCamera camera;
  bool camera_snap = true;
  bool show_help = false;
  bool quit = false;
  std::string toast;
  double toast_until = 0;
  double fps = 0;
  double render_scale = 1;  // the 3D view's resolution against the window's (the window's governor sets it)
  std::string geometry_notice;
};

// Recording and screenshots (serviced by the backend after the frame is drawn).
struct StudioCapture {
  bool recording = false;
  std::unique_ptr<render::VideoExport> video;
  std::string video_path;
  int screenshots_taken = 0, recordings = 0;
  bool screenshot_requested = false;
};

struct StudioState {
  StudioOptions options;
  LoadedRobot robot;
  std::optional<TrainedModel> model;
  std::string model_message;
  double clock = 0;  // s of wall (or simulated) time since start
  StudioLatentMap latent;
  StudioPose pose;
  StudioDrag drag;
  StudioAm am;
  StudioHistory history;
  StudioTimeline timeline;
  StudioUi ui;
  StudioCapture capture;
  // Live physics (studio_physics.h); before the job, after everything it reads.
  std::unique_ptr<StudioPhysics> physics;
  // Last: destroyed first, so a worker still running is joined while the robot and the model
  // it reads are alive.
  std::unique_ptr<StudioJob> job;
};

// The walk the timeline plays: the physics run when it is asked for and matches the plan tick
// for tick, else the plan; nullptr without a walk.
inline const Trajectory* shownWalk(const StudioState& s) {
  const StudioTimeline& t = s.timeline;
  if (!t.walk) return nullptr;
  if (t.show_physics && t.physics && t.physics->ticks.size() == t.walk->ticks.size()) return &*t.physics;
  return &*t.walk;
}

}  // namespace lw::app
