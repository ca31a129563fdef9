#include "disturbance_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "asset_paths.h"

namespace lw::app {

const nlohmann::json& paperTableOne() {
  static const nlohmann::json table = [] {
    const std::string path = assetsDirectory() + "/paper/table_one.json";
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read the paper's Table I '" + path + "'");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
      for (const char* method : {"latent_am", "input_am"}) {
        for (const char* margin : kSuccessMarginNames) (void)j.at(method).at("success_by_margin").at(margin).get<double>();
        (void)j.at(method).at("dyn_feasible").get<double>();
        (void)j.at(method).at("success_and_feasible").get<double>();
      }
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(path + ": not the paper's Table I (" + std::string(e.what()) + ")");
    }
    return j;
  }();
  return table;
}

namespace {
nlohmann::json interval(const WilsonInterval& w) { return {{"p", w.p}, {"lo", w.lo}, {"hi", w.hi}, {"n", w.n}}; }
}  // namespace

nlohmann::json methodJson(const MethodSummary& m) {
  nlohmann::json j;
  nlohmann::json margins;
  for (std::size_t k = 0; k < kSuccessMargins.size(); ++k) margins[kSuccessMarginNames[k]] = interval(m.success_by_margin[k]);
  j["success_by_margin"] = margins;
  j["success_lp"] = interval(m.success_lp);
  j["success_predicted_contacts"] = interval(m.success_predicted_contacts);
  j["kin_feasible"] = interval(m.kin_feasible);
  j["within_joint_limits"] = interval(m.within_joint_limits);
  j["collision_free"] = interval(m.collision_free);
  j["dyn_feasible"] = interval(m.dyn_feasible);
  j["dyn_feasible_urdf"] = interval(m.dyn_feasible_urdf);
  j["dyn_feasible_12"] = interval(m.dyn_feasible_12);
  j["success_and_feasible"] = interval(m.success_and_feasible);
  j["max_joint_velocity_median"] = m.max_joint_velocity_median;
  j["max_joint_velocity_max"] = m.max_joint_velocity_max;
  j["max_joint_acceleration_median"] = m.max_joint_acceleration_median;
  j["joint_change_median"] = m.joint_change_median_rad;  // the older key, kept for readers of earlier results
  j["joint_change_median_rad"] = m.joint_change_median_rad;
  j["time_to_stable_median_s"] = m.time_to_stable_median_s ? nlohmann::json(*m.time_to_stable_median_s) : nlohmann::json(nullptr);
  j["time_to_stable_episodes"] = m.time_to_stable_episodes;
  j["com_shift_median"] = m.com_shift_median;
  j["stance_foot_drift_median"] = m.stance_foot_drift_median;
  j["held_fraction"] = m.held_fraction;
  j["hold_tick_median"] = m.hold_tick_median;
  j["episodes"] = m.episodes;
  j["seconds"] = m.seconds;
  return j;
}

nlohmann::json disturbanceResults(const DisturbanceReport& r, const RobotConfig& config) {
  nlohmann::json j;
  j["episodes"] = r.episode_rows.size();
  j["steps"] = r.latent_am.trajectories.empty() ? 0 : r.latent_am.trajectories.front().size() - 1;
  for (const MethodRun* run : methodRuns(r)) j[run->name] = methodJson(summariseMethod(*run, config));
  std::vector<int> active;
  for (std::size_t u = 0; u < r.posterior_variance.size(); ++u)
    if (r.posterior_variance[u] < 0.5) active.push_back(int(u));
  j["latent_variance"] = {{"active_units", active},
                          {"posterior_variance", r.posterior_variance},
                          {"latent_am_mean_abs_motion", r.latent_motion},
                          {"latent_am_motion_fraction_in_active_units", r.motion_fraction_in_active_units}};
  j["kernel_pca"] = {{"landmarks", r.map.landmarks.rows()},
                     {"bandwidth", r.map.bandwidth},
                     {"eigenvalues", {r.map.eigenvalues[0], r.map.eigenvalues[1]}}};
  j["robot"] = config.name;
  j["velocity_limits_rad_s"] = {{"feasibility", config.velocity_limit_paper}, {"urdf", config.velocity_limit_urdf}};
  return j;
}

nlohmann::json tradeoffJson(const std::vector<TradeoffPoint>& points) {
  nlohmann::json j = nlohmann::json::object();
  for (const TradeoffPoint& p : points) {
    nlohmann::json e = {{"success_0", p.success_0}, {"success_31", p.success_31}, {"joint_change_median_rad", p.joint_change_median_rad},
                        {"time_to_stable_median_s", p.time_to_stable_median_s}};
    if (p.stop_probability >= 0) e["stop_probability"] = p.stop_probability;
    j[p.method].push_back(e);
  }
  return j;
}

nlohmann::json tableOneResults(const DisturbanceReport& report, const RobotConfig& config) {
  nlohmann::json j = disturbanceResults(report, config);
  const nlohmann::json& paper = paperTableOne();
  j["paper"] = {{"latent_am", paper["latent_am"]}, {"input_am", paper["input_am"]}};
  return j;
}

namespace {
// The methods results.json holds, in the tables' order, with their column titles.
std::vector<std::pair<std::string, std::string>> tableMethods(const nlohmann::json& r) {
  std::vector<std::pair<std::string, std::string>> present;
  for (const DisturbanceMethod& m : disturbanceMethods())
    if (r.contains(m.name)) present.emplace_back(m.name, m.title);
  return present;
}
}  // namespace

