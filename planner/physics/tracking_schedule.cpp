#include "tracking_schedule.h"

#include <algorithm>
#include <stdexcept>

#include "kinematics.h"
#include "stance.h"

namespace lw {
Eigen::Isometry3d planBaseRaw(const Snapshot& s) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = s.base_orientation_in_world.normalized().toRotationMatrix();
  t.translation() = s.base_position_in_world;
  return t;
}

namespace {

// A standing foot's share of the load: up from touch-down, down to lift-off, over `ramp_ticks`.
std::vector<std::array<double, kLegs>> loadShares(const std::vector<std::array<bool, kLegs>>& standing, int ramp_ticks) {
  const int n = int(standing.size());
  std::vector<std::array<double, kLegs>> load_share;
  load_share.assign(std::size_t(n), {});
  for (int leg = 0; leg < kLegs; ++leg) {
    const double ramp = std::max(1, ramp_ticks);
    int since = 1000000;  // standing since (ticks); the walk's first stance counts as long
    for (int k = 0; k < n; ++k) {
      since = standing[std::size_t(k)][std::size_t(leg)] ? (k > 0 && !standing[std::size_t(k - 1)][std::size_t(leg)] ? 0 : since + 1) : 0;
      load_share[std::size_t(k)][std::size_t(leg)] = standing[std::size_t(k)][std::size_t(leg)] ? std::min(1.0, (since + 1) / ramp) : 0.0;
    }
    int until = 1000000;  // ticks to the next lift
    for (int k = n - 1; k >= 0; --k) {
      until = standing[std::size_t(k)][std::size_t(leg)] ? (k + 1 < n && !standing[std::size_t(k + 1)][std::size_t(leg)] ? 0 : until + 1) : 0;
      double& share = load_share[std::size_t(k)][std::size_t(leg)];
      share = std::min(share, std::min(1.0, (until + 1) / ramp));
    }
  }
  return load_share;
}

std::vector<std::array<double, kLegs>> swingProgress(const std::vector<std::array<bool, kLegs>>& standing) {
  const int n = int(standing.size());
  std::vector<std::array<double, kLegs>> swing_progress;
  swing_progress.assign(std::size_t(n), {});
  for (int leg = 0; leg < kLegs; ++leg)
    for (int k = 0; k < n;) {
      if (standing[std::size_t(k)][std::size_t(leg)]) { ++k; continue; }
      int end = k;
      while (end < n && !standing[std::size_t(end)][std::size_t(leg)]) ++end;
      for (int t = k; t < end; ++t) swing_progress[std::size_t(t)][std::size_t(leg)] = double(t - k + 1) / double(end - k + 1);
      k = end;
    }
  return swing_progress;
}

// The schedule's smoothed_base and start_lead.
void smoothBases(const RobotModel& model, const Trajectory& plan, TrackingSchedule& schedule, const StanceTrackingGains& gains,
                 const GroundPlane& plane) {
  const int n = int(plan.ticks.size());
  std::vector<Eigen::Isometry3d>& smoothed_base = schedule.smoothed_base;
  // The plan's ground under its standing feet, per tick: a long plan's feet drift up or down in
  // its own world, the engine's ground stays at z = 0, so the reference height is the plan's
  // height above its own ground.
  std::vector<double> ground(static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    const FootPositions& feet = schedule.plan_feet[std::size_t(k)];
    const Eigen::Isometry3d base = planBaseRaw(plan.ticks[std::size_t(k)].state);
    double sum = 0;
    int count = 0;
    for (int leg = 0; leg < kLegs; ++leg)
      if (schedule.standing[std::size_t(k)][std::size_t(leg)]) {
        const Eigen::Vector3d foot = base * Eigen::Vector3d(feet.col(leg));
        sum += plane.flat() ? foot.z() : plane.distanceAbove(foot);
        ++count;
      }
    ground[std::size_t(k)] = count > 0 ? sum / count - model.foot_radius : (k > 0 ? ground[std::size_t(k - 1)] : 0.0);
  }
  // Centred averages over tick windows that hold the first and last poses beyond the ends.
  // (Windows narrowing to the ends, which kept the first and last poses the plan's, had the last
  // ticks follow the raw plan's surges: the 10-window walk's largest slide, 18.5 mm, came in its
  // last 25 ticks.)
  const auto centredMean = [n](int k, int half, auto&& value) {
    decltype(value(std::size_t(0))) sum = value(std::size_t(std::clamp(k - half, 0, n - 1)));
    for (int t = k - half + 1; t <= k + half; ++t) sum += value(std::size_t(std::clamp(t, 0, n - 1)));
    return sum;
  };
  {
    const std::vector<double> raw = ground;
    for (int k = 0; k < n; ++k)
      ground[std::size_t(k)] = centredMean(k, gains.base_smoothing_ticks, [&](std::size_t t) { return raw[t]; }) /
                               (2 * gains.base_smoothing_ticks + 1);
  }
  smoothed_base.resize(std::size_t(n));
  const auto drift = [&](int k) {
    return plane.flat() ? Eigen::Vector3d(0, 0, ground[std::size_t(k)]) : Eigen::Vector3d(ground[std::size_t(k)] * plane.normal());
  };
  for (int k = 0; k < n; ++k) {
    const Eigen::Quaterniond reference(plan.ticks[std::size_t(k)].state.base_orientation_in_world.normalized());
    const Eigen::Vector3d position = centredMean(
        k, gains.base_smoothing_ticks, [&](std::size_t t) { return Eigen::Vector3d(plan.ticks[t].state.base_position_in_world - drift(k)); });
    const Eigen::Vector4d orientation = centredMean(k, gains.attitude_smoothing_ticks, [&](std::size_t t) {
      Eigen::Quaterniond q = plan.ticks[t].state.base_orientation_in_world.normalized();
      if (q.dot(reference) < 0) q.coeffs() = -q.coeffs();
      return Eigen::Vector4d(q.coeffs());
    });
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = position / (2 * gains.base_smoothing_ticks + 1);
    pose.linear() = Eigen::Quaterniond(orientation / (2 * gains.attitude_smoothing_ticks + 1)).normalized().toRotationMatrix();
    smoothed_base[std::size_t(k)] = pose;
  }
  schedule.start_lead = smoothed_base.front().translation() - (plan.ticks.front().state.base_position_in_world - drift(0));
}
}  // namespace

