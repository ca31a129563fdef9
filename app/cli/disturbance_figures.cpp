#include "disturbance_figures.h"

#include <algorithm>
#include <cmath>

#include "plot.h"

namespace lw::app {
namespace {
using render::Figure;
using render::palette;

// Short names for the figures' categories and legends.
std::string methodLabel(const std::string& method) {
  if (method == "latent_am") return "latent-AM";
  if (method == "input_am") return "input-AM";
  if (method == "stance_prototype") return "prototype (jump)";
  if (method == "stance_prototype_limited") return "prototype (limited)";
  if (method == "nearest_stable") return "nearest stable";
  if (method == "input_am_geometric") return "input-AM on q";
  return method;
}

// Wider with the reviewer baselines: six categories.
double figureWidth(const DisturbanceReport& r) { return methodRuns(r).size() > 3 ? 1500 : 1100; }

void methodDistributionFigure(const DisturbanceReport& r, const RobotConfig& config, bool acceleration, const std::string& path) {
  Figure fig(int(figureWidth(r)), 700, acceleration ? "Max joint acceleration per episode (Fig. 5)" : "Max joint velocity per episode (Fig. 4)",
             "method", acceleration ? "max |d2q/dt2| over the trajectory (rad/s^2, log scale)" : "max |dq/dt| over the trajectory (rad/s, log scale)");
  std::vector<std::string> names;
  for (const MethodRun* run : methodRuns(r)) names.push_back(methodLabel(run->name));
  fig.setCategories(names);
  fig.setLogY(true);
  int category = 0;
  for (const MethodRun* run : methodRuns(r)) {
    std::vector<double> values;
    for (const auto& o : run->outcomes) values.push_back(std::max(acceleration ? o.max_joint_acceleration : o.max_joint_velocity, 1e-3));
    fig.stripBox(category, values, palette()[std::size_t(category)], "", 7);
    ++category;
  }
  if (!acceleration) {
    char paper[64], urdf[64];
    std::snprintf(paper, sizeof paper, "%g rad/s limit (feasibility)", config.velocity_limit_paper);
    std::snprintf(urdf, sizeof urdf, "%g rad/s limit (URDF)", config.velocity_limit_urdf);
    fig.horizontalLine(config.velocity_limit_paper, {200, 0, 0}, paper);
    if (config.velocity_limit_urdf != config.velocity_limit_paper) fig.horizontalLine(config.velocity_limit_urdf, {120, 120, 120}, urdf);
  }
  fig.save(path);
}

void latentMapFigure(const DisturbanceReport& r, const Dataset& data, bool by_stance, const std::string& path) {
  Figure fig(1000, 900, by_stance ? "Latent space by stance, kernel PCA (Fig. 3)" : "Latent space by stability with a latent-AM trajectory (Fig. 6)",
             "kernel PC 1", "kernel PC 2");
  const Eigen::MatrixXd& pts = r.map_test_points;
  if (by_stance) {
    const char* names[] = {"0: 4 down", "1: LH up", "2: 4 down", "3: LF up", "4: 4 down", "5: RH up", "6: 4 down", "7: RF up"};
    for (int stance = 0; stance < kStances; ++stance) {
      std::vector<double> x, y;
      for (long i = 0; i < pts.rows(); ++i)
        if (data.stance(r.map_test_rows[std::size_t(i)]) == stance) {
          x.push_back(pts(i, 0));
          y.push_back(pts(i, 1));
        }
      fig.scatter(x, y, palette()[std::size_t(stance)], 2.5, std::string("stance ") + names[stance], 0.6);
    }
  } else {
    for (int stable = 1; stable >= 0; --stable) {
      std::vector<double> x, y;
      for (long i = 0; i < pts.rows(); ++i)
        if (int(data.stable(r.map_test_rows[std::size_t(i)])) == stable) {
          x.push_back(pts(i, 0));
          y.push_back(pts(i, 1));
        }
      fig.scatter(x, y, stable ? render::Rgb{0, 158, 115} : render::Rgb{213, 94, 0}, 2.5, stable ? "stable" : "unstable", 0.45);
    }
    if (!r.map_latent_trails.empty()) {
      const Eigen::MatrixXd& trail = r.map_latent_trails.front();
      std::vector<double> x(trail.col(0).data(), trail.col(0).data() + trail.rows()), y(trail.col(1).data(), trail.col(1).data() + trail.rows());
      fig.line(x, y, {0, 0, 0}, 2, "latent-AM episode 0");
      fig.scatter({x.front()}, {y.front()}, {204, 0, 0}, 7, "start (unstable)");
      fig.scatter({x.back()}, {y.back()}, {0, 90, 200}, 7, "end");
    }
  }
  fig.save(path);
}
}  // namespace

void writeTradeoffFigure(const std::vector<TradeoffPoint>& points, const RobotConfig& config, const std::string& path) {
  const std::string y_label = "success (%): large dots margin 31, small 0";
  Figure by_change(900, 640, "Success against joint change (" + config.display_name + ")",
                   "median joint change from x0 (rad, 2-norm)", y_label);
  Figure by_time(900, 640, "Success against time to stable", "median time to stable (s)", y_label);
  // The legend sits top right: the x axis runs on past the data to keep it off the points.
  double max_change = 0, max_time = 0;
  for (const TradeoffPoint& p : points) max_change = std::max(max_change, p.joint_change_median_rad), max_time = std::max(max_time, p.time_to_stable_median_s);
  by_change.setXRange(0, 1.7 * std::max(max_change, 1e-3));
  by_time.setXRange(0, 1.7 * std::max(max_time, 1e-3));
  for (Figure* f : {&by_change, &by_time}) f->setYRange(0, 105);
  std::vector<std::string> methods;
  for (const TradeoffPoint& p : points)
    if (std::find(methods.begin(), methods.end(), p.method) == methods.end()) methods.push_back(p.method);
  for (std::size_t m = 0; m < methods.size(); ++m) {
    std::vector<double> change, time, s0, s31;
    for (const TradeoffPoint& p : points)
      if (p.method == methods[m] && std::isfinite(p.time_to_stable_median_s)) {
        change.push_back(p.joint_change_median_rad);
        time.push_back(p.time_to_stable_median_s);
        s0.push_back(100 * p.success_0);
        s31.push_back(100 * p.success_31);
      }
    const auto colour = palette()[m % palette().size()];
    const std::string label = methodLabel(methods[m]);
    for (auto [f, x] : {std::pair{&by_change, &change}, std::pair{&by_time, &time}}) {
      if (x->size() > 1) f->line(*x, s31, colour, 2.5, label, true);
      else f->scatter(*x, s31, colour, 9, label);
      f->scatter(*x, s0, colour, 4);
    }
  }
  render::saveSideBySide({&by_change, &by_time}, path);
}

std::vector<std::string> writeDisturbanceFigures(const DisturbanceReport& report, const Dataset& data,
                                                 const RobotConfig& config, const std::string& out_dir) {
  std::vector<std::string> files{"fig3_latent_map_stance.png", "fig4_max_joint_velocity.png", "fig5_max_joint_acceleration.png",
                                 "fig6_latent_map_stability.png"};
  latentMapFigure(report, data, true, out_dir + "/" + files[0]);
  methodDistributionFigure(report, config, false, out_dir + "/" + files[1]);
  methodDistributionFigure(report, config, true, out_dir + "/" + files[2]);
  latentMapFigure(report, data, false, out_dir + "/" + files[3]);
  return files;
}

}  // namespace lw::app
