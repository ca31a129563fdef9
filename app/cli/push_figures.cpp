#include "push_figures.h"

#include <cmath>

#include "feedback_controllers.h"
#include "plot.h"
#include "push_report.h"

namespace lw::app {

using nlohmann::json;

std::vector<std::string> writePushFigures(const json& j, const std::string& out_dir) {
  using render::Figure;
  std::vector<std::string> written;
  const std::vector<double> impulses = j["impulses_mps"].get<std::vector<double>>();
  if (!impulses.empty()) {
    // One panel per engine, a line per method (a method's colour is its place in the registry,
    // so it is the same in every sweep), each impulse's Wilson interval as a bar.
    std::vector<Figure> panels;
    for (const auto& engine_json : j["engines"]) {
      const std::string engine = engine_json.get<std::string>();
      Figure fig(820, 640, j.value("robot_display_name", j["robot"].get<std::string>()) + " in " + (engine == "mujoco" ? "MuJoCo" : "Bullet") +
                               ": push recovery", "impulse (m/s, force x duration / mass)", "success (%), Wilson 95 % intervals");
      fig.setXRange(0, 1.1 * impulses.back());
      fig.setYRange(0, 105);
      int series = 0;
      const int methods = int(j["methods"].size());
      for (const auto& method_json : j["methods"]) {
        const std::string method = method_json.get<std::string>();
        std::size_t place = 0;
        while (place < feedbackControllers().size() && feedbackControllers()[place].name != method) ++place;
        const auto colour = render::palette()[place % render::palette().size()];
        const double offset = (series - 0.5 * (methods - 1)) * 0.012 * impulses.back();  // the bars side by side
        ++series;
        const json& cells = j["success"][method][engine];
        std::vector<double> x, y;
        for (double impulse : impulses) {
          const std::string key = impulseKey(impulse);
          if (!cells.contains(key)) continue;
          x.push_back(impulse + offset);
          y.push_back(100 * cells[key]["rate"].get<double>());
          fig.line({impulse + offset, impulse + offset}, {100 * cells[key]["low"].get<double>(), 100 * cells[key]["high"].get<double>()},
                   colour, 1.5);
        }
        fig.line(x, y, colour, 2.5, method, true);
      }
      panels.push_back(std::move(fig));
    }
    std::vector<const Figure*> pointers;
    for (const Figure& f : panels) pointers.push_back(&f);
    render::saveSideBySide(pointers, out_dir + "/fig8_push_recovery.png");
    written.push_back("fig8_push_recovery.png");
  }
  const json& cal = j["calibration"];
  if (!cal["bins"].empty()) {
    Figure fig(760, 640, "Latent p_stable on observed states against the LP", "predicted p_stable (bin mean)", "LP-stable fraction");
    fig.setXRange(0, 1);
    fig.setYRange(0, 1.05);
    fig.line({0, 1}, {0, 1}, {150, 150, 150}, 1.0, "perfect calibration");
    std::vector<double> x, y;
    for (const auto& b : cal["bins"]) x.push_back(b["mean_p_stable"].get<double>()), y.push_back(b["lp_stable_fraction"].get<double>());
    fig.line(x, y, render::palette()[0], 2.5,
             "bins of 0.1 (ECE " + impulseKey(std::round(1000 * cal["expected_calibration_error"].get<double>()) / 1000) + ")", true);
    fig.save(out_dir + "/fig9_calibration.png");
    written.push_back("fig9_calibration.png");
  }
  return written;
}

void writePushOutputs(const std::vector<PushTrialResult>& results, const RobotConfig& config, const json& run, const std::string& out_dir) {
  writePushFiles(results, config, run, out_dir);
  writePushFigures(pushResults(results, config, run), out_dir);
}

}  // namespace lw::app
