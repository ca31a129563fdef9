#include "studio_session.h"
#include "studio_physics.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <sys/resource.h>
#include <unistd.h>

#include "am_evaluation.h"
#include "base_drag.h"
#include "commanded_placement.h"
#include "dataset.h"
#include "kinematics.h"
#include "model_setup.h"
#include "random.h"
#include "rigid_fit.h"
#include "sampling.h"
#include "stance.h"
#include "atomic_file.h"
#include "simulation_io.h"
#include "simulation_setup.h"
#include "walk_evaluation.h"

namespace lw::app {
namespace {

void pushCapped(std::vector<float>& v, float x) {
  v.push_back(x);
  if (v.size() > std::size_t(4 * kPlotCapacity)) v.erase(v.begin(), v.begin() + kPlotCapacity);
}

void updateZ(StudioState& s, const Eigen::VectorXd& z, bool trail) {
  if (s.latent.points.empty()) return;
  const Eigen::Vector2d p = projectKernelPca(s.latent.projection, z);
  s.history.z_now = ImVec2(float(p.x()), float(p.y()));
  s.history.has_z = true;
  if (trail) s.history.z_trail.push_back(s.history.z_now);
}

void recordCom(StudioState& s) {
  const Eigen::Vector3d com = s.pose.current.base_position_in_world + s.pose.current.base_orientation_in_world * s.pose.current.com_in_base;
  s.history.com_trail.push_back(Eigen::Vector3d(com.x(), com.y(), 0.004));
}

std::vector<AmTerm> amTerms(const StudioState& s) {
  std::vector<AmTerm> terms{stabilityTerm()};
  if (s.am.goal_stance >= 0) terms.push_back(stanceTerm(s.am.goal_stance));
  return terms;
}
}  // namespace

void showToast(StudioState& s, const std::string& message, double seconds) {
  s.ui.toast = message;
  s.ui.toast_until = s.clock + seconds;
}

void setPose(StudioState& s, const Snapshot& pose, bool reset_trails) {
  s.pose.current = pose;
  s.pose.feet_world = feetInWorld(s.robot.model, pose);
  s.am.last_q = pose.q;
  s.pose.p_stable = s.model ? latentStableProbability(*s.model, features(pose)) : 0.0;
  s.pose.predicted_stance = pose.stance;
  if (reset_trails) {
    s.history.z_trail.clear();
    s.history.com_trail.clear();
  }
  if (s.model) updateZ(s, latentCodes(*s.model, {features(pose)}).row(0).transpose(), false);
}

void showLivePose(StudioState& s, const Snapshot& pose, const FootPositions& feet_world, double max_joint_velocity, double force_n) {
  s.pose.current = pose;
  s.pose.feet_world = feet_world;
  s.am.last_q = pose.q;
  s.pose.p_stable = s.model ? latentStableProbability(*s.model, features(pose)) : 0.0;
  if (s.model) updateZ(s, latentCodes(*s.model, {features(pose)}).row(0).transpose(), true);
  if (s.history.z_trail.size() > std::size_t(kPlotCapacity)) s.history.z_trail.erase(s.history.z_trail.begin(), s.history.z_trail.begin() + kPlotCapacity / 2);
  recordCom(s);
  if (s.history.com_trail.size() > std::size_t(kPlotCapacity)) s.history.com_trail.erase(s.history.com_trail.begin(), s.history.com_trail.begin() + kPlotCapacity / 2);
  pushCapped(s.history.p_stable, float(s.pose.p_stable));
  pushCapped(s.history.velocity, float(max_joint_velocity));
  pushCapped(s.history.force, float(force_n));
}

void resetToNominal(StudioState& s) { resetToPose(s, s.pose.nominal); }

int stablePoseOfStance(const StudioState& s, int stance, int nth) {
  for (std::size_t i = 0; i < s.latent.snapshots.size(); ++i)
    if (s.latent.snapshots[i].stable && (stance < 0 || s.latent.snapshots[i].stance == stance) && nth-- <= 0) return int(i);
  return -1;
}

void resetToPose(StudioState& s, Snapshot pose) {
  ++s.am.resets;
  pose.base_position_in_world.head<2>() = s.pose.nominal.base_position_in_world.head<2>();
  s.am.session.reset();
  s.am.goal_stance = -1;
  s.am.done = false;
  s.am.recovered_tick = -1;
  s.history.p_stable.clear(), s.history.velocity.clear(), s.history.loss_stability.clear(), s.history.loss_stance.clear();
  setPose(s, pose, true);
}

namespace {

// Up to kMapPoints test poses of the dataset at --data; none, and why, when there is no dataset
// there or it belongs to another robot. Throws on a file that cannot be read.
std::vector<Snapshot> datasetMapPoses(StudioState& s, std::string& why_not) {
  if (!std::filesystem::exists(s.options.data)) {
    why_not = "No dataset at '" + s.options.data + "'";
    return {};
  }
  Dataset data = readDataset(s.options.data);
  if (datasetRobotMismatch(data, s.robot.config, s.options.data) != "") {
    const std::string other = robotNamedByHash(assetsDirectory(), data.config_hash);
    why_not = "'" + s.options.data + "' is " + (other.empty() ? "another robot config" : other) + "'s, not " + s.robot.config.name + "'s";
    return {};
  }
  const Dataset& kept = s.latent.dataset.emplace(std::move(data));
  std::vector<Snapshot> poses;
  for (int i = 0; i < kept.rows && int(poses.size()) < kMapPoints; ++i)
    if (kept.isTest(i)) poses.push_back(loadSnapshot(kept.row(i)));
  if (poses.empty()) throw DatasetError("the dataset has no test rows");
  return poses;
}

// kMapPoints poses drawn by the dataset generator (seed 1: the same map every time), kept as
// the map's dataset.
std::vector<Snapshot> sampledMapPoses(StudioState& s) {
  GenerationOptions g;
  g.samples = kMapPoints;
  g.seed = 1;
  g.threads = 2;
  const Dataset& data = s.latent.dataset.emplace(generateDataset(s.robot.model, s.robot.config, g));
  std::vector<Snapshot> poses;
  for (int i = 0; i < data.rows; ++i) poses.push_back(loadSnapshot(data.row(i)));
  return poses;
}

// The kernel PCA of the poses' latent codes, and the map's points.
void buildLatentMap(StudioState& s, std::vector<Snapshot> poses) {
  std::vector<FeatureVector> xs;
  for (const Snapshot& p : poses) xs.push_back(features(p));
  const Eigen::MatrixXd z = latentCodes(*s.model, xs);
  s.latent.projection = fitKernelPca(z, kMapLandmarks, 1);
  const Eigen::MatrixXd p = projectKernelPca(s.latent.projection, z);
  s.latent.snapshots = std::move(poses);
  for (std::size_t i = 0; i < xs.size(); ++i)
    s.latent.points.push_back({float(p(Eigen::Index(i), 0)), float(p(Eigen::Index(i), 1)), s.latent.snapshots[i].stance, s.latent.snapshots[i].stable});
  ++s.latent.revision;
}

}  // namespace

void loadStudio(StudioState& s) {
  s.robot = loadRobot(s.options.robot);
  SelfCollisionChecker collisions(s.robot.model, s.robot.config.self_collision_excluded_pairs);
  SamplingContext ctx{s.robot.model, s.robot.config, collisions};
  auto nominal = nominalSnapshot(ctx);
  if (!nominal) throw std::runtime_error("the nominal stance is not reachable with this robot config");
  s.pose.nominal = *nominal;
  try {
    ModelOptions mo;
    mo.path = s.options.model_path;
    s.model = loadModel(mo, s.robot.config);
  } catch (const std::exception& e) {
    s.model_message = std::string("No model: ") + e.what() + ". Train one with `latentwalk train` and pass --model FILE.";
  }
  if (s.model) {
    try {
      std::string why_not;
      std::vector<Snapshot> poses = datasetMapPoses(s, why_not);
      if (poses.empty()) {
        // No dataset of this robot at hand: the map's poses are sampled now (the generator's
        // own draw and LP labels, a few thousand in well under a second on 2 cores).
        const auto start = std::chrono::steady_clock::now();
        poses = sampledMapPoses(s);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        char note[512];
        std::snprintf(note, sizeof note, "%s: map sampled now (%zu poses, %.1f s); latentwalk generate --robot %s",
                      why_not.c_str(), poses.size(), seconds, s.robot.config.name.c_str());
        s.latent.notice = note;
      }
      buildLatentMap(s, std::move(poses));
    } catch (const std::exception& e) {
      s.latent.message = std::string("Cannot read the dataset: ") + e.what();
      s.latent.snapshots.clear();
      s.latent.points.clear();
      ++s.latent.revision;
    }
  } else {
    s.latent.message = "The latent map needs a model.";
  }
  if (std::filesystem::exists(s.options.walk)) {
    try {
      s.timeline.walk = readTrajectoryCsv(s.options.walk);
      if (s.timeline.walk->ticks.empty()) s.timeline.walk.reset();
      // metrics.json beside a plan names its robot: another robot's walk is not played.
      const std::string walk_robot = walkRobotName((std::filesystem::path(s.options.walk).parent_path() / "metrics.json").string());
      if (s.timeline.walk && !walk_robot.empty() && walk_robot != s.robot.config.name) {
        s.timeline.walk.reset();
        throw std::runtime_error("'" + s.options.walk + "' is a walk of " + walk_robot + ", not " + s.robot.config.name);
      }
      s.timeline.loss_terms = readLossTerms((std::filesystem::path(s.options.walk).parent_path() / "metrics.json").string());
      if (s.timeline.walk) {
        s.timeline.source = s.options.walk;
        s.timeline.ground = groundOfWalk(s.options.walk);
        s.timeline.curve_p_stable.clear();
        for (const TrajectoryTick& t : s.timeline.walk->ticks) s.timeline.curve_p_stable.push_back(float(t.p_stable));
        for (auto& bits : s.timeline.curve_stance) bits.clear();  // trajectory.csv has no stance probabilities
      }
      if (s.timeline.walk && std::filesystem::exists(s.options.simulation)) {
        s.timeline.physics = simulationTrajectory(readSimulationCsv(s.options.simulation));
        if (s.timeline.physics->ticks.size() != s.timeline.walk->ticks.size()) {
          s.timeline.message = "The physics run '" + s.options.simulation + "' is not of this walk (" +
                           std::to_string(s.timeline.physics->ticks.size()) + " ticks, the plan " + std::to_string(s.timeline.walk->ticks.size()) + ")";
          s.timeline.physics.reset();
        }
      }
    } catch (const std::exception& e) {
      s.timeline.message = e.what();
    }
  }
  s.timeline.plan_windows = s.options.plan_windows;
  const double framing = render::framingScale(s.robot.config);
  s.ui.camera = render::cameraPreset("three-quarter", Eigen::Vector3d(0, 0, 0.3 * framing));
  s.ui.camera.distance = 2.0 * framing;
  resetToNominal(s);
  if (!s.options.physics.empty()) startPhysics(s, s.options.physics == "mujoco" ? PhysicsEngineKind::Mujoco : PhysicsEngineKind::Bullet);
}

void loadMapPoint(StudioState& s, int index) {
  if (index < 0 || index >= int(s.latent.snapshots.size())) return;
  Snapshot pose = s.latent.snapshots[std::size_t(index)];
  // Put it where the robot stands now, so the camera stays on it.
  pose.base_position_in_world.head<2>() = s.pose.current.base_position_in_world.head<2>();
  s.am.session.reset();
  s.am.done = false;
  setPose(s, pose, true);
  showToast(s, "Loaded test pose " + std::to_string(index) + (pose.stable ? " (stable)" : " (unstable): release AM with Space"));
}

void beginDrag(StudioState& s, const Eigen::Vector3d& anchor_world) {
  s.am.session.reset();
  s.am.goal_stance = -1;
  s.drag.active = true;
  s.drag.start = s.pose.current;
  s.drag.anchor = anchor_world;
  s.history.com_trail.clear();
  s.history.z_trail.clear();
}

void updateDrag(StudioState& s, const Eigen::Vector3d& point_world) {
  if (!s.drag.active) return;
  const Eigen::Vector2d offset = (point_world - s.drag.anchor).head<2>();
  const BaseDragResult r = dragBase(s.robot.model, s.robot.config, s.drag.start, offset);
  s.drag.clamped = r.clamped;
  s.pose.current = r.snapshot;
  s.pose.p_stable = s.model ? latentStableProbability(*s.model, features(s.pose.current)) : 0.0;
  if (s.model) updateZ(s, latentCodes(*s.model, {features(s.pose.current)}).row(0).transpose(), false);
  pushCapped(s.history.p_stable, float(s.pose.p_stable));
  pushCapped(s.history.velocity, 0.0f);
}

void endDrag(StudioState& s) {
  if (!s.drag.active) return;
  s.drag.active = false;
  s.pose.feet_world = feetInWorld(s.robot.model, s.pose.current);
  if (!s.pose.current.stable || s.pose.p_stable < 0.5) startAm(s);
}

void startAm(StudioState& s) {
  ++s.am.starts;
  if (!s.model) {
    showToast(s, "AM needs a model: " + s.model_message);
    return;
  }
  AmOptions o;
  o.ticks = kStudioAmMaxTicks;
  o.stop_probability = 0;  // the studio stops on the LP verdict instead (amTick), not on the prediction alone
  s.am.session = std::make_unique<AmSession>(*s.model, s.am.space, std::vector<FeatureVector>{features(s.pose.current)}, o);
  s.pose.feet_world = feetInWorld(s.robot.model, s.pose.current);
  s.am.accumulator = 0;
  s.am.tick = 0;
  s.am.recovered_tick = -1;
  s.am.done = false;
  s.am.p_before = s.pose.p_stable;
  s.am.lp_before = s.pose.current.stable;
  s.am.max_velocity_episode = 0;
  s.history.z_trail.clear();
  s.history.com_trail.clear();
  s.am.last_q = s.pose.current.q;
}

void setGoalStance(StudioState& s, int stance) {
  s.am.goal_stance = stance;
  if (stance >= 0) {
    startAm(s);
    showToast(s, "Stance goal " + std::to_string(stance) + ": stance term added to the AM loss");
  }
}

namespace {
// The stance a contact set shows: the swing stance of the one lifted foot, else (four feet
// down) the current stance, or the one after it when a foot has just touched down.
int stanceOfContacts(const ContactSet& contact, int current) {
  for (int leg = 0; leg < kLegs; ++leg)
    if (!contact[std::size_t(leg)]) return swingStanceOfLeg(leg);
  return current % 2 == 0 ? current : (current + 1) % kStances;
}
}  // namespace

void amTick(StudioState& s) {
  if (!s.am.session) return;
  const auto t_am = std::chrono::steady_clock::now();
  const AmTickResult r = s.am.session->tick(amTerms(s)).front();
  s.am.last_tick_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_am).count();
  JointVector q = r.commanded.segment<kJoints>(kGroupQ);
  if (!q.allFinite()) q = s.pose.current.q;
  FeatureVector x = r.commanded;
  x.segment<kJoints>(kGroupQ) = q;
  // What the user sees decides contact and stability (commanded_placement.h); gravity in the base
  // frame follows from the placed base.
  Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();
  previous.linear() = s.pose.current.base_orientation_in_world.normalized().toRotationMatrix();
  previous.translation() = s.pose.current.base_position_in_world;
  // A goal's lifted feet count as lifted (the conservative LP).
  const std::optional<ContactSet> allowed = s.am.goal_stance >= 0 ? std::optional<ContactSet>(predictedContacts(r.stance_probability)) : std::nullopt;
  const PlacedPose placed = placeCommandedPose(s.robot.model, s.robot.config, q, previous, s.pose.current.contact, s.pose.feet_world, allowed,
                                               kPredictedContactTolerance);
  const Eigen::Isometry3d& base = placed.base;
  const ContactSet& contact = placed.contact;
  const double g_norm = x.segment<3>(kGroupGravity).norm();
  x.segment<3>(kGroupGravity) = base.linear().transpose() * Eigen::Vector3d(0, 0, -(std::isfinite(g_norm) && g_norm > 0 ? g_norm : 1.0));
  const int stance = s.am.goal_stance >= 0 ? likeliestStance(r.stance_probability) : stanceOfContacts(contact, s.pose.current.stance);
  Snapshot snap = snapshotFromFeatures(s.robot.model, s.robot.config, x, contact, stance, base);
  const double velocity = (q - s.am.last_q).cwiseAbs().maxCoeff() * kStudioTickHz;
  s.am.last_q = q;
  s.pose.current = snap;
  s.pose.p_stable = r.p_stable;
  s.pose.predicted_stance = likeliestStance(r.stance_probability);
  s.am.max_velocity_episode = std::max(s.am.max_velocity_episode, velocity);
  pushCapped(s.history.p_stable, float(r.p_stable));
  pushCapped(s.history.velocity, float(velocity));
  pushCapped(s.history.loss_stability, r.term_values.empty() ? 0.f : float(r.term_values[0]));
  pushCapped(s.history.loss_stance, r.term_values.size() > 1 ? float(r.term_values[1]) : 0.f);
  updateZ(s, s.am.session->latentCode(), true);
  recordCom(s);
  ++s.am.tick;
  bool goal_reached = true;
  if (s.am.goal_stance >= 0) {
    const StanceBits b = stanceBits(s.am.goal_stance);
    for (int k = 0; k < kStanceOutputs; ++k)
      goal_reached = goal_reached && std::abs(b[std::size_t(k)] - r.stance_probability[std::size_t(k)]) < 1 - kStanceReachedProbability;
  }
  if (s.am.recovered_tick < 0 && snap.stable && goal_reached) s.am.recovered_tick = s.am.tick;  // ticks of robot time
  const bool finished = (s.am.goal_stance < 0 && snap.stable && r.p_stable > kStudioDoneProbability) ||
                        (s.am.goal_stance >= 0 && goal_reached && snap.stable && r.p_stable > 0.95) || s.am.tick > kStudioAmMaxTicks;
  if (finished) {
    s.am.p_after = r.p_stable;
    s.am.lp_after = snap.stable;
    s.am.done = true;
    s.pose.feet_world = feetInWorld(s.robot.model, s.pose.current);
    s.am.session.reset();
  }
}

