#include "walk_goal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lw {
namespace {
// sin(a)/a and (1 - cos(a))/a, with their series near 0.
double sinc(double a) { return std::abs(a) < 1e-6 ? 1.0 - a * a / 6.0 : std::sin(a) / a; }
double cosc(double a) { return std::abs(a) < 1e-6 ? a / 2.0 : (1.0 - std::cos(a)) / a; }

// The base's pose in the ground's frame, as a pose on the ground: its position's plane
// coordinates and the heading of its x axis in the plane.
GroundPose onGround(const Eigen::Isometry3d& base, const Eigen::Matrix3d& ground_to_world) {
  const Eigen::Vector3d p = ground_to_world.transpose() * base.translation();
  const Eigen::Vector3d heading = ground_to_world.transpose() * base.linear().col(0);
  return {p.x(), p.y(), std::atan2(heading.y(), heading.x())};
}
}  // namespace

GroundPose poseAfterSteps(const StepCommand& step, double cycles) {
  const double a = step.yaw_rad * cycles, vx = step.forward_m * cycles, vy = step.lateral_m * cycles;
  return {sinc(a) * vx - cosc(a) * vy, cosc(a) * vx + sinc(a) * vy, a};
}

StepCommand stepTowards(const GroundPose& goal, double cycles) {
  if (!(cycles > 0)) throw std::invalid_argument("a walk to a goal needs at least one window");
  const double a = goal.yaw, s = sinc(a), c = cosc(a), det = s * s + c * c;
  // A whole turn and a shift: no constant twist reaches it (the logarithm is singular).
  if (det < 1e-6 && std::hypot(goal.x, goal.y) > 1e-9)
    throw std::invalid_argument("no steady walk turns a whole number of turns and ends elsewhere; split the goal");
  // [x y] = [[s -c] [c s]] v, so v = [[s c] [-c s]] [x y] / det.
  return {(s * goal.x + c * goal.y) / det / cycles, (-c * goal.x + s * goal.y) / det / cycles, a / cycles};
}

int windowsForGoal(const GroundPose& goal, const StepLimits& limits) {
  const StepCommand once = stepTowards(goal, 1.0);
  const double cycles = std::max({std::abs(once.forward_m) / limits.forward_m, std::abs(once.lateral_m) / limits.lateral_m,
                                  std::abs(once.yaw_rad) / limits.yaw_rad});
  return int(std::clamp(std::ceil(cycles / kCyclesPerWindow - 1e-9), 1.0, 100.0));
}

GroundPose reachedPose(const WalkGeometry& g, const GroundPlane& ground) { return reachedPose(g.base_in_world, ground); }

GroundPose reachedPose(const std::vector<Eigen::Isometry3d>& bases, const GroundPlane& ground) {
  if (bases.empty()) return {};
  const Eigen::Matrix3d r = ground.rotation();
  const GroundPose a = onGround(bases.front(), r), b = onGround(bases.back(), r);
  const double c = std::cos(a.yaw), s = std::sin(a.yaw), dx = b.x - a.x, dy = b.y - a.y;
  // The heading summed tick by tick, so that a walk that turns past half a turn says so.
  double turned = 0, previous = a.yaw;
  for (const Eigen::Isometry3d& base : bases) {
    const double yaw = onGround(base, r).yaw;
    turned += std::remainder(yaw - previous, 2 * M_PI);
    previous = yaw;
  }
  return {c * dx + s * dy, -s * dx + c * dy, turned};
}

GoalInWorld goalInWorld(const Eigen::Isometry3d& start, const GroundPose& goal, const GroundPlane& ground) {
  const Eigen::Matrix3d r = ground.rotation();
  const GroundPose a = onGround(start, r);
  const double c = std::cos(a.yaw), s = std::sin(a.yaw), yaw = a.yaw + goal.yaw;
  GoalInWorld out;
  out.position = r * Eigen::Vector3d(a.x + c * goal.x - s * goal.y, a.y + s * goal.x + c * goal.y, 0.0);
  out.heading = r * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  return out;
}

