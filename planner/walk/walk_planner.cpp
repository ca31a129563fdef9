#include "walk_planner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>


namespace lw {
namespace {
using MatF = nn::Matrix<float>;
}  // namespace

std::vector<WalkTermSeries> lossTermSeries(const WalkPlan& plan) {
  std::vector<WalkTermSeries> out;
  for (const auto& window : plan.loss_terms_per_window)
    for (std::size_t i = 0; i < window.size(); ++i) {
      if (out.size() <= i) out.push_back({window[i].name, {}});
      out[i].per_window.push_back(window[i].value);
    }
  return out;
}

std::string lossTermsJson(const WalkPlan& plan) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& series : lossTermSeries(plan)) j[series.name] = series.per_window;
  return j.dump();
}

std::vector<WalkTermSeries> readLossTerms(const std::string& path) {
  std::ifstream in(path);
  if (!in) return {};
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("loss_terms") || !j["loss_terms"].is_object()) return {};
  std::vector<WalkTermSeries> out;
  for (const auto& [name, values] : j["loss_terms"].items()) {
    if (!values.is_array()) continue;
    WalkTermSeries series{name, {}};
    for (const auto& v : values)
      if (v.is_number()) series.per_window.push_back(v.get<double>());
    out.push_back(std::move(series));
  }
  // In the order the terms are summed (metrics.json sorts its keys); unknown names after them.
  std::vector<std::string> order;
  for (const WalkTerm& term : walkTerms(WalkOptions{})) order.push_back(term.name);
  auto rank = [&](const WalkTermSeries& s) { return std::size_t(std::find(order.begin(), order.end(), s.name) - order.begin()); };
  std::stable_sort(out.begin(), out.end(), [&](const WalkTermSeries& a, const WalkTermSeries& b) { return rank(a) < rank(b); });
  return out;
}

std::string walkRobotName(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("robot") || !j["robot"].is_string()) return "";
  return j["robot"].get<std::string>();
}

FeatureVector walkStartPose(const Dataset& data) {
  FeatureVector sum = FeatureVector::Zero();
  int n = 0;
  for (int i = 0; i < data.rows; ++i)
    if (!data.isTest(i) && data.stable(i) && data.stance(i) == 0) {
      sum += data.features(i);
      ++n;
    }
  if (n == 0) throw DatasetError("the dataset has no stable stance-0 training rows to start a walk from");
  return sum / n;
}

