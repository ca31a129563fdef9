// The studio's live physics mode (the Studio physics issue): the robot in Bullet or MuJoCo in
// real time, sub-stepped each frame, under the feedback controller the panel picks (the push
// experiment's registry and its closed-loop session), pulled by the mouse with a spring force or
// pushed by the panel's impulse. The kinematic mode (drag-perturb, live AM) is untouched.
#pragma once
#include <memory>
#include <string>

#include "closed_loop_session.h"
#include "push_recovery.h"

namespace lw::app {

struct StudioState;

// The pull's spring: this many N per metre per kg of robot (a 52 kg ANYmal C pulls 210 N at 10 cm).
inline constexpr double kPullStiffnessNPerMKg = 40.0;
// At most this much physics per frame: a stalled frame does not burst (real time falls behind).
inline constexpr double kPhysicsMaxSecondsPerFrame = 0.1;

struct StudioPhysics {
  PhysicsEngineKind engine = PhysicsEngineKind::Bullet;
  std::string controller = "latent_am";
  PushOptions options;  // the push experiment's defaults; the session reads them
  std::unique_ptr<ControllerContext> context;
  std::unique_ptr<ClosedLoopSession> session;
  double accumulator_s = 0;
  // The pull (Ctrl+left-drag on the body): the grabbed point in the base frame and the cursor's
  // point in the world, in the grabbed point's horizontal plane.
  bool pulling = false;
  Eigen::Vector3d grab_in_base = Eigen::Vector3d::Zero(), cursor_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d pull_force = Eigen::Vector3d::Zero();  // N, world, the last step's
  float max_pull_n = 400;
  // The push button: the push experiment's impulse (force x duration / mass) and direction.
  float push_impulse_mps = 1.0f, push_direction_deg = 90;
  double push_left_s = 0;
  Eigen::Vector3d push_force = Eigen::Vector3d::Zero();
  std::string error;  // the engine's, when it gave up
  int pushes = 0, pulls = 0, resets = 0;
  double simulated_s = 0, wall_s = 0;  // since the last (re)start: the real-time factor
  double last_frame_ms = 0;            // advancePhysics's own time in the last frame
};

bool physicsOn(const StudioState& s);
// Starts (or restarts) live physics from the shown pose when it is LP-stable, else the nominal
// stance; stops AM, a drag and the walk's playback. A toast says what failed.
void startPhysics(StudioState& s, PhysicsEngineKind engine);
void stopPhysics(StudioState& s);
void togglePhysics(StudioState& s);  // L
void resetPhysics(StudioState& s);   // R while physics runs: standing on the nominal stance again
void setPhysicsController(StudioState& s, const std::string& name);  // a registry name or "off"
void pushPhysics(StudioState& s);    // the panel's impulse and direction, now, for the experiment's 0.1 s
void beginPull(StudioState& s, const Eigen::Vector3d& grabbed_world);
void updatePull(StudioState& s, const Eigen::Vector3d& cursor_world);
void endPull(StudioState& s);
// Runs dt of wall time of physics (at most kPhysicsMaxSecondsPerFrame) and shows the observed state.
void advancePhysics(StudioState& s, double dt);
Eigen::Vector3d pullPointWorld(const StudioState& s);
// The force on the base now (pull plus push), N, world.
Eigen::Vector3d physicsForce(const StudioState& s);

}  // namespace lw::app