GoalError goalError(const GroundPose& goal, const GroundPose& reached) {
  return {std::hypot(goal.x - reached.x, goal.y - reached.y), std::abs(std::remainder(goal.yaw - reached.yaw, 2 * M_PI))};
}

namespace {
// The step moved by what the plan fell short of (or overshot) per cycle, component by component:
// the next plan's step is this one plus `gain` times the wanted step minus the realised one, kept
// within twice StepLimits (what the front ends refuse beyond: no dataset here draws such a step).
StepCommand reaimed(const StepCommand& commanded, const StepCommand& wanted, const StepCommand& realised, double gain,
                    const StepLimits& l) {
  // Gain 1 is written as the undamped re-aim always was, so its steps (and their models' cache
  // names) keep their last bits.
  const auto moved = [gain](double c, double w, double r) { return gain == 1.0 ? c + w - r : c + gain * (w - r); };
  const auto within = [](double v, double limit) { return std::clamp(v, -2 * limit, 2 * limit); };
  return {within(moved(commanded.forward_m, wanted.forward_m, realised.forward_m), l.forward_m),
          within(moved(commanded.lateral_m, wanted.lateral_m, realised.lateral_m), l.lateral_m),
          within(moved(commanded.yaw_rad, wanted.yaw_rad, realised.yaw_rad), l.yaw_rad)};
}
}  // namespace

GoalWalk planWalkToGoal(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config, const FeatureVector& start,
                        const WalkOptions& options, const GroundPose& goal, const GoalTolerance& tolerance,
                        const std::function<void(int, int, int)>& progress) {
  return planWalkToGoal([&model](const StepCommand&) -> const TrainedModel& { return model; }, robot, config, start, options, goal,
                        tolerance, progress);
}

GoalWalk planWalkToGoal(const ModelOfStep& model_of, const RobotModel& robot, const RobotConfig& config, const FeatureVector& start,
                        const WalkOptions& options, const GroundPose& goal, const GoalTolerance& tolerance,
                        const std::function<void(int, int, int)>& progress) {
  const double cycles = options.windows * kCyclesPerWindow;
  const StepCommand wanted = stepTowards(goal, cycles);
  WalkOptions o = options;
  o.command = wanted;
  GoalWalk best;
  std::vector<GoalAttempt> attempts;
  double seconds = 0;
  const TrainedModel* best_model = nullptr;
  // A re-aim that planned no closer with a model of its own step is planned again with the best
  // plan's model; one that planned no closer with the best plan's model halves the next
  // correction (re-aimed from the same best plan by the same shortfall, it would plan the same
  // step again).
  bool retry_with_best_model = false;
  double gain = 1.0;
  for (int plan = 0; plan <= std::max(0, tolerance.replans); ++plan) {
    GoalWalk w;
    w.plans = plan + 1;
    w.command = o.command;
    w.model_step = retry_with_best_model ? best.model_step : o.command;
    const TrainedModel& model = retry_with_best_model ? *best_model : model_of(o.command);
    w.plan = planWalk(model, robot, start, o, [&](int window, int it) {
      if (progress) progress(plan, window, it);
    });
    seconds += w.plan.seconds;
    w.geometry = judgePlan(robot, config, w.plan, o.tick_hz, o.ground);
    w.reached = reachedPose(w.geometry, o.ground);
    w.error = goalError(goal, w.reached);
    attempts.push_back({w.command, w.model_step, w.reached, w.error, w.plan.seconds});
    const bool closer = plan == 0 || w.error.position_m + w.error.yaw_rad < best.error.position_m + best.error.yaw_rad;
    const int plans = w.plans;
    retry_with_best_model = !closer && &model != best_model;
    gain = closer ? 1.0 : retry_with_best_model ? gain : gain / 2;
    if (closer) {
      best = std::move(w);
      best_model = &model;
    }
    best.plans = plans;
    best.plan.seconds = seconds;
    if (best.error.position_m <= tolerance.position_m && best.error.yaw_rad <= tolerance.yaw_rad) break;
    if (!retry_with_best_model) o.command = reaimed(best.command, wanted, stepTowards(best.reached, cycles), gain, options.step_limits);
  }
  best.attempts = std::move(attempts);
  return best;
}

}  // namespace lw
