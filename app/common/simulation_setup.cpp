#include "simulation_setup.h"

#include <stdexcept>
#include <variant>

#include "settings_io.h"
#include "walk_setup.h"

namespace lw::app {

SimulationOptions simulationOptions(const RobotConfig& config, const SimulationChoices& c, SimulationOptions o) {
  const auto engine = engineFromName(c.engine);
  if (!engine) throw std::invalid_argument("unknown physics engine '" + c.engine + "' (bullet or mujoco)");
  if (c.tracking != "stance" && c.tracking != "joint")
    throw std::invalid_argument("unknown tracking '" + c.tracking + "' (stance or joint)");
  o.gravity_feedforward = c.feedforward;
  o.engine = *engine;
  o.tracking = c.tracking == "joint" ? TrackingMode::JointPd : TrackingMode::Stance;
  applyTrackingConfig(o, config.tracking);
  if (c.kp) o.gains.kp_nm_per_rad = *c.kp;
  if (c.kd) o.gains.kd_nm_s_per_rad = *c.kd;
  if (c.standing_kp) o.stance.standing_joint.kp_nm_per_rad = *c.standing_kp;
  if (c.standing_kd) o.stance.standing_joint.kd_nm_s_per_rad = *c.standing_kd;
  o.stance.joint = o.gains;
  return o;
}

nlohmann::json modelMismatchJson(const ModelMismatch& m, const RobotConfig& config) {
  nlohmann::json bodies = nlohmann::json::array();
  for (int b = 0; b < kBodies; ++b)
    bodies.push_back({{"mass_scale", m.mass_scale[std::size_t(b)]},
                      {"com_shift_m", {m.com_shift[std::size_t(b)].x(), m.com_shift[std::size_t(b)].y(), m.com_shift[std::size_t(b)].z()}}});
  std::vector<double> strength(m.motor_strength.data(), m.motor_strength.data() + kJoints);
  return {{"seed", m.seed}, {"friction_coefficient", m.friction_coefficient}, {"nominal_friction_coefficient", config.friction_coefficient},
          {"motor_strength", strength}, {"bodies", bodies}};
}

nlohmann::json simulationJson(const SimulationResult& r, const SimulationOptions& o, const std::string& trajectory,
                              const RobotConfig& config) {
  const bool joint = o.tracking == TrackingMode::JointPd;
  nlohmann::json j;
  j["engine"] = r.engine;
  j["tracking"] = joint ? "joint" : "stance";
  j["trajectory"] = trajectory;
  j["ticks"] = r.rows.size();
  j["fell"] = r.fell;
  j["distance_m"] = r.distance_m;
  j["plan_distance_m"] = r.plan_distance_m;
  j["distance_at_last_tick_m"] = r.distance_at_last_tick_m;
  j["tracking_rms_rad"] = r.tracking_rms_rad;
  j["min_base_height_m"] = r.min_base_height_m;
  j["max_roll_rad"] = r.max_roll_rad;
  j["max_pitch_rad"] = r.max_pitch_rad;
  j["attitude_error_max_rad"] = r.attitude_error_max_rad;
  j["stance_phases"] = r.stance_phases.size();
  j["slip_median_m"] = r.slip_median_m;
  j["slip_p95_m"] = r.slip_p95_m;
  j["slip_max_m"] = r.slip_max_m;
  j["foot_slip_m"] = r.foot_slip_m;
  nlohmann::json per_leg = nlohmann::json::object();
  for (int leg = 0; leg < kLegs; ++leg) {
    nlohmann::json phases = nlohmann::json::array();
    for (const StancePhase& p : r.stance_phases)
      if (p.leg == leg) phases.push_back({{"first_tick", p.first_tick}, {"last_tick", p.last_tick}, {"slip_m", p.slip_m}});
    per_leg[kLegNames[leg]] = phases;
  }
  j["stance_phases_per_leg"] = per_leg;
  j["contact_breaks"] = r.contact_breaks;
  j["heading_change_rad"] = r.heading_change_rad;
  j["lateral_drift_m"] = r.lateral_drift_m;
  j["force_rms_error_n"] = r.force_rms_error_n;
  j["real_time_factor"] = r.realTimeFactor();
  j["settle_drift_m"] = r.settle_drift_m;
  j["kp"] = joint ? o.gains.kp_nm_per_rad : o.stance.joint.kp_nm_per_rad;
  j["kd"] = joint ? o.gains.kd_nm_s_per_rad : o.stance.joint.kd_nm_s_per_rad;
  if (!joint) {
    const StanceTrackingGains& g = o.stance;
    nlohmann::json& record = j["stance_tracking"];
    record["standing_kp"] = g.standing_joint.kp_nm_per_rad;
    record["standing_kd"] = g.standing_joint.kd_nm_s_per_rad;
    addSettingsJson(record, stanceTrackingSettings(), g);
  }
  // Only where they were asked for: a default run's sim.json stays as it was.
  if (o.mismatch) j["model_mismatch"] = modelMismatchJson(*o.mismatch, config);
  if (o.latency_s > 0) j["latency_s"] = o.latency_s;
  if (!o.ground.flat()) j["ground"] = groundJson(o.ground);
  j["dt"] = o.dt_s;
  j["settle_seconds"] = o.settle_seconds;
  j["end_hold_seconds"] = o.end_hold_seconds;
  j["gravity_feedforward"] = o.gravity_feedforward;
  j["contact_on_n"] = o.contact_on_n;
  j["contact_off_n"] = o.contact_off_n;
  j["contact_bridge_s"] = o.contact_bridge_s;
  j["friction_coefficient"] = config.friction_coefficient;
  j["torque_limits_nm"] = config.torque_limits_nm;
  j["robot"] = config.name;
  return j;
}

}  // namespace lw::app
