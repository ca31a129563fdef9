// The studio's behaviour without any drawing: loading robot, model, map and walk; setting a
// pose; the drag-perturb; live AM ticks in real time; the stance goal; the random-drag batch.
// Wiring of planner functions on a StudioState; shared by the window and the headless studio.
#pragma once
#include <cstdint>
#include <string>

#include "studio_state.h"

namespace lw::app {

// Loads everything it can; what is missing (model, dataset, walk) is a message in the state.
void loadStudio(StudioState& s);
void setPose(StudioState& s, const Snapshot& pose, bool reset_trails);
// A pose measured in physics (live physics mode): shown, with its p_stable, map trail, CoM trail
// and one sample of the plots (the joints' fastest speed, the force on the base).
void showLivePose(StudioState& s, const Snapshot& pose, const FootPositions& feet_world, double max_joint_velocity, double force_n);
void resetToNominal(StudioState& s);
void resetToPose(StudioState& s, Snapshot pose);  // placed where the nominal stands
// Index into map_snapshots of the nth stable test pose of `stance` (-1: any); -1 if none.
int stablePoseOfStance(const StudioState& s, int stance, int nth = 0);
void loadMapPoint(StudioState& s, int index);

void beginDrag(StudioState& s, const Eigen::Vector3d& anchor_world);
void updateDrag(StudioState& s, const Eigen::Vector3d& point_world);
void endDrag(StudioState& s);  // starts AM when the pose is unstable (LP) or p_stable < 0.5

void startAm(StudioState& s);
void setGoalStance(StudioState& s, int stance);  // -1 clears
void amTick(StudioState& s);
// Advances wall time: one AM tick per 5 ms, walk playback, the toast's clock.
void advanceStudio(StudioState& s, double dt);
void showToast(StudioState& s, const std::string& message, double seconds = 4.0);

// A walk of s.timeline.plan_windows windows planned on a worker thread, then played; the shown walk
// tracked in Bullet on a worker thread, then played as the physics run. Refused with a toast
// without a model or a walk, or while a job runs.
void startWalkPlanning(StudioState& s);
void startWalkSimulation(StudioState& s);
// Installs a finished job's result (called by advanceStudio); `wait` blocks until it finishes.
void pollStudioJob(StudioState& s, bool wait = false);
double studioJobProgress(const StudioState& s);  // 0..1, 0 without a job
// Shows a walk on the timeline: its curves, tick 0, playing.
void showWalk(StudioState& s, Trajectory walk, const std::string& source);

struct DragTrialStats {
  int trials = 0, unstable = 0, recovered = 0;
  double mean_recovery_s = 0, max_recovery_s = 0;
  double mean_tick_ms = 0, max_tick_ms = 0;  // a studio tick: AM step, base fit, LP verdict
  double mean_am_ms = 0, max_am_ms = 0;      // AmSession::tick alone
  long ticks = 0;
};
// Random horizontal drags of the nominal pose (seeded); AM from each unstable one.
DragTrialStats runDragTrials(StudioState& s, int trials, std::uint64_t seed, double limit_s = 1.5);

}  // namespace lw::app
