#include "geometric_input_am.h"

#include <cmath>
#include <thread>

#include "kinematics.h"
#include "static_features.h"

namespace lw {
namespace {

using MatF = nn::Matrix<float>;

void runBlock(const TrainedModel& m, const RobotModel& robot, const RobotConfig& config, const std::vector<FeatureVector>& x0,
              const std::vector<ContactSet>& contact0, const std::vector<AmTerm>& terms, const AmOptions& o, int begin, int end,
              std::vector<AmEpisode>& out) {
  const int n = end - begin;
  if (n <= 0) return;
  std::vector<FeatureVector> x(x0.begin() + begin, x0.begin() + end);
  std::vector<bool> held(std::size_t(n), false);
  const JointVector std_q = m.standardizer.std_dev.segment<kJoints>(kGroupQ);
  for (int t = 0; t <= o.ticks; ++t) {
    MatF x_std(kFeatureDim, n);
    for (int c = 0; c < n; ++c) x_std.col(c) = m.standardizer.apply(x[std::size_t(c)]).cast<float>();
    nn::MlpWorkspace<float> ws;
    const MatF outputs = nn::forward(m.classifier, x_std, ws);
    MatF d_out = MatF::Zero(outputs.rows(), n);
    bool any_active = false;
    for (int c = 0; c < n; ++c) {
      AmEpisode& e = out[std::size_t(begin + c)];
      PredictorOutputs p, grad;
      p.stability_logit = outputs(0, c);
      std::array<double, kStanceOutputs> stance{};
      for (int k = 0; k < kStanceOutputs; ++k) {
        p.stance_logits[std::size_t(k)] = outputs(1 + k, c);
        stance[std::size_t(k)] = nn::sigmoid(p.stance_logits[std::size_t(k)]);
      }
      std::vector<double> values;
      evaluateTerms(terms, p, grad, &values);
      const double p_stable = nn::sigmoid(p.stability_logit);
      e.commanded.push_back(x[std::size_t(c)]);
      e.p_stable.push_back(p_stable);
      e.stance_probability.push_back(stance);
      e.term_values.push_back(values);
      bool goals_met = true;
      for (std::size_t k = 0; k < terms.size(); ++k)
        if (terms[k].name != "stability" && values[k] > o.stop_term_value) goals_met = false;
      if (!held[std::size_t(c)] && o.stop_probability > 0 && p_stable > o.stop_probability && goals_met) {
        held[std::size_t(c)] = true;
        e.hold_tick = t;
      }
      if (held[std::size_t(c)]) continue;
      any_active = true;
      d_out(0, c) = float(grad.stability_logit);
      for (int k = 0; k < kStanceOutputs; ++k) d_out(1 + k, c) = float(grad.stance_logits[std::size_t(k)]);
    }
    if (t == o.ticks || !any_active) {
      // The rest of the episode holds its pose (the records stay one per tick).
      for (int rest = t + 1; rest <= o.ticks; ++rest)
        for (int c = 0; c < n; ++c) {
          AmEpisode& e = out[std::size_t(begin + c)];
          e.commanded.push_back(e.commanded.back());
          e.p_stable.push_back(e.p_stable.back());
          e.stance_probability.push_back(e.stance_probability.back());
          e.term_values.push_back(e.term_values.back());
        }
      break;
    }
    MatF g_std;
    nn::backward(m.classifier, ws, d_out, nullptr, &g_std);
    for (int c = 0; c < n; ++c) {
      if (held[std::size_t(c)]) continue;
      FeatureVector& xc = x[std::size_t(c)];
      // d loss / d x in SI units, then the joint angles' total derivative through the feet.
      const FeatureVector g_si = g_std.col(c).cast<double>().cwiseQuotient(m.standardizer.std_dev);
      JointVector q = xc.segment<kJoints>(kGroupQ);
      JointVector g_q = g_si.segment<kJoints>(kGroupQ);
      for (int leg = 0; leg < kLegs; ++leg) {
        Eigen::Matrix3d jacobian;
        footPosition(robot, leg, legJoints(q, leg), &jacobian);
        g_q.segment<3>(kJointsPerLeg * leg) += jacobian.transpose() * g_si.segment<3>(kGroupFeet + 3 * leg);
      }
      // The step in standardised q, as input-AM steps in standardised x.
      const JointVector g_q_std = g_q.cwiseProduct(std_q);
      JointVector step_std = JointVector::Zero();
      if (o.optimiser == AmOptimiser::PlainGd) step_std = o.step * g_q_std;
      else if (g_q_std.norm() > 0) step_std = o.step * g_q_std / g_q_std.norm();
      q -= step_std.cwiseProduct(std_q);
      xc = staticFeatures(robot, config, q, x0[std::size_t(begin + c)].segment<3>(kGroupGravity), contact0[std::size_t(begin + c)]);
    }
  }
}

}  // namespace

std::vector<AmEpisode> runGeometricInputAm(const TrainedModel& model, const RobotModel& robot, const RobotConfig& config,
                                           const std::vector<FeatureVector>& x0, const std::vector<ContactSet>& contact0,
                                           const std::vector<AmTerm>& terms, const AmOptions& options) {
  std::vector<AmEpisode> episodes(x0.size());
  for (AmEpisode& e : episodes) e.commanded.reserve(std::size_t(options.ticks) + 1);
  const int n = int(x0.size());
  const int threads = std::max(1, std::min(options.threads, n));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(runBlock, std::cref(model), std::cref(robot), std::cref(config), std::cref(x0), std::cref(contact0), std::cref(terms),
                      std::cref(options), n * t / threads, n * (t + 1) / threads, std::ref(episodes));
  runBlock(model, robot, config, x0, contact0, terms, options, 0, n / threads, episodes);
  for (auto& th : pool) th.join();
  return episodes;
}

}  // namespace lw