const std::vector<StanceTrackingSetting>& stanceTrackingSettings() {
  using G = StanceTrackingGains;
  static const std::vector<StanceTrackingSetting> table = {
      {"base_position_kp", "--base-kp", &G::base_position_kp, 0, 1e5, "base position feedback, 1/s^2"},
      {"base_position_kd", "--base-kd", &G::base_position_kd, 0, 1e4, "base velocity feedback, 1/s"},
      {"base_attitude_kp", "--attitude-kp", &G::base_attitude_kp, 0, 1e5, "base attitude feedback, 1/s^2"},
      {"base_attitude_kd", "--attitude-kd", &G::base_attitude_kd, 0, 1e4, "base angular velocity feedback, 1/s"},
      {"base_smoothing_ticks", "--base-smoothing", &G::base_smoothing_ticks, 0, 400, "ticks either side of the plan's base average"},
      {"attitude_smoothing_ticks", "--attitude-smoothing", &G::attitude_smoothing_ticks, 0, 400,
       "ticks either side of the plan's base attitude average"},
      {"attitude_from_gravity", "--attitude-from-gravity", &G::attitude_from_gravity, 0, 0,
       "roll and pitch from the plan's decoded gravity (else its rigid fit)"},
      {"force_regularisation", "", &G::force_regularisation, 0, 1, "relative weight of small corrections in the force distribution"},
      {"load_ramp_ticks", "--load-ramp", &G::load_ramp_ticks, 1, 400, "ticks over which a foot takes up and sheds its load"},
      {"friction_margin", "", &G::friction_margin, 0, 1, "share of the config's friction coefficient the forces may use"},
      {"min_normal_load", "--min-normal-load", &G::min_normal_load, 0, 0.25,
       "least normal force the force distribution leaves a fully loaded standing foot, as a share of the robot's weight"},
      {"standing_height_m", "--standing-height", &G::standing_height_m, 0, 0.02,
       "a plan foot about to lift stands until it rises this far above the others' ground, m"},
      {"lift_search_ticks", "--lift-search", &G::lift_search_ticks, 0, 400,
       "how many ticks before the plan's lift (20 mm up) a rising foot may stop standing"},
      {"touchdown_search_ticks", "--touchdown-search", &G::touchdown_search_ticks, 0, 400,
       "how many ticks before the plan's touch-down flag a foot already near the others' ground may stand"},
      {"touchdown_height_m", "--touchdown-height", &G::touchdown_height_m, 0, 0.05,
       "a plan foot about to touch down may stand (see --touchdown-search) from where it is this close to the others' ground, m"},
      {"support_margin_m", "--support-margin", &G::support_margin_m, 0, 0.1,
       "while a foot is unloaded, the base reference keeps the plan's centre of mass this far (m) inside the other feet's triangle "
       "(0: off)"},
      {"support_shift_ticks", "--support-shift", &G::support_shift_ticks, 0, 200, "ticks either side over which that shift is held and then averaged"},
      {"feet_following", "--feet-following", &G::feet_following, 0, 1,
       "share of the standing feet's mean offset from the plan's (load-weighted, horizontal) by which the base reference follows "
       "them (0: off; the default is the robot config's, tracking.stance_settings: Go1 0.5)"},
      {"least_load_counts_pd", "--least-load-counts-pd,!--no-least-load-counts-pd", &G::least_load_counts_pd, 0, 0,
       "a standing foot's least load also makes up for what the standing leg's joint PD pulls from its normal force (default on; only without --pd-in-distribution)"},
      {"foot_placement_gain", "--foot-placement", &G::foot_placement_gain, 0, 1,
       "share of a swing foot's lift-off error (against the plan) corrected by its touch-down (0: off)"},
      {"touchdown_speed_mps", "--touchdown-speed", &G::touchdown_speed_mps, 0, 10,
       "a foot set down above the ground is lowered at most this fast, m/s (0: at once)"},
      {"landing_height_m", "--landing-height", &G::landing_height_m, 0, 0.05,
       "a foot set down keeps the swing legs' stiff joint PD until it is this close to the ground, m (0: soft from the plan's touch-down)"},
      {"pd_friction_share_min", "--pd-friction-share", &G::pd_friction_share_min, 0, 1,
       "a standing leg's joint PD is scaled down, to no less than this share, where it would push its foot's force outside the "
       "friction cone (1: never)"},
      {"friction_active_set", "--friction-active-set,!--no-friction-active-set", &G::friction_active_set, 0, 0,
       "the force distribution holds a foot it would push out of its friction cone at the cone's edge and asks the other feet for the "
       "rest of the wrench"},
      {"pd_in_distribution", "--pd-in-distribution,!--no-pd-in-distribution", &G::pd_in_distribution, 0, 0,
       "a standing leg's joint PD is counted inside the force distribution (its pull on the base shared among the feet within their "
       "cones)"},
      {"pd_in_distribution_cap", "--pd-in-distribution-cap", &G::pd_in_distribution_cap, 0, 10,
       "the PD's ground force is counted in the distribution up to this share of the robot's weight"},
      {"lift_contact_load", "--lift-contact-load", &G::lift_contact_load, 0, 10,
       "a landed standing foot keeps at least this many times the contact-off force up to its lift (0: off)"},
  };
  return table;
}