namespace {
struct JobCancelled {};  // thrown from the planner's progress callback to stop it

// A worker yields the CPU to the frame loop and llvmpipe's threads: at the default priority
// planning on one of two cores took the window from 28.6 to 20.3 fps (docs/experiments.md).
void lowerThisThreadsPriority() { setpriority(PRIO_PROCESS, id_t(gettid()), kStudioWorkerNice); }
}  // namespace

void showWalk(StudioState& s, Trajectory walk, const std::string& source) {
  s.timeline.walk = std::move(walk);
  s.timeline.source = source;
  s.timeline.physics.reset();
  s.timeline.show_physics = false;
  s.timeline.shown = true;
  s.timeline.playing = true;
  s.timeline.tick = 0;
  s.timeline.clock = 0;
  s.ui.camera_snap = true;
}

void startWalkPlanning(StudioState& s) {
  if (!s.model) return showToast(s, "No model: a walk needs one (--model FILE)");
  if (s.job) return showToast(s, "Busy: wait for the running job");
  auto job = std::make_unique<StudioJob>();
  job->kind = StudioJob::Kind::PlanWalk;
  job->windows = std::clamp(s.timeline.plan_windows, 1, kStudioMaxPlanWindows);
  WalkOptions options;
  options.windows = job->windows;
  options.threads = kStudioPlanThreads;
  if (s.options.plan_iterations > 0) options.iterations = s.options.plan_iterations;
  applyRobotToWalk(options, s.robot.config);
  // A goal set on the ground (Shift+click): its windows and step come from it, on its slope.
  std::optional<GroundPose> goal;
  const GoalTolerance tolerance;
  if (s.timeline.goal.set) {
    try {
      WalkTarget target;
      target.goal = GroundPose{s.timeline.goal.x, s.timeline.goal.y, s.timeline.goal.yaw};
      goal = resolveWalkTarget(target, options);
      options.ground = groundFromDegrees({double(s.timeline.goal.slope_deg)});
    } catch (const std::invalid_argument& e) {
      return showToast(s, std::string("Cannot walk to that goal: ") + e.what(), 5.0);
    }
    job->windows = options.windows;
  }
  job->total = iterationsBefore(options, options.windows) * (goal ? 1 + tolerance.replans : 1);
  job->ground = options.ground;
  StudioJob* j = job.get();
  const LoadedRobot& robot = s.robot;
  const TrainedModel& model = *s.model;
  // The shipped model knows the straight walk on level ground; a goal or a slope beyond it is
  // planned with a model of its step (command_model.h), made on the worker when not cached.
  const std::string model_path = s.options.model_path.empty() ? shippedModelPath(robot.config.name) : s.options.model_path;
  const bool per_step = s.options.model_path.empty();
  const std::optional<DrawRanges> ranges = per_step ? walkCommandRanges(robot.config, options, goal) : std::nullopt;
  const bool making = ranges && !std::filesystem::exists(commandModelPath(s.options.command_model, robot.config, *ranges));
  j->worker = std::thread([j, &robot, &model, options, model_path, goal, tolerance, per_step, cache = s.options.command_model] {
    lowerThisThreadsPriority();
    try {
      CommandModelOptions c = cache;
      c.threads = kStudioPlanThreads;
      c.cancel = &j->cancel;
      c.progress = [j](const char* stage, long done, long total) { j->making = stage, j->total = total, j->done = done; };
      WalkModels models = per_step ? WalkModels(robot, c) : WalkModels(model, model_path);
      const long planning_total = j->total;
      j->walk = planRobotWalk(
          robot, models, options,
          [j, &options, planning_total](int window, int iteration) {
            if (j->cancel) throw JobCancelled{};
            j->making = nullptr;
            j->total = planning_total;
            j->done = walkIterationsDone(options, window, iteration);
            j->window = window % std::max(1, options.windows);
          },
          goal, tolerance);
      char line[200];
      std::snprintf(line, sizeof line, "Planned %d windows in %.1f s: %.0f mm, %s, %.0f %% LP-stable", options.windows,
                    j->walk->plan.seconds, 1e3 * j->walk->geometry.distance,
                    j->walk->geometry.stances_in_order ? "stances in order" : "stances NOT in order",
                    100 * j->walk->geometry.stable_fraction_lp);
      j->summary = line;
      if (j->walk->goal)
        j->summary += "; " + std::to_string(int(std::lround(1e3 * j->walk->goal->error.position_m))) + " mm and " +
                      std::to_string(int(std::lround(180 / M_PI * j->walk->goal->error.yaw_rad))) + " deg from the goal";
      if (const std::string used = j->walk->metrics.value("model", ""); used != model_path)
        j->summary += " (with " + std::filesystem::path(used).filename().string() + ")";
    } catch (const JobCancelled&) {
      j->error = "planning cancelled";
    } catch (const std::exception& e) {
      j->error = j->cancel ? std::string("planning cancelled") : std::string("planning failed: ") + e.what();
    }
    j->finished = true;
  });
  s.job = std::move(job);
  s.timeline.playing = false;
  showToast(s, making ? "Making a model of this goal's step and ground (once), then planning ..."
                      : "Planning a walk of " + std::to_string(options.windows) + " windows ...", making ? 4.0 : 2.0);
}

