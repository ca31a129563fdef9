#include "training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>

#include "worker_pool.h"

namespace lw {
namespace {
using MatF = nn::Matrix<float>;
constexpr int kChunk = 64;  // columns per gradient chunk: fixed so results do not depend on threads

struct Batch {
  MatF x, y, s;
};

Batch gatherBatch(const Dataset& data, const Standardizer& st, const std::vector<int>& rows, std::size_t begin,
                  std::size_t end) {
  const int n = int(end - begin);
  Batch b{MatF(kFeatureDim, n), MatF(1, n), MatF(kStanceOutputs, n)};
  for (int c = 0; c < n; ++c) {
    const int i = rows[begin + c];
    b.x.col(c) = st.apply(data.features(i)).cast<float>();
    b.y(0, c) = float(data.row(i)[kColStable]);
    for (int k = 0; k < kStanceOutputs; ++k) b.s(k, c) = float(data.row(i)[kColStanceBits + k]);
  }
  return b;
}

// fn(i) for i in [0, count), strided over the pool's threads (the same split every batch).
template <typename Fn>
void parallelFor(WorkerPool& pool, int count, Fn fn) {
  const int threads = pool.threads();
  pool.run([&](int t) {
    for (int i = t; i < count; i += threads) fn(i);
  });
}

std::string trainingRecord(const TrainOptions& o, const Dataset& data, const HeldOutMetrics& m, int epochs_done) {
  nlohmann::json j;
  j["epochs"] = epochs_done;
  j["batch"] = o.batch;
  j["learning_rate"] = o.learning_rate;
  j["beta"] = o.weights.beta;
  j["mu1"] = o.weights.mu1;
  j["mu2"] = o.weights.mu2;
  j["seed"] = o.seed;
  j["latent"] = o.sizes.latent;
  j["dataset_seed"] = data.seed;
  j["dataset_rows"] = data.rows;
  j["held_out"] = {{"recon_mse", m.recon_mse},
                   {"recon_mse_group", m.recon_mse_group},
                   {"latent_stability_accuracy", m.latent_stability_accuracy},
                   {"latent_stability_auc", m.latent_stability_auc},
                   {"latent_stance_exact", m.latent_stance_exact},
                   {"classifier_stability_accuracy", m.classifier_stability_accuracy},
                   {"classifier_stability_auc", m.classifier_stability_auc},
                   {"classifier_stance_exact", m.classifier_stance_exact},
                   {"active_units", m.active_units}};
  return j.dump();
}
}  // namespace

Standardizer fitStandardizer(const Dataset& data) {
  Standardizer st;
  Eigen::Matrix<double, kFeatureDim, 1> sum = FeatureVector::Zero(), sq = FeatureVector::Zero();
  int n = 0;
  for (int i = 0; i < data.rows; ++i) {
    if (data.isTest(i)) continue;
    const FeatureVector x = data.features(i);
    sum += x;
    sq += x.cwiseProduct(x);
    ++n;
  }
  if (n == 0) throw DatasetError("the dataset has no training rows");
  st.mean = sum / n;
  const FeatureVector var = (sq / n - st.mean.cwiseProduct(st.mean)).cwiseMax(0.0);
  // A feature that never varies keeps unit scale rather than dividing by zero.
  st.std_dev = var.cwiseSqrt().unaryExpr([](double s) { return s > 1e-9 ? s : 1.0; });
  return st;
}

double rocAuc(const std::vector<double>& scores, const std::vector<int>& labels) {
  std::vector<int> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return scores[a] < scores[b]; });
  double rank_sum = 0;
  long positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double mid_rank = 0.5 * double(i + j + 1);  // 1-based average rank of the tie group
    for (std::size_t k = i; k < j; ++k)
      if (labels[order[k]]) {
        rank_sum += mid_rank;
        ++positives;
      }
    i = j;
  }
  const long negatives = long(scores.size()) - positives;
  if (positives == 0 || negatives == 0) return 0.5;
  return (rank_sum - 0.5 * double(positives) * double(positives + 1)) / (double(positives) * double(negatives));
}