namespace {
// The decoder's and predictors' outputs for every tick of Z, column blocks in parallel.
struct WindowForward {
  MatF x, stability, stance;
};

using BlockFn = std::function<void(int block, int first_column, int columns)>;
void forEachColumnBlock(WalkWorkspace& ws, int n, const BlockFn& fn) {
  const int blocks = std::max(1, std::min(ws.pool.threads(), n / 32 + 1));
  ws.pool.run([&](int b) {
    if (b >= blocks) return;
    const int c0 = n * b / blocks, c1 = n * (b + 1) / blocks;
    if (c1 > c0) fn(b, c0, c1 - c0);
  });
}

// The ticks a window's Z is decoded at (WalkOptions::knot_ticks: every k-th and the last) and,
// per tick, the knot before it and the weight of the knot after it in the linear interpolation.
struct KnotMap {
  std::vector<int> knots, left;
  std::vector<float> weight;
};
std::optional<KnotMap> knotMap(int n, int k) {
  if (k <= 1 || n < 2) return std::nullopt;
  KnotMap m;
  for (int t = 0; t < n; t += k) m.knots.push_back(t);
  if (m.knots.back() != n - 1) m.knots.push_back(n - 1);
  const int segments = int(m.knots.size()) - 1;
  for (int t = 0; t < n; ++t) {
    const int j = std::min(t / k, segments - 1), a = m.knots[std::size_t(j)], b = m.knots[std::size_t(j + 1)];
    m.left.push_back(j);
    m.weight.push_back(float(t - a) / float(b - a));
  }
  return m;
}
// Knot values (rows x knots) at every tick, and a per-tick gradient back onto the knots.
MatF atEveryTick(const KnotMap& m, const MatF& at_knots) {
  MatF out(at_knots.rows(), Eigen::Index(m.left.size()));
  for (std::size_t t = 0; t < m.left.size(); ++t) {
    const Eigen::Index j = m.left[t];
    out.col(Eigen::Index(t)) = (1.0f - m.weight[t]) * at_knots.col(j) + m.weight[t] * at_knots.col(j + 1);
  }
  return out;
}
MatF ontoKnots(const KnotMap& m, const MatF& per_tick) {
  MatF out = MatF::Zero(per_tick.rows(), Eigen::Index(m.knots.size()));
  for (std::size_t t = 0; t < m.left.size(); ++t) {
    const Eigen::Index j = m.left[t];
    out.col(j) += (1.0f - m.weight[t]) * per_tick.col(Eigen::Index(t));
    out.col(j + 1) += m.weight[t] * per_tick.col(Eigen::Index(t));
  }
  return out;
}

WindowForward forwardColumns(const TrainedModel& model, const MatF& z, WalkWorkspace& ws) {
  const int n = int(z.cols());
  WindowForward f{MatF(kFeatureDim, n), MatF(1, n), MatF(kStanceOutputs, n)};
  forEachColumnBlock(ws, n, [&](int b, int c0, int cols) {
    const MatF zb = z.middleCols(c0, cols);
    f.x.middleCols(c0, cols) = nn::forward(model.latent.decoder, zb, ws.decoder[std::size_t(b)]);
    f.stability.middleCols(c0, cols) = nn::forward(model.latent.stability, zb, ws.stability[std::size_t(b)]);
    f.stance.middleCols(c0, cols) = nn::forward(model.latent.stance, zb, ws.stance[std::size_t(b)]);
  });
  return f;
}

// Every tick's decoded state and logits: Z decoded at each tick, or at the knots and interpolated.
WindowForward forwardWindow(const TrainedModel& model, const MatF& z, WalkWorkspace& ws, const std::optional<KnotMap>& knots) {
  if (!knots) return forwardColumns(model, z, ws);
  MatF z_knots(z.rows(), Eigen::Index(knots->knots.size()));
  for (std::size_t j = 0; j < knots->knots.size(); ++j) z_knots.col(Eigen::Index(j)) = z.col(knots->knots[j]);
  const WindowForward f = forwardColumns(model, z_knots, ws);
  return {atEveryTick(*knots, f.x), atEveryTick(*knots, f.stability), atEveryTick(*knots, f.stance)};
}

// The window the terms read: q and the gravity direction in SI units, the predictors' logits.
WalkWindowInputs windowInputs(const Standardizer& st, const WindowForward& f, const JointVector& q_before_1,
                              const JointVector& q_before_2, const WalkSchedule& schedule) {
  const int n = int(f.x.cols());
  WalkWindowInputs in;
  in.schedule = schedule;
  in.q_before_1 = q_before_1;
  in.q_before_2 = q_before_2;
  in.q.resize(std::size_t(n));
  in.up.resize(std::size_t(n));
  in.stability_logit.resize(std::size_t(n));
  in.stance_logits.resize(std::size_t(n));
  for (int t = 0; t < n; ++t) {
    in.q[std::size_t(t)] = f.x.col(t).head<kJoints>().cast<double>().cwiseProduct(st.std_dev.head<kJoints>()) + st.mean.head<kJoints>();
    in.up[std::size_t(t)] = -(f.x.col(t).segment<3>(kGroupGravity).cast<double>().cwiseProduct(st.std_dev.segment<3>(kGroupGravity)) +
                              st.mean.segment<3>(kGroupGravity))
                                 .normalized();
    in.stability_logit[std::size_t(t)] = double(f.stability(0, t));
    for (int k = 0; k < kStanceOutputs; ++k) in.stance_logits[std::size_t(t)][std::size_t(k)] = double(f.stance(k, t));
  }
  return in;
}

// Back through the networks: the terms' gradient with respect to q and the logits onto Z (onto
// its knots, the other columns' gradient 0, when it was decoded at knots).
void backwardWindow(const TrainedModel& model, const Standardizer& st, const WalkGradient& g, WalkWorkspace& ws, MatF& grad_z, int latent,
                    const std::optional<KnotMap>& knots) {
  const int n = int(g.q.size());
  MatF d_x = MatF::Zero(kFeatureDim, n), d_stab(1, n), d_stance(kStanceOutputs, n);
  for (int t = 0; t < n; ++t) {
    d_x.col(t).head<kJoints>() = g.q[std::size_t(t)].cwiseProduct(st.std_dev.head<kJoints>()).cast<float>();
    d_stab(0, t) = float(g.stability_logit[std::size_t(t)]);
    for (int k = 0; k < kStanceOutputs; ++k) d_stance(k, t) = float(g.stance_logits[std::size_t(t)][std::size_t(k)]);
  }
  if (knots) {
    d_x = ontoKnots(*knots, d_x);
    d_stab = ontoKnots(*knots, d_stab);
    d_stance = ontoKnots(*knots, d_stance);
  }
  const int columns = int(d_x.cols());
  MatF at_knots;
  MatF& grad = knots ? at_knots : grad_z;
  grad.resize(latent, columns);
  forEachColumnBlock(ws, columns, [&](int b, int c0, int cols) {
    MatF g_dec, g_stab, g_stance;
    nn::backward(model.latent.decoder, ws.decoder[std::size_t(b)], MatF(d_x.middleCols(c0, cols)), nullptr, &g_dec);
    nn::backward(model.latent.stability, ws.stability[std::size_t(b)], MatF(d_stab.middleCols(c0, cols)), nullptr, &g_stab);
    nn::backward(model.latent.stance, ws.stance[std::size_t(b)], MatF(d_stance.middleCols(c0, cols)), nullptr, &g_stance);
    grad.middleCols(c0, cols) = g_dec + g_stab + g_stance;
  });
  if (!knots) return;
  grad_z = MatF::Zero(latent, n);
  for (std::size_t j = 0; j < knots->knots.size(); ++j) grad_z.col(knots->knots[j]) = grad.col(Eigen::Index(j));
}
}  // namespace