void startWalkSimulation(StudioState& s) {
  if (!s.timeline.walk) return showToast(s, "No walk to simulate: plan one (W) or pass --walk FILE");
  if (s.job) return showToast(s, "Busy: wait for the running job");
  auto job = std::make_unique<StudioJob>();
  job->kind = StudioJob::Kind::Simulate;
  StudioJob* j = job.get();
  const LoadedRobot& robot = s.robot;
  SimulationOptions options = simulationOptions(robot.config, SimulationChoices{}, SimulationOptions{});
  options.ground = s.timeline.ground;  // a walk planned on a slope is tracked on it
  options.cancel = &j->cancel;  // Cancel, or quitting, stops the run between two ticks
  j->worker = std::thread([j, &robot, options, walk = *s.timeline.walk] {
    lowerThisThreadsPriority();
    try {
      const SimulationResult r = simulateTrajectory(robot.model, robot.config, walk, options);
      j->physics = simulationTrajectory(r.rows);
      char line[200];
      std::snprintf(line, sizeof line, "Bullet: %s, %.0f mm (plan %.0f), slip max %.1f mm, %d contact breaks", r.fell ? "FELL" : "stayed up",
                    1e3 * r.distance_m, 1e3 * r.plan_distance_m, 1e3 * r.slip_max_m, r.contact_breaks);
      j->summary = line;
    } catch (const SimulationCancelled&) {
      j->error = "simulation cancelled";
    } catch (const std::exception& e) {
      j->error = std::string("simulation failed: ") + e.what();
    }
    j->done = 1;
    j->finished = true;
  });
  s.job = std::move(job);
  showToast(s, "Tracking the walk in Bullet ...", 2.0);
}

