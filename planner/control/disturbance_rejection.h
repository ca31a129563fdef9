// The disturbance-rejection experiment of the paper (IV-C): unstable test configurations
// driven to stability by latent-AM and input-AM, beside the stance-prototype baseline,
// judged by am_evaluation.h, with the latent variance analysis and the kernel-PCA map.
// Returns typed results; results.json, the Markdown tables and the paper's own Table I are the
// app's (app/common/disturbance_report.h, assets/paper/table_one.json).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "am_evaluation.h"
#include "dataset.h"
#include "kernel_pca.h"

namespace lw {

// The stop threshold of the experiment (`latentwalk evaluate`, `reproduce`): hold once p_stable
// exceeds it. docs/method.md's 0.999 gave latent-AM 94.1 +- 4.7 % at margin 31 % over five training
// seeds; 0.9999 gives 97.2 +- 2.8 % at 0.06 rad more joint change (docs/experiments.md,
// "Research-grade evaluation"). The studio's live AM keeps AmOptions' own default.
inline constexpr double kEvaluationStopProbability = 0.9999;
inline AmOptions evaluationAmOptions() {
  AmOptions o;
  o.stop_probability = kEvaluationStopProbability;
  return o;
}

struct DisturbanceOptions {
  int episodes = 1000;
  std::uint64_t seed = 1;
  AmOptions am = evaluationAmOptions();  // am.ticks is the number of steps
  AmOptions input_am = evaluationAmOptions();
  int kpca_landmarks = 2000;
  bool keep_trajectories = true;
  // The baselines a reviewer asks for (the Research-grade evaluation issue): the stance
  // prototype and the nearest stable training pose reached at the paper's 12 rad/s
  // (kPaperVelocityLimit, whatever the robot's own limit), and input-AM on the joint angles.
  bool reviewer_baselines = true;
};

// The stop thresholds of the trade-off curve (the five).
inline const std::vector<double> kTradeoffStops{0.95, 0.99, 0.999, 0.9999, 0.99999};

// A method's place on the trade-off curve at one stop threshold.
struct TradeoffPoint {
  std::string method;
  double stop_probability = 0;  // < 0: the method has no threshold (the motion baselines)
  double success_0 = 0, success_31 = 0;
  double joint_change_median_rad = 0;
  double time_to_stable_median_s = 0;  // NaN when no episode ended stable (null in JSON)
};

struct MethodRun {
  std::string name;
  std::vector<std::vector<FeatureVector>> trajectories;  // commanded states per episode
  std::vector<std::vector<double>> p_stable;             // the method's own prediction per tick
  std::vector<EpisodeOutcome> outcomes;
  double seconds = 0;
  double tick_hz = 200.0;  // of the trajectories
};

struct DisturbanceReport {
  std::vector<int> episode_rows;  // dataset rows of the unstable starts
  MethodRun latent_am, input_am, stance_prototype;
  MethodRun stance_prototype_limited, nearest_stable, input_am_geometric;  // empty without reviewer_baselines
  std::vector<double> posterior_variance;  // mean over the test split, per latent unit
  std::vector<double> latent_motion;       // mean |z_final - z0| per unit (latent-AM)
  double motion_fraction_in_active_units = 0;
  KernelPcaMap map;
  Eigen::MatrixXd map_test_points;  // test-split latents projected (rows)
  std::vector<int> map_test_rows;
  std::vector<Eigen::MatrixXd> map_latent_trails;  // first few latent-AM episodes on the map
};

// The episodes' dataset rows: options.episodes unstable test rows drawn with options.seed,
// in row order. Throws std::invalid_argument when the test split holds fewer.
std::vector<int> pickEpisodeRows(const Dataset& data, const DisturbanceOptions& options);

// Throws std::invalid_argument when the test split holds fewer unstable rows than asked.
DisturbanceReport runDisturbanceRejection(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config,
                                          const Dataset& data, const DisturbanceOptions& options,
                                          const std::function<void(const std::string&)>& stage = {});

// The open-loop methods of the disturbance-rejection experiment, in the tables' order, with
// their column titles: the one list the reports and `reproduce` read.
struct DisturbanceMethod {
  const char* name;   // results.json's key
  const char* title;  // the tables' column
};
const std::vector<DisturbanceMethod>& disturbanceMethods();

// Every method run, in the tables' order (the reviewer baselines only where they ran).
std::vector<const MethodRun*> methodRuns(const DisturbanceReport& report);

// Success at margins 0 and 31 %, median joint change and median time to stable of every AM
// method at each stop threshold (latent-AM, input-AM, geometric input-AM), beside the motion
// baselines' single points, on the report's episodes.
std::vector<TradeoffPoint> tradeoffCurve(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config,
                                         const Dataset& data, const DisturbanceOptions& options, const std::vector<double>& stops,
                                         const DisturbanceReport& report);

// A method's figures over its episodes: proportions with their Wilson intervals, medians over
// the episodes (results.json's record of the method, written by the app).
struct MethodSummary {
  std::array<WilsonInterval, kSuccessMargins.size()> success_by_margin{};  // kSuccessMarginNames' order
  WilsonInterval success_lp, success_predicted_contacts, kin_feasible, within_joint_limits, collision_free;
  WilsonInterval dyn_feasible;          // at the robot's feasibility limit (velocity_limit_paper)
  WilsonInterval dyn_feasible_urdf;     // at the URDF's limit
  WilsonInterval dyn_feasible_12;       // at the paper's own 12 rad/s, whatever the robot's
  WilsonInterval success_and_feasible;  // margin 0, kinematically and dynamically feasible
  double max_joint_velocity_median = 0, max_joint_velocity_max = 0, max_joint_acceleration_median = 0;  // rad/s, rad/s^2
  double joint_change_median_rad = 0;
  // Over the episodes that end inside the support polygon (margin 0); none: no value.
  std::optional<double> time_to_stable_median_s;
  std::size_t time_to_stable_episodes = 0;
  double com_shift_median = 0, stance_foot_drift_median = 0;  // m
  double held_fraction = 0, hold_tick_median = 0;
  std::size_t episodes = 0;
  double seconds = 0;
};
MethodSummary summariseMethod(const MethodRun& run, const RobotConfig& config);

}  // namespace lw
