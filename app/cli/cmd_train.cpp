// `latentwalk train`: the VAE with its stability and stance predictors (Eq. 2) and the
// input-space classifier, on a dataset's train split; one model file and a CSV log beside it.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "atomic_file.h"
#include "commands.h"
#include "interrupt.h"
#include "model_file.h"
#include "model_setup.h"
#include "progress_bar.h"
#include "robot_setup.h"

namespace lw::app {
namespace {

struct TrainCliOptions {
  RobotOptions robot;
  std::string data = "out/dataset.lwds";
  std::string out = "out/model.lwmodel";
  TrainOptions train;
};

std::string logPathFor(const std::string& model_path) {
  std::filesystem::path p(model_path);
  return (p.parent_path() / (p.stem().string() + ".train_log.csv")).string();
}

std::string logCsv(const std::vector<EpochReport>& log) {
  std::ostringstream s;
  s << "epoch,seconds,samples_per_s,train_total,train_mse,train_kl,train_bce_stability,train_bce_stance,"
       "train_classifier_bce,test_recon_mse,test_mse_q,test_mse_pf,test_mse_tau,test_mse_lambda,test_mse_g,"
       "test_latent_stability_acc,test_latent_stability_auc,test_latent_stance_exact,test_classifier_stability_acc,"
       "test_classifier_stability_auc,test_classifier_stance_exact,active_units\n";
  s.precision(6);
  for (const EpochReport& r : log) {
    s << r.epoch << ',' << r.seconds << ',' << r.samples_per_second << ',' << r.train.total << ',' << r.train.mse << ','
      << r.train.kl << ',' << r.train.bce_stability << ',' << r.train.bce_stance << ',' << r.train_classifier.total << ','
      << r.test.recon_mse;
    for (double g : r.test.recon_mse_group) s << ',' << g;
    s << ',' << r.test.latent_stability_accuracy << ',' << r.test.latent_stability_auc << ',' << r.test.latent_stance_exact
      << ',' << r.test.classifier_stability_accuracy << ',' << r.test.classifier_stability_auc << ','
      << r.test.classifier_stance_exact << ',' << r.test.active_units << '\n';
  }
  return s.str();
}

void runTrain(TrainCliOptions& o) {
  LoadedRobot robot = loadRobot(o.robot);
  Dataset data = loadDatasetFor(o.data, robot.config);
  ensureDirectory(std::filesystem::path(o.out).parent_path().string());
  int train_rows = 0;
  for (int i = 0; i < data.rows; ++i) train_rows += !data.isTest(i);
  std::printf("Training on %s: %d train / %d test samples; beta %.3g, mu1 %.3g, mu2 %.3g, lr %.3g, batch %d, %d epochs, "
              "seed %llu, %d threads\n",
              o.data.c_str(), train_rows, data.rows - train_rows, o.train.weights.beta, o.train.weights.mu1,
              o.train.weights.mu2, o.train.learning_rate, o.train.batch, o.train.epochs,
              (unsigned long long)o.train.seed, o.train.threads);
  std::fflush(stdout);
  std::vector<EpochReport> log;
  std::unique_ptr<ProgressBar> bar;
  int epoch_shown = 1;
  o.train.cancel = &interruptRequested();
  o.train.on_batch = [&](int done, int batches, const LatentLoss& loss) {
    if (!bar) bar = std::make_unique<ProgressBar>("epoch " + std::to_string(epoch_shown) + "/" + std::to_string(o.train.epochs), batches, "batches");
    char status[128];
    std::snprintf(status, sizeof status, "loss %.4f (mse %.4f kl %.2f bce %.4f/%.4f)", loss.total, loss.mse, loss.kl,
                  loss.bce_stability, loss.bce_stance);
    bar->update(done, status);
  };
  const std::string log_path = logPathFor(o.out);
  TrainedModel model = trainModels(data, robot.config.hash, o.train, [&](const EpochReport& r) {
    if (bar) bar->finish();
    bar.reset();
    ++epoch_shown;
    log.push_back(r);
    std::printf("epoch %2d  %.1fs  train loss %.4f | held-out: recon MSE %.4f, stability acc %.2f%% (AUC %.4f) / "
                "classifier %.2f%% (AUC %.4f), stance exact %.2f%% / %.2f%%, active units %d\n",
                r.epoch, r.seconds, r.train.total, r.test.recon_mse, 100 * r.test.latent_stability_accuracy,
                r.test.latent_stability_auc, 100 * r.test.classifier_stability_accuracy, r.test.classifier_stability_auc,
                100 * r.test.latent_stance_exact, 100 * r.test.classifier_stance_exact, r.test.active_units);
    std::fflush(stdout);
    writeFileAtomically(log_path, [&](std::ostream& s) { s << logCsv(log); }, false);
  });
  writeModel(o.out, model);
  const HeldOutMetrics& m = log.back().test;
  double total_seconds = 0;
  for (const auto& r : log) total_seconds += r.seconds;
  std::printf("\nModel: %s (log %s)\n", o.out.c_str(), log_path.c_str());
  std::printf("  training time %.1f s; held-out reconstruction MSE (standardised) q %.4f, p_f %.4f, tau %.4f, lambda %.4f, g %.4f\n",
              total_seconds, m.recon_mse_group[0], m.recon_mse_group[1], m.recon_mse_group[2], m.recon_mse_group[3],
              m.recon_mse_group[4]);
  std::printf("  held-out RMSE in units: q %.3f rad, p_f %.4f m, tau %.2f N m, lambda %.2f N, g %.2f N\n",
              m.recon_rmse_group_si[0], m.recon_rmse_group_si[1], m.recon_rmse_group_si[2], m.recon_rmse_group_si[3],
              m.recon_rmse_group_si[4]);
  std::printf("  active latent units (mean posterior variance < 0.5): %d of %d\n", m.active_units, model.sizes.latent);
}

}  // namespace

void addTrainCommand(CLI::App& app) {
  auto o = std::make_shared<TrainCliOptions>();
  CLI::App* cmd = app.add_subcommand("train", "Train the VAE with stability and stance predictors, and the input classifier");
  cmd->add_option("--data", o->data, "Dataset from `latentwalk generate`")->capture_default_str();
  cmd->add_option("--out", o->out, "Model file to write (a .train_log.csv goes beside it)")->capture_default_str();
  cmd->add_option("--epochs", o->train.epochs, "Passes over the train split")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--batch", o->train.batch, "Mini-batch size")->capture_default_str()->check(CLI::Range(1, 65536));
  cmd->add_option("--lr", o->train.learning_rate, "Adam learning rate")->capture_default_str()->check(CLI::Range(1e-7, 1.0));
  cmd->add_option("--beta", o->train.weights.beta, "KL weight beta of Eq. 2")->capture_default_str()->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--mu1", o->train.weights.mu1, "Stability BCE weight mu1")->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--mu2", o->train.weights.mu2, "Stance BCE weight mu2")->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  cmd->add_option("--seed", o->train.seed, "Seed of initialisation, shuffling and noise")->capture_default_str();
  cmd->add_option("--threads", o->train.threads, "Worker threads (results do not depend on it)")->capture_default_str()->check(CLI::Range(1, 256));
  o->robot.addFlags(*cmd);
  cmd->callback([o] { runTrain(*o); });
}

}  // namespace lw::app