void checkStanceTrackingGains(const StanceTrackingGains& gains) { checkSettings(stanceTrackingSettings(), gains, "stance tracking"); }

TrackingSchedule trackingSchedule(const RobotModel& model, const Trajectory& plan, const StanceTrackingGains& gains,
                                  const GroundPlane& plane) {
  if (plan.ticks.empty()) throw std::invalid_argument("the trajectory has no ticks");
  // Standing: the trajectory's contact flag (the judge's hysteresis lifts a foot only 20 mm up),
  // ended where the foot starts to rise towards that lift, at most lift_search_ticks earlier.
  TrackingSchedule out;
  const int n = int(plan.ticks.size());
  out.standing.resize(std::size_t(n));
  std::vector<std::array<double, kLegs>>& height = out.plan_height;
  height.assign(std::size_t(n), {});
  out.plan_feet.resize(std::size_t(n));
  for (int k = 0; k < n; ++k) {
    const Snapshot& s = plan.ticks[std::size_t(k)].state;
    FootPositions& feet = out.plan_feet[std::size_t(k)];
    forwardKinematics(model, s.q, feet);
    const Eigen::Vector3d gravity = s.gravity_force_in_base.squaredNorm() > 0 ? s.gravity_force_in_base : Eigen::Vector3d(0, 0, -1);
    // On a slope, heights along its normal (footHeightsAboveGround reads them against its argument).
    const Eigen::Vector3d down =
        plane.flat() ? gravity : Eigen::Vector3d(-(s.base_orientation_in_world.normalized().conjugate() * plane.normal()));
    height[std::size_t(k)] = footHeightsAboveGround(feet, down);
    for (int leg = 0; leg < kLegs; ++leg) out.standing[std::size_t(k)][std::size_t(leg)] = s.contact[std::size_t(leg)];
  }
  for (int leg = 0; leg < kLegs; ++leg)
    for (int lift = 1; lift < n; ++lift) {
      if (!(out.standing[std::size_t(lift - 1)][std::size_t(leg)] && !out.standing[std::size_t(lift)][std::size_t(leg)])) continue;
      for (int t = lift - 1; t >= 0 && lift - t <= gains.lift_search_ticks; --t) {
        const double h = height[std::size_t(t)][std::size_t(leg)], above = height[std::size_t(t + 1)][std::size_t(leg)];
        if (!(h > gains.standing_height_m && h < above)) break;
        out.standing[std::size_t(t)][std::size_t(leg)] = false;
      }
    }
  for (int leg = 0; leg < kLegs; ++leg)
    for (int down = 1; down < n; ++down) {
      if (!(!out.standing[std::size_t(down - 1)][std::size_t(leg)] && out.standing[std::size_t(down)][std::size_t(leg)])) continue;
      for (int t = down - 1; t >= 0 && down - t <= gains.touchdown_search_ticks; --t) {
        if (out.standing[std::size_t(t)][std::size_t(leg)] || !(height[std::size_t(t)][std::size_t(leg)] <= gains.touchdown_height_m)) break;
        out.standing[std::size_t(t)][std::size_t(leg)] = true;
      }
    }
  out.load_share = loadShares(out.standing, gains.load_ramp_ticks);
  out.swing_progress = swingProgress(out.standing);
  smoothBases(model, plan, out, gains, plane);
  return out;
}

}  // namespace lw
