#include "studio_options.h"

namespace lw::app {

void addStudioFlags(CLI::App& cmd, StudioOptions& o) {
  cmd.add_option("--model", o.model_path, "Model file (default: the robot's shipped model, assets/models/<robot>.lwmodel)");
  o.command_model.addFlags(cmd);
  cmd.add_option("--data", o.data, "Dataset for the latent map")->capture_default_str();
  cmd.add_option("--walk", o.walk, "Walk plan shown on the timeline when the file exists")->capture_default_str();
  cmd.add_option("--simulation", o.simulation, "The walk's physics run (sim.csv), played on the timeline on request")->capture_default_str();
  cmd.add_option("--script", o.script, "Replay file of mouse/key events (headless): see tests/studio_scripts/");
  cmd.add_option("--out", o.out, "Output directory (default: out/studio, or out/demo for the headless demo)");
  cmd.add_option("--width", o.width, "Window width in pixels")->capture_default_str()->check(CLI::Range(320, 4096));
  cmd.add_option("--height", o.height, "Window height in pixels")->capture_default_str()->check(CLI::Range(240, 4096));
  cmd.add_option("--frames", o.frames, "Stop after N frames (0: until closed or the script ends)")->check(CLI::Range(0, 100000000));
  cmd.add_option("--plan-windows", o.plan_windows, "Windows of a walk planned in the studio (W, Plan walk), until the panel changes it")
      ->capture_default_str()->check(CLI::Range(1, kStudioMaxPlanWindows));
  cmd.add_option("--plan-iterations", o.plan_iterations, "Optimiser iterations per window of that walk (default: the walk's own, as `latentwalk walk`)")
      ->check(CLI::Range(1, 100000));
  cmd.add_option("--physics", o.physics, "Start in live physics mode in this engine (L toggles it; default engine of L: bullet)")
      ->check(CLI::IsMember({"bullet", "mujoco"}));
  cmd.add_option("--target-fps", o.target_fps,
                 "The window draws its 3D view at down to half resolution while the frame rate is under this (0: always full)")
      ->capture_default_str()->check(CLI::Range(0.0, 240.0));
  cmd.add_option("--render-scale", o.render_scale, "Draw the window's 3D view at this fraction of its size instead (overrides --target-fps)")
      ->check(CLI::Range(0.25, 1.0));
  cmd.add_flag("--headless", o.headless, "Draw off-screen (OSMesa) even when a display is present");
  cmd.add_flag("--primitives", o.primitives, "Draw the URDF collision primitives instead of the meshes");
  cmd.add_flag("--auto-perturb", o.auto_perturb, "Drag the robot unstable again whenever AM has recovered (AM runs nearly all the time; for measuring fps)");
  cmd.add_option("--drag-trials", o.drag_trials, "Measure AM recovery over N seeded random drags and exit")->check(CLI::Range(0, 100000));
  cmd.add_option("--require-recovered", o.require_recovered, "With --drag-trials: exit 1 unless at least this fraction of the unstable drags recovered within 1.5 s")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--max-memory-growth-mb", o.max_memory_growth_mb, "Headless script: exit 1 if resident memory in the second half of the script exceeds the first half's peak by more than this")
      ->check(CLI::Range(0.0, 1e6));
  cmd.add_option("--reference-dir", o.reference_dir, "Compare the script's screenshots with the images here");
  cmd.add_flag("--update-references", o.update_references, "Write the script's screenshots into --reference-dir instead");
  cmd.add_option("--tolerance", o.tolerance, "Per-pixel max channel difference allowed")->capture_default_str();
  cmd.add_option("--max-fraction", o.max_fraction, "Fraction of pixels allowed beyond the tolerance")->capture_default_str();
  cmd.add_option("--state-log", o.state_log,
                 "Write one JSON object per frame to FILE (frame, t, show_help, dragging, am_running, am_space, p_stable, lp_stable, "
                 "stance_goal, walk_playing, recording, fps, base_px, ...): for tests driving the window");
  o.robot.addFlags(cmd);
}

}  // namespace lw::app