double studioJobProgress(const StudioState& s) {
  if (!s.job) return 0;
  return std::clamp(double(s.job->done) / double(std::max(1L, s.job->total.load())), 0.0, 1.0);
}

void pollStudioJob(StudioState& s, bool wait) {
  if (!s.job || (!wait && !s.job->finished)) return;
  if (s.job->worker.joinable()) s.job->worker.join();
  StudioJob& j = *s.job;
  if (!j.error.empty()) {
    showToast(s, j.error, 6.0);
  } else if (j.kind == StudioJob::Kind::PlanWalk && j.walk) {
    const PlannedWalk& w = *j.walk;
    s.timeline.loss_terms = lossTermSeries(w.plan);
    s.timeline.ticks_per_window = WalkOptions{}.ticks_per_window;
    s.timeline.curve_p_stable.clear();
    for (auto& bits : s.timeline.curve_stance) bits.clear();
    for (const WalkTick& t : w.plan.ticks) {
      s.timeline.curve_p_stable.push_back(float(t.p_stable));
      for (int b = 0; b < kStanceOutputs; ++b) s.timeline.curve_stance[std::size_t(b)].push_back(float(t.stance_probability[std::size_t(b)]));
    }
    ++s.timeline.walks_planned;
    // Kept beside the studio's other outputs, as `latentwalk walk` writes them.
    std::string saved;
    try {
      // The pair written into a fresh folder that then replaces the old one: never a new
      // trajectory beside an old walk's metrics.
      const std::string dir = (s.options.out.empty() ? std::string("out/studio") : s.options.out) + "/walk";
      writeWalkFiles(w, dir, true);
      saved = "; saved to " + dir + "/";
    } catch (const std::exception& e) {
      saved = std::string("; not saved: ") + e.what();
    }
    showWalk(s, w.trajectory, "planned in the studio");
    s.timeline.ground = j.ground;
    showToast(s, j.summary + saved, 6.0);
  } else if (j.kind == StudioJob::Kind::Simulate && j.physics) {
    s.timeline.physics = std::move(j.physics);
    s.timeline.show_physics = true;
    s.timeline.shown = true;
    s.timeline.playing = true;
    s.timeline.tick = 0;
    s.timeline.clock = 0;
    ++s.timeline.simulations_run;
    showToast(s, j.summary, 6.0);
  }
  s.job.reset();
}

