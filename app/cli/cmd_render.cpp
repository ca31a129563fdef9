// `latentwalk render`: an AM episode or a walk (trajectory CSV) drawn off-screen with OSMesa
// to a PNG sequence and an MP4; `--frame N` draws one frame; no trajectory: the nominal stance.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "asset_paths.h"
#include "atomic_file.h"
#include "commands.h"
#include "kinematics.h"
#include "offscreen_context.h"
#include "progress_bar.h"
#include "renderer.h"
#include "robot_setup.h"
#include "walk_setup.h"
#include "simulation_io.h"
#include "sampling.h"
#include "trajectory_io.h"
#include "video_export.h"

namespace lw::app {
namespace {

struct RenderOptions {
  RobotOptions robot;
  std::string trajectory;
  std::string simulation;
  std::string out = "out/render";
  int width = 1280, height = 720;
  double fps = 30;
  std::string camera = "three-quarter";
  int frame = -1;
  std::string codec = "auto";
  bool png = true;
  bool follow = true;
  bool primitives = false;
  double margin = 0.0;
};

void drawCaption(cv::Mat& img, const std::string& text, int line, cv::Scalar colour = cv::Scalar(40, 40, 40)) {
  cv::putText(img, text, {16, 30 + 26 * line}, cv::FONT_HERSHEY_SIMPLEX, 0.62, colour, 1, cv::LINE_AA);
}

// The engine named in the sim.json beside a sim.csv, or "physics".
std::string engineOfSimulation(const std::string& sim_csv) {
  std::ifstream in((std::filesystem::path(sim_csv).parent_path() / "sim.json").string());
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("engine") && j["engine"].is_string() ? j["engine"].get<std::string>() : "physics";
}

// What to draw: a physics run's ticks (with its rows), a trajectory's, or the nominal stance.
Trajectory renderTicks(const RenderOptions& o, const LoadedRobot& robot, std::vector<SimulationRow>& sim_rows) {
  Trajectory traj;
  const std::string& file = o.simulation.empty() ? o.trajectory : o.simulation;
  if (!o.simulation.empty()) {
    sim_rows = readSimulationCsv(o.simulation);
    traj = simulationTrajectory(sim_rows);
  } else if (!o.trajectory.empty()) {
    traj = readTrajectoryCsv(o.trajectory);
  } else {
    SelfCollisionChecker collisions(robot.model, robot.config.self_collision_excluded_pairs);
    SamplingContext ctx{robot.model, robot.config, collisions};
    auto nominal = nominalSnapshot(ctx);
    if (!nominal) throw std::runtime_error("the nominal stance is not reachable with this robot config");
    traj.ticks.push_back({0, 0.0, 1.0, -1, *nominal});
    return traj;
  }
  if (o.frame >= int(traj.ticks.size()))
    throw std::invalid_argument("--frame " + std::to_string(o.frame) + " is beyond the " + std::to_string(traj.ticks.size()) + " ticks of '" +
                                file + "'");
  return traj;
}

// A physics run's two caption lines: tick, time, contacts and the push; the stance slip.
void captionSimulationTick(cv::Mat& img, const std::string& engine, const TrajectoryTick& tick, const SimulationRow& row) {
  char caption[256];
  const double push_n = row.push_force_in_world.norm();
  char push[48] = "";
  if (push_n > 0) std::snprintf(push, sizeof push, "   red: push %.0f N", push_n);
  std::snprintf(caption, sizeof caption, "%s run   tick %d   t = %.3f s   contact %c%c%c%c (LF RF LH RH)%s", engine.c_str(), tick.tick, tick.time,
                row.contact[0] ? 'x' : '-', row.contact[1] ? 'x' : '-', row.contact[2] ? 'x' : '-', row.contact[3] ? 'x' : '-', push);
  drawCaption(img, caption, 0);
  std::snprintf(caption, sizeof caption, "slip this stance (mm): LF %.1f  RF %.1f  LH %.1f  RH %.1f   arrows: engine contact forces",
                1e3 * row.slip_m[0], 1e3 * row.slip_m[1], 1e3 * row.slip_m[2], 1e3 * row.slip_m[3]);
  drawCaption(img, caption, 1);
}

// A walk planned towards a goal is drawn with it: the goal of the metrics.json beside the
// trajectory, placed from the walk's first base pose.
std::optional<GoalInWorld> goalOfRender(const std::string& trajectory_csv, const Trajectory& traj, const GroundPlane& ground) {
  const auto walk_goal = goalOfWalk(trajectory_csv);
  if (!walk_goal || traj.ticks.empty()) return std::nullopt;
  Eigen::Isometry3d first = Eigen::Isometry3d::Identity();
  first.linear() = traj.ticks.front().state.base_orientation_in_world.toRotationMatrix();
  first.translation() = traj.ticks.front().state.base_position_in_world;
  return goalInWorld(first, *walk_goal, ground);
}

void showGoal(const std::optional<GoalInWorld>& goal, render::SceneOverlays& overlays) {
  if (!goal) return;
  overlays.show_goal = true;
  overlays.goal = goal->position;
  overlays.goal_heading = goal->heading;
}

void runRender(const RenderOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  render::OrbitCamera camera = render::cameraPreset(o.camera);  // validates the name first
  LoadedRobot robot = o.simulation.empty() ? loadRobotOfWalk(o.robot, o.trajectory) : loadRobotOfWalk(o.robot, o.simulation, "sim.json");
  const double framing = render::framingScale(robot.config);
  camera.distance *= framing;
  std::vector<SimulationRow> sim_rows;
  const std::string engine = o.simulation.empty() ? "" : engineOfSimulation(o.simulation);
  const Trajectory traj = renderTicks(o, robot, sim_rows);
  ensureDirectory(o.out);
  render::OffscreenContext context(o.width, o.height);
  const auto t_load = std::chrono::steady_clock::now();
  const render::RobotGeometry geometry = o.primitives ? render::primitiveGeometry(robot.model) : render::loadRobotGeometry(robot.model);
  const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_load).count();
  if (!geometry.notice.empty() && !o.primitives) std::fprintf(stderr, "latentwalk: notice: %s\n", geometry.notice.c_str());
  render::Renderer renderer(geometry, render::primitiveGeometry(robot.model), app::shaderDirectory());
  std::printf("Robot: %zu visuals, %zu triangles, %zu textures, loaded in %.2f s%s\n", geometry.visuals.size(),
              geometry.triangleCount(), geometry.textures.size(), load_seconds, geometry.fallback ? " (primitive fallback)" : "");

