#include "disturbance_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "robot_config.h"

namespace lw::app {

const nlohmann::json& paperTableOne() {
  static const nlohmann::json table = [] {
    const std::string path = lw::assetsDirectory() + "/paper/table_one.json";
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