double walkWindowLoss(const TrainedModel& model, const RobotModel& robot, const MatF& z, const JointVector& q_before_1,
                      const JointVector& q_before_2, int first_stance, const WalkOptions& o, MatF* grad_z, bool last_window,
                      WalkWorkspace* workspace, std::vector<WalkTermValue>* term_values) {
  std::optional<WalkWorkspace> own;
  WalkWorkspace& ws = workspace ? *workspace : own.emplace(o.threads);
  const std::vector<WalkTerm> terms = walkTerms(o);
  const bool with_feet = std::any_of(terms.begin(), terms.end(), [](const WalkTerm& t) { return t.needs_feet && t.weight > 0; });
  const std::optional<KnotMap> knots = knotMap(int(z.cols()), o.knot_ticks);
  const WindowForward forward = forwardWindow(model, z, ws, knots);
  const WalkSchedule schedule{int(z.cols()), first_stance, last_window};
  const WalkWindow window =
      makeWalkWindow(robot, windowInputs(model.standardizer, forward, q_before_1, q_before_2, schedule), o, with_feet, &ws.pool);
  WalkGradient gradient(window.ticks);
  const double loss = sumWalkTerms(terms, window, gradient, term_values);
  if (!grad_z) return loss;
  gradient.applyFootGradients(window);
  backwardWindow(model, model.standardizer, gradient, ws, *grad_z, int(z.rows()), knots);
  return loss;
}