  const bool from_file = !o.trajectory.empty() || !o.simulation.empty();
  render::SceneOptions scene_options;
  scene_options.margin = o.margin;
  scene_options.tint_unstable = o.simulation.empty();
  // A walk planned (or simulated) on a slope is drawn on it.
  scene_options.ground = o.simulation.empty() ? groundOfWalk(o.trajectory) : groundOfWalk(o.simulation, "sim.json");
  const Eigen::Vector3d start = traj.ticks.front().state.base_position_in_world;
  const std::optional<GoalInWorld> goal = goalOfRender(o.trajectory, traj, scene_options.ground);
  std::vector<Eigen::Vector3d> trail;
  auto drawTick = [&](std::size_t i) {
    const TrajectoryTick& tick = traj.ticks[i];
    render::Scene scene = render::sceneFromSnapshot(robot.model, tick.state, scene_options);
    trail.push_back(Eigen::Vector3d(scene.overlays.com.x(), scene.overlays.com.y(), 0.004));
    scene.overlays.trail = trail;
    showGoal(goal, scene.overlays);
    if (!o.simulation.empty() && sim_rows[i].push_force_in_world.squaredNorm() > 0) {
      scene.overlays.push_at = scene.overlays.com;
      scene.overlays.push_force = sim_rows[i].push_force_in_world;
    }
    if (o.follow) camera.target = Eigen::Vector3d(tick.state.base_position_in_world.x(), tick.state.base_position_in_world.y(), 0.3 * framing);
    else camera.target = Eigen::Vector3d(start.x(), start.y(), 0.3 * framing);
    renderer.draw(scene, camera, 0, 0, o.width, o.height);
    cv::Mat img = context.readBgr();
    if (!o.simulation.empty()) {
      captionSimulationTick(img, engine, tick, sim_rows[i]);
    } else if (!o.trajectory.empty()) {
      char caption[160];
      std::snprintf(caption, sizeof caption, "tick %d   t = %.3f s   p_stable %.3f   LP: %s", tick.tick, tick.time, tick.p_stable,
                    tick.state.stable ? "stable" : "unstable");
      drawCaption(img, caption, 0);
    } else {
      drawCaption(img, robot.config.display_name + ", nominal stance", 0);
    }
    if (!geometry.notice.empty()) drawCaption(img, "notice: " + geometry.notice, 1, cv::Scalar(0, 0, 190));
    return img;
  };

