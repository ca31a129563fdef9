// The studio's state, owned by the app and shared by both backends (window and headless):
// robot, model, latent map, the pose being dragged or recovered by AM, histories for the
// plots, the walk timeline and UI flags. Widgets only ever see parts of it.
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

struct StudioState {
  StudioOptions options;
  LoadedRobot robot;
  std::optional<TrainedModel> model;
  std::string model_message, map_message, walk_message;
  std::string map_notice;  // the map's poses were sampled now: why, and how to make the full set
  // Latent map.
  KernelPcaMap map;
  std::vector<widgets::LatentMapPoint> map_points;
  std::vector<Snapshot> map_snapshots;  // the pose of each map point
  bool colour_by_stance = true;
  // The robot.
  Snapshot nominal, current;
  FootPositions feet_world = FootPositions::Zero();
  double p_stable = 0;
  int predicted_stance = 0;
  // Drag.
  bool dragging = false, orbiting = false;
  Snapshot drag_start;
  Eigen::Vector3d drag_anchor = Eigen::Vector3d::Zero();
  float last_mouse_x = 0, last_mouse_y = 0;
  bool last_down_left = false, last_down_right = false;
  bool camera_snap = true;
  bool drag_clamped = false;
  // AM.
  AmSpace am_space = AmSpace::Latent;
  std::unique_ptr<AmSession> am;
  int goal_stance = -1;
  double am_accumulator = 0;
  int am_tick = 0, recovered_tick = -1;
  double p_before = 0, p_after = 0;
  bool lp_before = true, lp_after = true;
  bool am_done = false;
  int am_starts = 0, resets = 0;  // counted for the state log (--state-log)
  double last_am_tick_ms = 0;
  // Histories (one sample per AM tick, or per frame while dragging).
  std::vector<float> hist_p_stable, hist_velocity, hist_loss_stability, hist_loss_stance;
  std::vector<float> hist_force;  // live physics: the force on the base, N
  std::vector<ImVec2> z_trail;
  std::vector<Eigen::Vector3d> com_trail;
  bool has_z = false;
  ImVec2 z_now{0, 0};
  JointVector last_q = JointVector::Zero();
  double max_velocity_episode = 0;
  // Walk timeline.
  std::optional<Trajectory> walk;
  std::optional<Trajectory> walk_physics;  // the same walk as the engine ran it (sim.csv), tick for tick
  std::string walk_physics_engine;
  bool show_physics = false;
  std::vector<WalkTermSeries> walk_loss_terms;  // metrics.json beside the trajectory, if any
  int walk_ticks_per_window = 400;
  bool show_walk = false, walk_playing = false;
  int walk_tick = 0;
  double walk_clock = 0;
  std::string walk_source;  // the file it came from, or "planned in the studio"
  GroundPlane walk_ground;  // the ground it was planned on (metrics.json's), drawn under it and simulated
  // The plan's curves along the timeline (p_stable; stance bits for a plan made here).
  std::vector<float> walk_curve_p_stable;
  std::array<std::vector<float>, 4> walk_curve_stance;
  int plan_windows = 3;
  // Where Plan walk points the walk (the Walk issue): Shift+click on the ground sets the goal,
  // Shift+drag from there its heading; the planned walk starts at the world origin facing +x.
  struct WalkGoal {
    bool set = false;
    double x = 0, y = 0, yaw = 0;  // m, m, rad: world, i.e. the start's frame
    float slope_deg = 0;           // the ground's pitch the walk is planned on
    bool aiming = false;           // the Shift+press is held: the drag turns the heading
  } walk_goal;
  int walks_planned = 0, simulations_run = 0;  // counted for the state log
  // View and UI.
  render::OrbitCamera camera;
  bool show_help = false;
  bool quit = false;
  std::string toast;
  double toast_until = 0;
  double clock = 0;  // s of wall (or simulated) time since start
  double fps = 0;
  std::string geometry_notice;
  // Recording and screenshots (serviced by the backend after the frame is drawn).
  bool recording = false;
  std::unique_ptr<render::VideoExport> video;
  std::string video_path;
  int screenshots_taken = 0, recordings = 0;
  bool screenshot_requested = false;
  // The dataset the map's poses came from (nearest_stable's poses in live physics).
  std::optional<Dataset> map_dataset;
  // Live physics (studio_physics.h); before the job, after everything it reads.
  std::unique_ptr<StudioPhysics> physics;
  // Last: destroyed first, so a worker still running is joined while the robot and the model
  // it reads are alive.
  std::unique_ptr<StudioJob> job;
};

// The walk the timeline plays: the physics run when it is asked for and matches the plan tick
// for tick, else the plan; nullptr without a walk.
inline const Trajectory* shownWalk(const StudioState& s) {
  if (!s.walk) return nullptr;
  if (s.show_physics && s.walk_physics && s.walk_physics->ticks.size() == s.walk->ticks.size()) return &*s.walk_physics;
  return &*s.walk;
}

}  // namespace lw::app
