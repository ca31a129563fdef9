#include "studio_physics.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "kinematics.h"
#include "studio_session.h"
#include "studio_state.h"

namespace lw::app {
namespace {

const char* engineLabel(PhysicsEngineKind kind) { return kind == PhysicsEngineKind::Mujoco ? "MuJoCo" : "Bullet"; }

// The controller `name` if the studio has what it needs, else why not.
std::string controllerProblem(const StudioState& s, const std::string& name) {
  if (name == "off") return "";
  const FeedbackControllerEntry* entry = findFeedbackController(name);
  if (!entry) return "unknown controller '" + name + "'";
  if (entry->needs_model && !s.model) return name + " needs a model";
  if (entry->needs_dataset && !s.latent.dataset) return name + " needs a dataset (--data)";
  return "";
}

// The measured state as the studio shows it: the last control tick's observation, placed at the
// engine's true base pose, with the LP's verdict on it.
void showPhysicsState(StudioState& s) {
  StudioPhysics& p = *s.physics;
  const ClosedLoopSession& session = *p.session;
  const MeasuredState& m = session.measured();
  Snapshot pose = session.lastTick().observed;
  pose.base_position_in_world = m.base_in_world.translation();
  pose.base_orientation_in_world = Eigen::Quaterniond(m.base_in_world.linear());
  pose.stable = session.lastTick().observed_stable && !session.fell();
  pose.stance = s.pose.predicted_stance;
  showLivePose(s, pose, m.feet_in_world, m.qd.cwiseAbs().maxCoeff(), physicsForce(s).norm());
}

}  // namespace

bool physicsOn(const StudioState& s) { return bool(s.physics); }

void startPhysics(StudioState& s, PhysicsEngineKind engine) {
  auto p = std::make_unique<StudioPhysics>();
  if (s.physics) {
    p->controller = s.physics->controller;
    p->max_pull_n = s.physics->max_pull_n, p->push_impulse_mps = s.physics->push_impulse_mps, p->push_direction_deg = s.physics->push_direction_deg;
    p->resets = s.physics->resets;
  }
  if (!controllerProblem(s, p->controller).empty()) p->controller = "hold";
  p->engine = engine;
  p->options.gains = postureTrackingGainsFor(s.robot.config);
  p->options.calibration_every_ticks = 0;
  p->options.settle_s = 0.3;
  p->context = std::make_unique<ControllerContext>(
      ControllerContext{s.robot.model, s.robot.config, s.model ? &*s.model : nullptr, s.latent.dataset ? &*s.latent.dataset : nullptr});
  s.am.session.reset();
  s.drag.active = false;
  s.timeline.shown = false, s.timeline.playing = false;
  const Snapshot start = s.pose.current.stable ? s.pose.current : s.pose.nominal;
  try {
    p->session = std::make_unique<ClosedLoopSession>(*p->context, engine, p->options);
    p->session->settle(start, p->controller);
  } catch (const std::exception& e) {
    showToast(s, std::string("Physics failed to start: ") + e.what());
    return;
  }
  s.physics.reset();  // the old session reads the old context: gone before the new one is in
  s.physics = std::move(p);
  s.options.physics = engine == PhysicsEngineKind::Mujoco ? "mujoco" : "bullet";  // L comes back to this engine
  s.history.z_trail.clear(), s.history.com_trail.clear();
  s.history.p_stable.clear(), s.history.velocity.clear(), s.history.force.clear();
  showPhysicsState(s);
  showToast(s, std::string("Live physics in ") + engineLabel(engine) + ": Ctrl+drag the body to pull it, K pushes, R resets, L leaves");
}

void stopPhysics(StudioState& s) {
  if (!s.physics) return;
  const Snapshot shown = s.pose.current;
  s.physics.reset();
  s.history.force.clear();
  resetToPose(s, shown.stable ? shown : s.pose.nominal);
  showToast(s, "Kinematic mode");
}

void togglePhysics(StudioState& s) {
  if (s.physics) stopPhysics(s);
  else startPhysics(s, s.options.physics == "mujoco" ? PhysicsEngineKind::Mujoco : PhysicsEngineKind::Bullet);
}

void resetPhysics(StudioState& s) {
  if (!s.physics) return;
  const int resets = s.physics->resets + 1;
  s.pose.current = s.pose.nominal;
  startPhysics(s, s.physics->engine);
  if (s.physics) s.physics->resets = resets;
}

void setPhysicsController(StudioState& s, const std::string& name) {
  if (!s.physics) return;
  const std::string problem = controllerProblem(s, name);
  if (!problem.empty()) {
    showToast(s, problem);
    return;
  }
  try {
    s.physics->session->setController(name);
    s.physics->controller = name;
  } catch (const std::exception& e) {
    showToast(s, e.what());
  }
}

void pushPhysics(StudioState& s) {
  if (!s.physics) {
    showToast(s, "Push needs live physics: press L");
    return;
  }
  StudioPhysics& p = *s.physics;
  const double duration = p.options.duration_s, angle = p.push_direction_deg * M_PI / 180;
  const double newtons = p.push_impulse_mps * p.session->totalMass() / duration;
  p.push_force = Eigen::Vector3d(newtons * std::cos(angle), newtons * std::sin(angle), 0);
  p.push_left_s = duration;
  ++p.pushes;
}

Eigen::Vector3d pullPointWorld(const StudioState& s) {
  if (!s.physics) return Eigen::Vector3d::Zero();
  return s.physics->session->measured().base_in_world * s.physics->grab_in_base;
}

void beginPull(StudioState& s, const Eigen::Vector3d& grabbed_world) {
  if (!s.physics) return;
  StudioPhysics& p = *s.physics;
  p.pulling = true;
  p.grab_in_base = p.session->measured().base_in_world.inverse() * grabbed_world;
  p.cursor_world = grabbed_world;
  ++p.pulls;
}

void updatePull(StudioState& s, const Eigen::Vector3d& cursor_world) {
  if (s.physics && s.physics->pulling) s.physics->cursor_world = cursor_world;
}

void endPull(StudioState& s) {
  if (!s.physics) return;
  s.physics->pulling = false;
  s.physics->pull_force.setZero();
}

Eigen::Vector3d physicsForce(const StudioState& s) {
  if (!s.physics) return Eigen::Vector3d::Zero();
  const StudioPhysics& p = *s.physics;
  return p.pull_force + (p.push_left_s > 0 ? p.push_force : Eigen::Vector3d::Zero());
}

void advancePhysics(StudioState& s, double dt) {
  if (!s.physics) return;
  StudioPhysics& p = *s.physics;
  ClosedLoopSession& session = *p.session;
  p.wall_s += dt;
  if (!p.error.empty()) return;  // the engine gave up: R restarts it
  const auto started = std::chrono::steady_clock::now();
  const double step_s = p.options.dt_s;
  p.accumulator_s = std::min(p.accumulator_s + dt, kPhysicsMaxSecondsPerFrame);
  const int steps = int(p.accumulator_s / step_s);
  p.accumulator_s -= steps * step_s;
  const double stiffness = kPullStiffnessNPerMKg * session.totalMass();
  const Eigen::Vector3d base_com_in_base = s.robot.model.body_com[0];
  try {
    for (int k = 0; k < steps; ++k) {
      const MeasuredState& m = session.measured();
      Eigen::Vector3d torque = Eigen::Vector3d::Zero();
      p.pull_force.setZero();
      if (p.pulling) {
        const Eigen::Vector3d grabbed = m.base_in_world * p.grab_in_base;
        p.pull_force = stiffness * (p.cursor_world - grabbed);
        if (p.pull_force.norm() > p.max_pull_n) p.pull_force *= p.max_pull_n / p.pull_force.norm();
        torque = (grabbed - m.base_in_world * base_com_in_base).cross(p.pull_force);
      }
      const Eigen::Vector3d push = p.push_left_s > 0 ? p.push_force : Eigen::Vector3d::Zero();
      p.push_left_s -= step_s;
      session.step(p.pull_force + push, torque);
      p.simulated_s += step_s;
    }
  } catch (const std::runtime_error& e) {  // MuJoCo gives up on a diverging state
    p.error = e.what();
  }
  showPhysicsState(s);
  p.last_frame_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

}  // namespace lw::app
