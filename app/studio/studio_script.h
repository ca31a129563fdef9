// A replay script of the headless studio (`latentwalk studio --headless --script FILE`, see
// tests/studio_scripts/) parsed into typed events with their line numbers, all checked before
// anything runs. GL-free and without the planner library, so the fuzz target and the unit
// tests link only this. It executes nothing: studio_headless.cpp plays the events.
//
// One command a line; `#` starts a comment; blank lines are skipped:
//   wait [FRAMES]                 draw FRAMES frames (1)
//   move X Y                      move the mouse to window pixel (X, Y), one frame
//   down [BUTTON] / up [BUTTON]   press / release mouse button 0, 1 or 2 (0), one frame
//   click X Y                     move, press and release button 0: three frames
//   wheel STEPS                   turn the wheel, one frame
//   shift down|up                 hold / release Shift for the mouse events that follow, one frame
//   drag X0 Y0 X1 Y1 [FRAMES]     press at (X0, Y0), move to (X1, Y1) in FRAMES frames (10)
//   drag-body-m DX DY [FRAMES]    the same from the robot's base to base + (DX, DY) m in the world
//   key NAME                      press H F1 F12 P F9 R I C T W Space or Esc, one frame
//   wait-plan [FRAMES]            draw frames while a walk is planned or simulated, at most FRAMES
//                                 (600), then wait for it to end
//   wait-am [FRAMES]              draw frames while AM runs, at most FRAMES (600)
//   record start|stop             start / stop the video recording
//   pose STANCE [N]               reset to the Nth (0) stable test pose of a stance, one frame
//   screenshot NAME.png           save (and compare) the window
//   expect WHAT                   check the studio's state, no frame: stable | unstable (the LP's
//                                 verdict on the pose shown), am-running | am-idle, stance N
//                                 (the model's predicted stance), p-stable-above P | p-stable-below P,
//                                 walk-ticks N (the timeline's walk has N ticks), physics-shown
//                                 (the timeline plays a physics run);
//                                 a failed expectation makes the run exit 1, naming the line
#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace lw {

// Bounds that keep a script from hanging the studio or feeding it absurd numbers.
constexpr int kScriptMaxFramesPerCommand = 10000;  // 333 s at the headless studio's 30 fps
constexpr double kScriptMaxCoordinatePx = 1e5;     // |X|, |Y|: far outside any window, still exact in a float
constexpr double kScriptMaxWheelSteps = 100;       // a real wheel sends about 1 a notch
constexpr double kScriptMaxBodyDragM = 10;         // the robot is about 1 m long
constexpr int kScriptDefaultDragFrames = 10;
constexpr int kScriptDefaultWaitAmFrames = 600;    // 20 s at 30 fps: AM recovers in far fewer

// One line: "<origin>:<line>: <usage>: <problem>".
struct ReplayScriptError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class ScriptKey { Help, Screenshot, Record, Reset, AmSpace, Colouring, Play, Quit, Recover, PlanWalk, Physics, Push };

namespace script {
struct Wait { int frames; };
struct Move { double x_px, y_px; };
struct Button { int button; bool down; };
struct Click { double x_px, y_px; };
struct Wheel { double steps; };
struct Shift { bool down; };
struct Drag { double x0_px, y0_px, x1_px, y1_px; int frames; };
struct DragBody { double dx_m, dy_m; int frames; };
struct Key { ScriptKey key; };
struct WaitAm { int max_frames; };
struct WaitPlan { int max_frames; };
struct Record { bool start; };
struct Pose { int stance, nth; };
struct Screenshot { std::string file_name; };
struct Controller { std::string name; };
struct Push { double impulse_mps, direction_deg; };
struct Expect {
  enum class What { Stable, Unstable, AmRunning, AmIdle, Stance, PStableAbove, PStableBelow, WalkTicks, PhysicsShown, MapPoints, MapSampled, Fell, Standing } what;
  double value = 0;  // the stance, or the p_stable bound
};
}  // namespace script

using ScriptAction = std::variant<script::Wait, script::Move, script::Button, script::Click, script::Wheel, script::Drag,
                                  script::DragBody, script::Key, script::WaitAm, script::WaitPlan, script::Record, script::Pose, script::Screenshot,
                                  script::Expect, script::Controller, script::Push, script::Shift>;

struct ScriptEvent {
  std::size_t line;  // 1-based, in the script's text
  ScriptAction action;
};

// Throws ReplayScriptError at the first bad line; `origin` (a file name) starts the message.
std::vector<ScriptEvent> parseReplayScript(const std::string& text, const std::string& origin);

// The built-in demo of `latentwalk studio` without a display.
const char* demoReplayScript();

}  // namespace lw
