// The disturbance-rejection experiment of the paper (IV-C): unstable test configurations
// driven to stability by latent-AM and input-AM, beside the stance-prototype baseline,
// judged by am_evaluation.h, with the latent variance analysis and the kernel-PCA map.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "am_evaluation.h"
#include "dataset.h"
#include "kernel_pca.h"

namespace lw {

struct DisturbanceOptions {
  int episodes = 1000;
  std::uint64_t seed = 1;
  AmOptions am;  // am.ticks is the number of steps
  AmOptions input_am;
  int kpca_landmarks = 2000;
  bool keep_trajectories = true;
};

struct MethodRun {
  std::string name;
  std::vector<std::vector<FeatureVector>> trajectories;  // commanded states per episode
  std::vector<std::vector<double>> p_stable;             // the method's own prediction per tick
  std::vector<EpisodeOutcome> outcomes;
  double seconds = 0;
};

struct DisturbanceReport {
  std::vector<int> episode_rows;  // dataset rows of the unstable starts
  MethodRun latent_am, input_am, stance_prototype;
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

nlohmann::json summariseMethod(const MethodRun& run, const RobotConfig& config);
nlohmann::json disturbanceResults(const DisturbanceReport& report, const RobotConfig& config);
// Our Table I beside the paper's, with intervals, plus feasibility rows.
std::string tableOneMarkdown(const nlohmann::json& results);

}  // namespace lw