namespace {
constexpr int kWindowsPerGaitCycle = kStances / kTransitionsPerWindow;

// A warm window's first Z: the solution a gait cycle before, offset to start at the last
// window's last z, the offset fading out over the first transition.
MatF warmStart(const MatF& cycle_before, const Eigen::VectorXf& z_last, int fade_ticks) {
  MatF z = cycle_before;
  const Eigen::VectorXf offset = z_last - cycle_before.col(0);
  for (int t = 0; t < std::min<int>(fade_ticks, int(z.cols())); ++t) z.col(t) += (1.0f - float(t) / float(fade_ticks)) * offset;
  return z;
}
}  // namespace

bool warmStartedWindow(const WalkOptions& o, int window) { return o.warm_iterations > 0 && window >= kWindowsPerGaitCycle; }

int windowIterations(const WalkOptions& o, int window) { return warmStartedWindow(o, window) ? o.warm_iterations : o.iterations; }

long iterationsBefore(const WalkOptions& o, int window) {
  long n = 0;
  for (int w = 0; w < window; ++w) n += windowIterations(o, w);
  return n;
}

long walkIterationsDone(const WalkOptions& o, int window, int iteration) {
  const int windows = std::max(1, o.windows);
  return long(window / windows) * iterationsBefore(o, windows) + iterationsBefore(o, window % windows) + iteration;
}

void checkWalkOptions(const WalkOptions& o) {
  if (o.windows < 1 || o.windows > 100) throw std::invalid_argument("the number of windows must be 1..100");
  if (o.ticks_per_window < 8) throw std::invalid_argument("a window needs at least 8 ticks");
  if (o.knot_ticks < 1 || o.knot_ticks > o.ticks_per_window / 4)
    throw std::invalid_argument("knot ticks " + std::to_string(o.knot_ticks) + ": expected 1.." + std::to_string(o.ticks_per_window / 4) +
                                " (a quarter of a window's " + std::to_string(o.ticks_per_window) + " ticks)");
  if (o.warm_iterations < 0 || !(o.warm_step_fraction > 0 && o.warm_step_fraction <= 10))
    throw std::invalid_argument("the warm start's iterations must be 0 or more and its step fraction in (0, 10]");
  if (o.hold_fraction < 0 || o.end_hold_fraction < 0 || o.hold_fraction + o.end_hold_fraction > 0.9)
    throw std::invalid_argument("the hold and the end hold must be non-negative and add up to at most 0.9 of a transition");
}

namespace {
// A finished window's decoded state and logits at every tick (as the loss saw them).
WindowForward decodedWindow(const TrainedModel& model, const MatF& z, WalkWorkspace& ws, const std::optional<KnotMap>& knots) {
  if (knots) return forwardWindow(model, z, ws, knots);
  return {decode(model.latent, z), predictorLogits(model.latent.stability, z), predictorLogits(model.latent.stance, z)};
}
}  // namespace