  if (o.frame >= 0 || !from_file) {
    const std::size_t index = o.frame >= 0 ? std::size_t(o.frame) : 0;
    for (std::size_t i = 0; i < index; ++i) {  // the trail up to the frame
      const render::Scene s = render::sceneFromSnapshot(robot.model, traj.ticks[i].state, scene_options);
      trail.push_back(Eigen::Vector3d(s.overlays.com.x(), s.overlays.com.y(), 0.004));
    }
    const std::string path = o.out + (!from_file ? "/nominal.png" : "/frame_" + std::to_string(index) + ".png");
    render::writePng(path, drawTick(index));
    std::printf("Wrote %s\n", path.c_str());
    return;
  }
  // The trajectory plays in real time at the requested frame rate.
  const double duration = traj.ticks.back().time - traj.ticks.front().time;
  const int frames = std::max(1, int(std::floor(duration * o.fps)) + 1);
  if (o.png) ensureDirectory(o.out + "/frames");
  render::VideoExport video(o.out + "/render.mp4", o.fps, o.width, o.height, o.codec);
  ProgressBar bar("render", frames, "frames");
  std::size_t tick = 0;
  const auto t_frames = std::chrono::steady_clock::now();
  for (int f = 0; f < frames; ++f) {
    const double t = traj.ticks.front().time + f / o.fps;
    while (tick + 1 < traj.ticks.size() && traj.ticks[tick + 1].time <= t + 1e-9) {
      ++tick;
      if (tick + 1 < traj.ticks.size() && traj.ticks[tick + 1].time <= t + 1e-9) {
        const render::Scene s = render::sceneFromSnapshot(robot.model, traj.ticks[tick].state, scene_options);
        trail.push_back(Eigen::Vector3d(s.overlays.com.x(), s.overlays.com.y(), 0.004));
      }
    }
    const cv::Mat img = drawTick(tick);
    video.add(img);
    if (o.png) {
      char name[64];
      std::snprintf(name, sizeof name, "/frames/frame_%05d.png", f);
      render::writePng(o.out + name, img);
    }
    bar.update(f + 1);
  }
  video.finish();
  bar.finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_frames).count();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::printf("Wrote %s/render.mp4 (%d frames, %s)%s; %.1f frames/s, %.1f s in all\n", o.out.c_str(), frames,
              video.codec().c_str(), o.png ? " and frames/frame_*.png" : "", frames / seconds, total);
}

}  // namespace

void addRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Draw a trajectory (or the nominal stance) off-screen to PNG frames and an MP4");
  auto* trajectory = cmd->add_option("--trajectory", o->trajectory, "Trajectory CSV from `evaluate --save-trajectories` or `walk`");
  cmd->add_option("--simulation", o->simulation, "sim.csv from `simulate`: the robot where the engine put it, with its contact forces")
      ->excludes(trajectory);
  cmd->add_option("--out", o->out, "Output directory")->capture_default_str();
  cmd->add_option("--width", o->width, "Image width in pixels")->capture_default_str();
  cmd->add_option("--height", o->height, "Image height in pixels")->capture_default_str();
  cmd->add_option("--fps", o->fps, "Frames per second of the video (the trajectory plays in real time)")
      ->capture_default_str()->check(CLI::Range(1.0, 240.0));
  cmd->add_option("--camera", o->camera, "Camera preset: three-quarter, front, side or top")->capture_default_str();
  cmd->add_option("--frame", o->frame, "Draw only tick N to frame_N.png")->check(CLI::Range(0, 100000000));
  cmd->add_option("--codec", o->codec, "Four-character video codec, or auto (avc1, then mp4v)")->capture_default_str();
  cmd->add_option("--margin", o->margin, "Also draw the support polygon shrunk by this area margin (0.31 = 31 %)")
      ->capture_default_str()->check(CLI::Range(0.0, 0.99));
  cmd->add_flag("!--no-png", o->png, "Write only the MP4, not the PNG frames");
  cmd->add_flag("!--fixed-camera", o->follow, "Keep the camera on the start instead of following the base");
  cmd->add_flag("--primitives", o->primitives, "Draw the URDF collision primitives instead of the meshes");
  o->robot.addFlags(*cmd);
  cmd->callback([o] { runRender(*o); });
}

}  // namespace lw::app