HeldOutMetrics evaluateHeldOut(const TrainedModel& model, const Dataset& data) {
  std::vector<int> rows;
  for (int i = 0; i < data.rows; ++i)
    if (data.isTest(i)) rows.push_back(i);
  HeldOutMetrics m;
  if (rows.empty()) return m;
  const int latent = model.latent.latent();
  std::vector<double> latent_scores, classifier_scores;
  std::vector<int> labels;
  long latent_correct = 0, classifier_correct = 0, latent_stance_ok = 0, classifier_stance_ok = 0;
  Eigen::VectorXd variance_sum = Eigen::VectorXd::Zero(latent);
  constexpr std::array<int, 6> group_start{kGroupQ, kGroupFeet, kGroupTau, kGroupLambda, kGroupGravity, kFeatureDim};
  std::array<double, 5> group_sq{}, group_sq_si{};
  double total_sq = 0;
  for (std::size_t begin = 0; begin < rows.size(); begin += 1024) {
    const std::size_t end = std::min(rows.size(), begin + 1024);
    Batch b = gatherBatch(data, model.standardizer, rows, begin, end);
    nn::MlpWorkspace<float> ws;
    const MatF enc = nn::forward(model.latent.encoder, b.x, ws);
    const MatF mean = enc.topRows(latent);
    variance_sum += enc.bottomRows(latent).array().exp().matrix().cast<double>().rowwise().sum();
    const MatF recon = decode(model.latent, mean);
    const MatF stab = predictorLogits(model.latent.stability, mean);
    const MatF stance = predictorLogits(model.latent.stance, mean);
    const MatF cls = predictorLogits(model.classifier, b.x);
    for (int c = 0; c < int(b.x.cols()); ++c) {
      const int y = b.y(0, c) > 0.5f;
      labels.push_back(y);
      latent_scores.push_back(stab(0, c));
      classifier_scores.push_back(cls(0, c));
      latent_correct += (stab(0, c) > 0) == bool(y);
      classifier_correct += (cls(0, c) > 0) == bool(y);
      bool latent_ok = true, classifier_ok = true;
      for (int k = 0; k < kStanceOutputs; ++k) {
        const bool bit = b.s(k, c) > 0.5f;
        latent_ok &= (stance(k, c) > 0) == bit;
        classifier_ok &= (cls(1 + k, c) > 0) == bit;
      }
      latent_stance_ok += latent_ok;
      classifier_stance_ok += classifier_ok;
      for (int g = 0; g < 5; ++g)
        for (int f = group_start[g]; f < group_start[g + 1]; ++f) {
          const double d = double(recon(f, c)) - double(b.x(f, c));
          group_sq[g] += d * d;
          group_sq_si[g] += d * d * model.standardizer.std_dev[f] * model.standardizer.std_dev[f];
          total_sq += d * d;
        }
    }
  }
  const double n = double(rows.size());
  m.recon_mse = total_sq / (n * kFeatureDim);
  for (int g = 0; g < 5; ++g) {
    const double width = group_start[g + 1] - group_start[g];
    m.recon_mse_group[g] = group_sq[g] / (n * width);
    m.recon_rmse_group_si[g] = std::sqrt(group_sq_si[g] / (n * width));
  }
  m.latent_stability_accuracy = latent_correct / n;
  m.classifier_stability_accuracy = classifier_correct / n;
  m.latent_stance_exact = latent_stance_ok / n;
  m.classifier_stance_exact = classifier_stance_ok / n;
  m.latent_stability_auc = rocAuc(latent_scores, labels);
  m.classifier_stability_auc = rocAuc(classifier_scores, labels);
  for (int u = 0; u < latent; ++u) {
    m.mean_posterior_variance.push_back(variance_sum[u] / n);
    m.active_units += variance_sum[u] / n < 0.5;
  }
  return m;
}

namespace {
// to += w * from, term by term (w = 1 is exact: the sums are as if written out).
void accumulateLoss(LatentLoss& to, const LatentLoss& from, double w) {
  to.total += w * from.total;
  to.mse += w * from.mse;
  to.kl += w * from.kl;
  to.bce_stability += w * from.bce_stability;
  to.bce_stance += w * from.bce_stance;
}
void accumulateLoss(ClassifierLoss& to, const ClassifierLoss& from, double w) {
  to.total += w * from.total;
  to.bce_stability += w * from.bce_stability;
  to.bce_stance += w * from.bce_stance;
}

// The VAE's epsilon for one batch, seeded by the training seed, the epoch and the batch.
MatF reparameterisationNoise(std::uint64_t seed, int epoch, int batch, int latent, int n) {
  Rng noise_rng(splitmix64(seed ^ (std::uint64_t(epoch) << 32) ^ std::uint64_t(batch)));
  MatF eps(latent, n);
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < latent; ++r) eps(r, c) = float(noise_rng.normal());
  return eps;
}

std::vector<int> trainingRows(const Dataset& data) {
  std::vector<int> rows;
  for (int i = 0; i < data.rows; ++i)
    if (!data.isTest(i)) rows.push_back(i);
  if (rows.empty()) throw DatasetError("the dataset has no training rows");
  return rows;
}

// One Adam per network: the VAE's encoder and decoder, the two predictors, the input classifier.
struct Optimisers {
  nn::Adam<float> encoder, decoder, stability, stance, classifier;
  Optimisers(const TrainedModel& m, double lr)
      : encoder(m.latent.encoder, lr), decoder(m.latent.decoder, lr), stability(m.latent.stability, lr), stance(m.latent.stance, lr),
        classifier(m.classifier, lr) {}
  void step(TrainedModel& m, const LatentModelGradient<float>& g, const nn::MlpGradient<float>& g_classifier) {
    encoder.step(m.latent.encoder, g.encoder);
    decoder.step(m.latent.decoder, g.decoder);
    stability.step(m.latent.stability, g.stability);
    stance.step(m.latent.stance, g.stance);
    classifier.step(m.classifier, g_classifier);
  }
};
}  // namespace