WalkPlan planWalk(const TrainedModel& model, const RobotModel& robot, const FeatureVector& start, const WalkOptions& o,
                  const std::function<void(int, int)>& progress) {
  checkWalkOptions(o);
  const auto t0 = std::chrono::steady_clock::now();
  WalkPlan plan;
  const Standardizer& st = model.standardizer;
  const MatF start_std = st.apply(start).cast<float>();
  Eigen::VectorXf z_last = encodeMean(model.latent, start_std).col(0);
  // The first window's derivatives start from the plan's own first pose, decode(z0); the
  // offset to the real start is ramped out afterwards (as for latent-AM), so the optimiser
  // does not bend the first ticks towards a pose the decoder cannot reach.
  const FeatureVector decoded_start = st.invert(decode(model.latent, MatF(z_last)).col(0).cast<double>());
  const FeatureVector start_offset = start - decoded_start;
  JointVector q1 = decoded_start.head<kJoints>(), q2 = decoded_start.head<kJoints>();
  const int per_transition = o.ticks_per_window / kTransitionsPerWindow;
  WalkWorkspace workspace(o.threads);
  // The last gait cycle's windows' Z, by window modulo the cycle: a warm window starts from its slot.
  std::array<MatF, kWindowsPerGaitCycle> cycle_before;
  for (int w = 0; w < o.windows; ++w) {
    const int first_stance = (kTransitionsPerWindow * w) % kStances;
    const bool last_window = w + 1 == o.windows;
    const double end_hold = last_window ? o.end_hold_fraction : 0.0;
    const bool warm = warmStartedWindow(o, w);
    MatF& slot = cycle_before[std::size_t(w % kWindowsPerGaitCycle)];
    MatF z = warm ? warmStart(slot, z_last, per_transition) : MatF(z_last.replicate(1, o.ticks_per_window));
    const int iterations = windowIterations(o, w);
    const double step_scale = warm ? o.warm_step_fraction : 1.0;
    MatF grad, velocity = MatF::Zero(z.rows(), z.cols());
    // The normalised step moves each decoded column about `step` (the knots' only, at knots).
    const std::optional<KnotMap> knots = knotMap(o.ticks_per_window, o.knot_ticks);
    const double columns = knots ? double(knots->knots.size()) : double(z.cols());
    for (int it = 0; it < iterations; ++it) {
      walkWindowLoss(model, robot, z, q1, q2, first_stance, o, &grad, last_window, &workspace);
      if (o.optimiser == WalkOptions::Optimiser::PlainGd) {
        z -= float(step_scale * o.step) * grad;
      } else {
        const float norm = grad.norm();
        const double step = step_scale * o.step * (1.0 - double(it) / iterations);
        if (norm > 0) velocity = float(o.momentum) * velocity + grad / norm;
        z -= float(step * std::sqrt(columns)) * velocity;
      }
      if (!z.allFinite()) throw std::runtime_error("the walk optimisation diverged in window " + std::to_string(w + 1) + "; lower --step");
      if (progress) progress(w, it + 1);
    }
    std::vector<WalkTermValue> term_values;
    plan.loss_per_window.push_back(walkWindowLoss(model, robot, z, q1, q2, first_stance, o, nullptr, last_window, &workspace, &term_values));
    plan.loss_terms_per_window.push_back(std::move(term_values));
    plan.iterations_per_window.push_back(iterations);
    const WindowForward decoded = decodedWindow(model, z, workspace, knots);
    const MatF &x = decoded.x, &stab = decoded.stability, &stance = decoded.stance;
    for (int t = 0; t < o.ticks_per_window; ++t) {
      WalkTick tick;
      tick.x = st.invert(x.col(t).cast<double>());
      const int global_tick = w * o.ticks_per_window + t;
      if (o.start_ramp_ticks > 0 && global_tick < o.start_ramp_ticks)
        tick.x += start_offset * (1.0 - double(global_tick) / o.start_ramp_ticks);
      tick.p_stable = nn::sigmoid(double(stab(0, t)));
      for (int k = 0; k < kStanceOutputs; ++k) tick.stance_probability[std::size_t(k)] = nn::sigmoid(double(stance(k, t)));
      tick.stance_target = stanceTarget(first_stance, t, per_transition, o.hold_fraction, end_hold);
      tick.planned_swing_leg = plannedSwingLeg(WalkSchedule{o.ticks_per_window, first_stance, last_window}, t, o);
      plan.ticks.push_back(tick);
    }
    z_last = z.col(o.ticks_per_window - 1);
    slot = z;
    q1 = st.invert(x.col(o.ticks_per_window - 1).cast<double>()).head<kJoints>();
    q2 = st.invert(x.col(o.ticks_per_window - 2).cast<double>()).head<kJoints>();
  }
  plan.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace lw