std::string tableOneMarkdown(const nlohmann::json& r) {
  auto cell = [](const nlohmann::json& w) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f (%.1f, %.1f)", 100 * w["p"].get<double>(), 100 * w["lo"].get<double>(),
                  100 * w["hi"].get<double>());
    return std::string(buf);
  };
  auto paper = [](double p) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%.1f", 100 * p);
    return std::string(buf);
  };
  const auto methods = tableMethods(r);
  std::ostringstream s;
  s << "# Table I: successful trajectories (%), 95 % Wilson intervals\n\n";
  if (r.contains("robot")) s << "Robot: " << r["robot"].get<std::string>() << " (the paper's columns are ANYmal B's, at 12 rad/s). ";
  s << "Episodes: " << r["latent_am"]["episodes"] << " unstable test configurations, " << r["steps"] << " ticks at 200 Hz. "
    << "Success: the CoM of the final commanded pose, projected along its gravity, inside the support polygon of the "
       "contact feet at x0 shrunk to (1 - margin) of its area. The speed-limited baselines move at the feasibility "
       "limit with the standing feet held by IK; input-AM on q steps the joint angles only and recomputes feet, forces "
       "and torques from them.\n\n";
  auto header = [&](const char* first) {
    s << "| " << first << " |";
    for (const auto& m : methods) s << " " << m.second << " |";
    s << " latent-AM (paper, ANYmal B) | input-AM (paper, ANYmal B) |\n|---|";
    for (std::size_t i = 0; i < methods.size() + 2; ++i) s << "---|";
    s << "\n";
  };
  header("margin %");
  for (const char* m : kSuccessMarginNames) {
    s << "| " << m << " |";
    for (const auto& method : methods) s << " " << cell(r[method.first]["success_by_margin"][m]) << " |";
    s << " " << paper(r["paper"]["latent_am"]["success_by_margin"][m]) << " | " << paper(r["paper"]["input_am"]["success_by_margin"][m])
      << " |\n";
  }
  auto row = [&](const std::string& label, const char* key, const std::string& paper_latent, const std::string& paper_input) {
    s << "| " << label << " |";
    for (const auto& method : methods) s << " " << cell(r[method.first][key]) << " |";
    s << " " << paper_latent << " | " << paper_input << " |\n";
  };
  s << "\n";
  header("figure");
  row("success by the full LP", "success_lp", "-", "-");
  row("success, model's own contact set", "success_predicted_contacts", "-", "-");
  row("kinematically feasible", "kin_feasible", "-", "-");
  char feasible_label[96], urdf_label[96];
  std::snprintf(feasible_label, sizeof feasible_label, "dynamically feasible (%g rad/s)", r["velocity_limits_rad_s"]["feasibility"].get<double>());
  std::snprintf(urdf_label, sizeof urdf_label, "dynamically feasible (%g rad/s, URDF)", r["velocity_limits_rad_s"]["urdf"].get<double>());
  row(feasible_label, "dyn_feasible", paper(r["paper"]["latent_am"]["dyn_feasible"]), paper(r["paper"]["input_am"]["dyn_feasible"]));
  row(urdf_label, "dyn_feasible_urdf", "-", "-");
  row("successful and feasible", "success_and_feasible", paper(r["paper"]["latent_am"]["success_and_feasible"]),
      paper(r["paper"]["input_am"]["success_and_feasible"]));
  char buf[128];
  s << "\n| median |";
  for (const auto& m : methods) s << " " << m.second << " |";
  s << "\n|---|";
  for (std::size_t i = 0; i < methods.size(); ++i) s << "---|";
  s << "\n";
  for (auto [label, key] : {std::pair{"max joint velocity (rad/s)", "max_joint_velocity_median"},
                            std::pair{"max joint acceleration (rad/s^2)", "max_joint_acceleration_median"},
                            std::pair{"joint change from x0 (rad, 2-norm)", "joint_change_median"},
                            std::pair{"time to stable (s, episodes ending stable)", "time_to_stable_median_s"},
                            std::pair{"CoM shift relative to the feet (m)", "com_shift_median"},
                            std::pair{"stance-foot drift (m)", "stance_foot_drift_median"}}) {
    s << "| " << label << " |";
    for (const auto& m : methods) {
      if (r[m.first][key].is_null()) {
        s << " - |";  // no episode ended stable
        continue;
      }
      std::snprintf(buf, sizeof buf, " %.4g |", r[m.first][key].get<double>());
      s << buf;
    }
    s << "\n";
  }
  return s.str();
}

std::string tradeoffMarkdown(const std::vector<TradeoffPoint>& points) {
  std::ostringstream s;
  s << "| method | stop at p_stable > | success, margin 0 % | success, margin 31 % | median joint change (rad) | median time to stable (s) |\n"
       "|---|---|---|---|---|---|\n";
  char buf[256];
  for (const TradeoffPoint& p : points) {
    char stop[32];
    if (p.stop_probability >= 0) std::snprintf(stop, sizeof stop, "%g", p.stop_probability);
    else std::snprintf(stop, sizeof stop, "-");
    char to_stable[32];
    if (std::isfinite(p.time_to_stable_median_s)) std::snprintf(to_stable, sizeof to_stable, "%.3f", p.time_to_stable_median_s);
    else std::snprintf(to_stable, sizeof to_stable, "-");
    std::snprintf(buf, sizeof buf, "| %s | %s | %.1f | %.1f | %.3f | %s |\n", p.method.c_str(), stop, 100 * p.success_0, 100 * p.success_31,
                  p.joint_change_median_rad, to_stable);
    s << buf;
  }
  return s.str();
}

}  // namespace lw::app