TrainedModel trainModels(const Dataset& data, std::uint64_t robot_config_hash, const TrainOptions& o,
                         const std::function<void(const EpochReport&)>& on_epoch) {
  if (o.epochs < 1 || o.batch < 1) throw std::invalid_argument("epochs and batch must be at least 1");
  TrainedModel model;
  model.sizes = o.sizes;
  model.robot_config_hash = robot_config_hash;
  model.standardizer = fitStandardizer(data);
  Rng init_rng(splitmix64(o.seed ^ 0x1a7e47ull));
  model.latent = makeLatentModel<float>(o.sizes, init_rng);
  model.classifier = makeInputClassifier<float>(o.sizes, init_rng);

  std::vector<int> train_rows = trainingRows(data);
  Optimisers adam(model, o.learning_rate);
  const int max_chunks = (o.batch + kChunk - 1) / kChunk;
  std::vector<LatentModelGradient<float>> chunk_grads(max_chunks, LatentModelGradient<float>(model.latent));
  std::vector<nn::MlpGradient<float>> chunk_cls(max_chunks, nn::MlpGradient<float>(model.classifier));
  std::vector<LatentLoss> chunk_loss(max_chunks);
  std::vector<ClassifierLoss> chunk_cls_loss(max_chunks);
  LatentModelGradient<float> grad(model.latent);
  nn::MlpGradient<float> grad_cls(model.classifier);
  const int latent = o.sizes.latent;
  const int batches = int((train_rows.size() + o.batch - 1) / o.batch);
  HeldOutMetrics last;
  int epochs_done = 0;
  WorkerPool pool(o.threads);

  for (int epoch = 1; epoch <= o.epochs; ++epoch) {
    const auto start = std::chrono::steady_clock::now();
    Rng shuffle_rng(splitmix64(o.seed * 1000003ull + std::uint64_t(epoch)));
    for (int i = int(train_rows.size()) - 1; i > 0; --i) std::swap(train_rows[i], train_rows[shuffle_rng.index(i + 1)]);
    EpochReport report;
    report.epoch = epoch;
    for (int bi = 0; bi < batches; ++bi) {
      if (o.cancel && *o.cancel) throw std::runtime_error("interrupted: training stopped in epoch " + std::to_string(epoch));
      const std::size_t begin = std::size_t(bi) * o.batch, end = std::min(train_rows.size(), begin + o.batch);
      Batch b = gatherBatch(data, model.standardizer, train_rows, begin, end);
      const int n = int(end - begin);
      const MatF eps = reparameterisationNoise(o.seed, epoch, bi, latent, n);
      const int chunks = (n + kChunk - 1) / kChunk;
      parallelFor(pool, chunks, [&](int c) {
        const int c0 = c * kChunk, cn = std::min(kChunk, n - c0);
        chunk_grads[c].setZero();
        chunk_cls[c].setZero();
        chunk_loss[c] = latentModelLoss<float>(model.latent, b.x.middleCols(c0, cn), b.y.middleCols(c0, cn),
                                               b.s.middleCols(c0, cn), eps.middleCols(c0, cn), o.weights, n, &chunk_grads[c]);
        chunk_cls_loss[c] = inputClassifierLoss<float>(model.classifier, b.x.middleCols(c0, cn), b.y.middleCols(c0, cn),
                                                       b.s.middleCols(c0, cn), n, &chunk_cls[c]);
      });
      grad.setZero();
      grad_cls.setZero();
      LatentLoss batch_loss;
      ClassifierLoss batch_cls;
      for (int c = 0; c < chunks; ++c) {
        grad += chunk_grads[c];
        grad_cls += chunk_cls[c];
        accumulateLoss(batch_loss, chunk_loss[c], 1.0);
        accumulateLoss(batch_cls, chunk_cls_loss[c], 1.0);
      }
      adam.step(model, grad, grad_cls);
      const double w = double(n) / double(train_rows.size());
      accumulateLoss(report.train, batch_loss, w);
      accumulateLoss(report.train_classifier, batch_cls, w);
      if (!std::isfinite(batch_loss.total) || !std::isfinite(batch_cls.total))
        throw std::runtime_error("training diverged (loss is not finite) in epoch " + std::to_string(epoch) +
                                 "; lower --lr");
      if (o.on_batch) o.on_batch(bi + 1, batches, batch_loss);
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.samples_per_second = double(train_rows.size()) / std::max(report.seconds, 1e-9);
    report.test = evaluateHeldOut(model, data);
    last = report.test;
    epochs_done = epoch;
    if (on_epoch) on_epoch(report);
  }
  model.training_record = trainingRecord(o, data, last, epochs_done);
  return model;
}

}  // namespace lw