void advanceStudio(StudioState& s, double dt) {
  s.clock += dt;
  pollStudioJob(s);
  if (physicsOn(s)) {
    advancePhysics(s, dt);
  } else if (s.am.session) {
    s.am.accumulator += dt * kStudioTickHz;
    int ticks = int(s.am.accumulator);
    s.am.accumulator -= ticks;
    ticks = std::min(ticks, 40);  // a stalled frame does not burst more than 0.2 s of AM
    for (int i = 0; i < ticks && s.am.session; ++i) amTick(s);
  }
  if (s.timeline.walk && s.timeline.shown && s.timeline.playing) {
    s.timeline.clock += dt;
    const double t0 = s.timeline.walk->ticks.front().time;
    while (s.timeline.tick + 1 < int(s.timeline.walk->ticks.size()) && s.timeline.walk->ticks[std::size_t(s.timeline.tick + 1)].time - t0 <= s.timeline.clock)
      ++s.timeline.tick;
    if (s.timeline.tick + 1 >= int(s.timeline.walk->ticks.size())) s.timeline.playing = false;
  }
}

DragTrialStats runDragTrials(StudioState& s, int trials, std::uint64_t seed, double limit_s) {
  DragTrialStats st;
  Rng rng(seed);
  double sum_recovery = 0, sum_tick = 0, sum_am = 0;
  std::vector<double> recovery_times;
  for (int t = 0; t < trials; ++t) {
    // Start from a stable test pose (any stance) when the map is loaded, else the nominal one.
    const int n = int(s.latent.snapshots.size());
    const int pick = n ? stablePoseOfStance(s, -1, int(rng.uniform(0, n / 2))) : -1;
    if (pick >= 0) resetToPose(s, s.latent.snapshots[std::size_t(pick)]);
    else resetToNominal(s);
    const double a = rng.uniform(0, 2 * M_PI), r = render::framingScale(s.robot.config) * rng.uniform(0.05, 0.35);
    const Eigen::Vector3d anchor = s.pose.current.base_position_in_world;
    beginDrag(s, anchor);
    updateDrag(s, anchor + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0));
    ++st.trials;
    const bool unstable = !s.pose.current.stable;
    endDrag(s);
    if (!unstable) continue;
    ++st.unstable;
    if (!s.am.session) startAm(s);
    while (s.am.session) {
      const auto t0 = std::chrono::steady_clock::now();
      amTick(s);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      sum_tick += ms, st.max_tick_ms = std::max(st.max_tick_ms, ms), ++st.ticks;
      sum_am += s.am.last_tick_ms, st.max_am_ms = std::max(st.max_am_ms, s.am.last_tick_ms);
    }
    if (s.am.recovered_tick >= 0) {
      const double seconds = s.am.recovered_tick / kStudioTickHz;
      if (seconds <= limit_s) ++st.recovered;
      sum_recovery += seconds;
      recovery_times.push_back(seconds);
      st.max_recovery_s = std::max(st.max_recovery_s, seconds);
    }
  }
  int reached = 0;
  for (double v : recovery_times) reached += v >= 0;
  st.mean_recovery_s = reached ? sum_recovery / reached : 0;
  st.mean_tick_ms = st.ticks ? sum_tick / double(st.ticks) : 0;
  st.mean_am_ms = st.ticks ? sum_am / double(st.ticks) : 0;
  return st;
}

}  // namespace lw::app
