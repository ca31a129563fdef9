// Training of the latent model (Eq. 2) and the input classifier on a dataset's train split,
// with held-out figures on its test split after every epoch. Deterministic for a seed,
// whatever the thread count (each batch is split into fixed chunks summed in order).
#pragma once
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "dataset.h"
#include "latent_model.h"

namespace lw {

// Feature standardisation with training-set statistics, stored in the model file.
struct Standardizer {
  FeatureVector mean = FeatureVector::Zero();
  FeatureVector std_dev = FeatureVector::Ones();
  FeatureVector apply(const FeatureVector& x) const { return (x - mean).cwiseQuotient(std_dev); }
  FeatureVector invert(const FeatureVector& x_std) const { return x_std.cwiseProduct(std_dev) + mean; }
};
Standardizer fitStandardizer(const Dataset& data);

struct TrainOptions {
  int epochs = 25;
  int batch = 256;
  double learning_rate = 1e-3;
  LossWeights weights;
  std::uint64_t seed = 1;
  int threads = 2;
  NetworkSizes sizes;
  std::function<void(int batch_index, int batches, const LatentLoss& running)> on_batch;
  const std::atomic<bool>* cancel = nullptr;
};

struct HeldOutMetrics {
  double recon_mse = 0;                     // standardised, mean over features
  std::array<double, 5> recon_mse_group{};  // q, p_f, tau, lambda, g
  std::array<double, 5> recon_rmse_group_si{};  // root mean square error in rad, m, N m, N, N
  double latent_stability_accuracy = 0, latent_stability_auc = 0, latent_stance_exact = 0;
  double classifier_stability_accuracy = 0, classifier_stability_auc = 0, classifier_stance_exact = 0;
  int active_units = 0;                    // mean posterior variance below 0.5
  std::vector<double> mean_posterior_variance;
};

struct EpochReport {
  int epoch = 0;
  LatentLoss train;
  ClassifierLoss train_classifier;
  HeldOutMetrics test;
  double seconds = 0;
  double samples_per_second = 0;
};

struct TrainedModel {
  NetworkSizes sizes;
  Standardizer standardizer;
  LatentModel<float> latent;
  nn::Mlp<float> classifier;
  std::uint64_t robot_config_hash = 0;
  std::string training_record;  // JSON: options, dataset seed, final held-out figures
};

TrainedModel trainModels(const Dataset& data, std::uint64_t robot_config_hash, const TrainOptions& options,
                         const std::function<void(const EpochReport&)>& on_epoch = {});
HeldOutMetrics evaluateHeldOut(const TrainedModel& model, const Dataset& data);
double rocAuc(const std::vector<double>& scores, const std::vector<int>& labels);

}  // namespace lw
