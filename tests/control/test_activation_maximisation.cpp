// Latent-AM and input-AM: x0 start, hold, determinism on a small trained model; tick budgets
// to p_stable > 0.999 (and to a stance goal) with the shipped model; every term's gradient and
// the gradients latent-AM and input-AM step along against finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "activation_maximisation.h"
#include "am_session.h"
#include "model_file.h"
#include "random.h"
#include "stance.h"
#include "test_support.h"

namespace lw {
namespace {
constexpr int kEpisodes = 20;
constexpr int kTicks = 60;

// Tick budgets of the shipped model from the 20 starts below (stop at p > 0.999, normalised
// steps of 0.01, the 100-tick offset ramp), each 1.5x the slowest episode measured: latent-AM
// was held at ticks 64-189 (median 118) and input-AM at 18-164 (median 82) by the Release
// `latentwalk evaluate` on this dataset (generate --samples 2000 --seed 17); stability plus the
// next four-feet stance (BCE below 0.05) at 113-292 (median 186) by a float replica of AmSession
// that gave those two runs' hold ticks exactly. Latent-AM's 189 is also the slowest of all 81
// unstable test rows; the paper's budget is 300 ticks.
constexpr int kLatentBudget = 284;  // 1.5 x 189
constexpr int kInputBudget = 246;   // 1.5 x 164
constexpr int kStanceBudget = 438;  // 1.5 x 292

// The rows of the first 20 unstable configurations of the test split.
const std::vector<int>& unstableRows() {
  static const std::vector<int> rows = [] {
    const Dataset& data = test::smallDataset();
    std::vector<int> out;
    for (int i = 0; i < data.rows && int(out.size()) < kEpisodes; ++i)
      if (data.isTest(i) && !data.stable(i)) out.push_back(i);
    return out;
  }();
  return rows;
}

const std::vector<FeatureVector>& unstableStarts() {
  static const std::vector<FeatureVector> x0 = [] {
    std::vector<FeatureVector> out;
    for (int row : unstableRows()) out.push_back(test::smallDataset().features(row));
    return out;
  }();
  return x0;
}

// The shipped model: the small one (3 epochs) never gets p_stable above 0.999 in 300 ticks.
const TrainedModel& shippedModel() {
  static const TrainedModel model =
      readModel(std::string(LATENTWALK_SOURCE_DIR) + "/assets/models/anymal_c.lwmodel", test::robotConfig().hash);
  return model;
}

AmOptions options(double stop_probability, int offset_ramp_ticks) {
  AmOptions o;
  o.ticks = kTicks;
  o.stop_probability = stop_probability;
  o.offset_ramp_ticks = offset_ramp_ticks;
  o.threads = 2;
  return o;
}

// Every episode reached its goal in time: held (the first tick past the stop, see
// HoldFreezesTheCommandOnceThresholdPassed) after tick 0 and no later than the run's last tick.
void expectAllHeldWithinBudget(const std::vector<AmEpisode>& run, std::size_t expected_episodes, int budget) {
  ASSERT_EQ(run.size(), expected_episodes);
  for (std::size_t i = 0; i < run.size(); ++i) {
    const AmEpisode& e = run[i];
    ASSERT_EQ(e.p_stable.size(), std::size_t(budget + 1)) << i;
    EXPECT_LT(e.p_stable.front(), 0.999) << "episode " << i << " starts held";
    EXPECT_GE(e.hold_tick, 1) << "episode " << i << " not held within " << budget << " ticks, final p_stable "
                              << e.p_stable.back();
    EXPECT_GT(e.p_stable.back(), 0.999) << i;
  }
}

// The predictor outputs of a PredictorOutputs as one coordinate index: 0 the stability logit,
// 1-4 the stance logits.
double& outputCoordinate(PredictorOutputs& o, int k) { return k == 0 ? o.stability_logit : o.stance_logits[std::size_t(k - 1)]; }

// The AM loss of `terms` for each column of 1 + 4 predictor logits.
Eigen::VectorXd lossOfLogits(const std::vector<AmTerm>& terms, const nn::Matrix<double>& logits) {
  Eigen::VectorXd loss(logits.cols());
  for (int c = 0; c < int(logits.cols()); ++c) {
    PredictorOutputs out, grad;
    for (int k = 0; k < 1 + kStanceOutputs; ++k) outputCoordinate(out, k) = logits(k, c);
    loss[c] = evaluateTerms(terms, out, grad);
  }
  return loss;
}

// Central differences, coordinate by coordinate, of the AM loss at v, where `logits` maps a
// batch of points (columns) to their 1 + 4 predictor logits in double precision.
template <typename Logits>
Eigen::VectorXd finiteDifferenceGradient(const std::vector<AmTerm>& terms, const Eigen::VectorXd& v, const Logits& logits) {
  const int d = int(v.size());
  const double h = 1e-5;
  nn::Matrix<double> points(d, 2 * d);
  for (int i = 0; i < d; ++i) {
    points.col(2 * i) = v;
    points.col(2 * i + 1) = v;
    points(i, 2 * i) += h;
    points(i, 2 * i + 1) -= h;
  }
  const Eigen::VectorXd loss = lossOfLogits(terms, logits(points));
  Eigen::VectorXd g(d);
  for (int i = 0; i < d; ++i) g[i] = (loss[2 * i] - loss[2 * i + 1]) / (2 * h);
  return g;
}

// The session's gradient g against the finite-difference one, entry by entry, relative to the
// largest entry: the networks run in float, whose gradients differ from double's by up to
// 1e-6 of that (measured on these models), so 1e-5 still catches any missing or misweighted term.
void expectGradientMatches(const Eigen::VectorXd& g, const Eigen::VectorXd& fd) {
  const double scale = fd.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 1e-3);  // a vanishing gradient would make the comparison vacuous
  EXPECT_LT((g - fd).cwiseAbs().maxCoeff(), 1e-5 * scale) << "session " << g.transpose() << "\nfinite differences "
                                                          << fd.transpose();
}

// The AM term sets whose gradients are checked: each term alone, every stance, and a weighted sum.
std::vector<std::vector<AmTerm>> gradientTermSets() {
  std::vector<std::vector<AmTerm>> sets{{stabilityTerm()}};
  for (int s = 0; s < kStances; ++s) sets.push_back({stanceTerm(s)});
  sets.push_back({stabilityTerm(2.0), stanceTerm(5, 0.5)});
  return sets;
}

constexpr int kGradientEpisodes = 4;
// PlainGd with a power-of-two step: the session moves v by exactly -step * g up to one float
// rounding of the result, and step * g dwarfs v, so g comes back to 1e-7.
constexpr double kGradientStep = 1024.0;

// Latent-AM without the stop and with the default 100-tick offset ramp.
const std::vector<AmEpisode>& latentRun() {
  static const std::vector<AmEpisode> run =
      runActivationMaximisation(test::smallModel(), AmSpace::Latent, unstableStarts(), {stabilityTerm()}, options(0.0, 100));
  return run;
}
}  // namespace

TEST(ActivationMaximisation, LatentAmRecordsEveryTick) {
  ASSERT_EQ(unstableStarts().size(), std::size_t(kEpisodes));
  const auto& run = latentRun();
  ASSERT_EQ(run.size(), std::size_t(kEpisodes));
  for (const auto& e : run) {
    ASSERT_EQ(e.commanded.size(), std::size_t(kTicks + 1));
    ASSERT_EQ(e.p_stable.size(), std::size_t(kTicks + 1));
    ASSERT_EQ(e.stance_probability.size(), std::size_t(kTicks + 1));
    ASSERT_EQ(e.term_values.size(), std::size_t(kTicks + 1));
    EXPECT_EQ(e.hold_tick, -1);  // stop disabled
    EXPECT_EQ(e.z0.size(), test::smallModel().latent.latent());
    EXPECT_EQ(e.z_final.size(), e.z0.size());
    // Normalised GD moves z by exactly `step` per tick: at most 60 * 0.01 in all.
    const double moved = (e.z_final - e.z0).norm();
    EXPECT_GT(moved, 0.0);
    EXPECT_LE(moved, kTicks * 0.01 + 1e-4);
    for (double p : e.p_stable) EXPECT_TRUE(p >= 0 && p <= 1);
  }
}

// Latent-AM with the shipped model and the default options drives every one of the 20 unstable
// starts past p_stable > 0.999 within its budget (kLatentBudget: 1.5x the slowest observed).
// A wrong-signed or misscaled gradient, a stalled optimiser or a broken hold all fail it.
TEST(ActivationMaximisation, LatentAmReachesPStableWithinItsTickBudget) {
  AmOptions o;
  o.ticks = kLatentBudget;
  ASSERT_EQ(o.stop_probability, 0.999);
  const auto run = runActivationMaximisation(shippedModel(), AmSpace::Latent, unstableStarts(), {stabilityTerm()}, o);
  expectAllHeldWithinBudget(run, unstableStarts().size(), kLatentBudget);
  // Normalised steps of 0.01: the code moved at most 0.01 per tick until the hold.
  for (std::size_t i = 0; i < run.size(); ++i)
    EXPECT_LE((run[i].z_final - run[i].z0).norm(), 0.01 * run[i].hold_tick + 1e-4) << i;
}

TEST(ActivationMaximisation, LatentCommandStartsAtTheRealState) {
  const auto& run = latentRun();
  for (int i = 0; i < kEpisodes; ++i) EXPECT_EQ(run[std::size_t(i)].commanded[0], unstableStarts()[std::size_t(i)]) << i;
  // With the offset ramp the first tick stays close to x0; without it the command jumps to
  // decode(z) straight away.
  const auto no_ramp = runActivationMaximisation(test::smallModel(), AmSpace::Latent, unstableStarts(), {stabilityTerm()},
                                                 options(0.0, 0));
  double with_ramp_jump = 0, without_ramp_jump = 0;
  for (int i = 0; i < kEpisodes; ++i) {
    EXPECT_EQ(no_ramp[std::size_t(i)].commanded[0], unstableStarts()[std::size_t(i)]) << i;
    const auto& a = run[std::size_t(i)].commanded;
    const auto& b = no_ramp[std::size_t(i)].commanded;
    with_ramp_jump += (a[1] - a[0]).segment<kJoints>(kGroupQ).norm();
    without_ramp_jump += (b[1] - b[0]).segment<kJoints>(kGroupQ).norm();
    // p_stable is the predictor's on z, which the ramp does not touch.
    EXPECT_EQ(run[std::size_t(i)].p_stable, no_ramp[std::size_t(i)].p_stable) << i;
  }
  EXPECT_LT(with_ramp_jump, 0.2 * without_ramp_jump);
}

TEST(ActivationMaximisation, HoldFreezesTheCommandOnceThresholdPassed) {
  for (int ramp : {0, 20}) {
    const auto run = runActivationMaximisation(test::smallModel(), AmSpace::Latent, unstableStarts(), {stabilityTerm()},
                                               options(0.5, ramp));
    int held = 0;
    for (int i = 0; i < kEpisodes; ++i) {
      const AmEpisode& e = run[std::size_t(i)];
      const auto first_pass = std::find_if(e.p_stable.begin(), e.p_stable.end(), [](double p) { return p > 0.5; });
      if (first_pass == e.p_stable.end()) {
        EXPECT_EQ(e.hold_tick, -1) << i;
        continue;
      }
      ++held;
      ASSERT_GE(e.hold_tick, 0) << i;
      EXPECT_EQ(e.hold_tick, int(first_pass - e.p_stable.begin())) << i;
      // Tick 0 is x0 itself; from max(hold + ramp, 1) on, every command is the same state.
      const int from = std::max(e.hold_tick + ramp, 1);
      for (int t = from + 1; t <= kTicks; ++t) {
        EXPECT_EQ(e.commanded[std::size_t(t)], e.commanded[std::size_t(from)]) << "episode " << i << " tick " << t;
        EXPECT_EQ(e.p_stable[std::size_t(t)], e.p_stable[std::size_t(e.hold_tick)]) << "episode " << i << " tick " << t;
      }
      EXPECT_EQ(e.z_final.size(), e.z0.size());
    }
    EXPECT_GT(held, 0) << "ramp " << ramp;  // the check above must have run
  }
}

TEST(ActivationMaximisation, InputAmStartsAtTheRealState) {
  const auto run = runActivationMaximisation(test::smallModel(), AmSpace::Input, unstableStarts(), {stabilityTerm()}, options(0.0, 100));
  ASSERT_EQ(run.size(), std::size_t(kEpisodes));
  for (int i = 0; i < kEpisodes; ++i) {
    const AmEpisode& e = run[std::size_t(i)];
    ASSERT_EQ(e.commanded.size(), std::size_t(kTicks + 1));
    EXPECT_EQ(e.commanded[0], unstableStarts()[std::size_t(i)]) << i;
    EXPECT_EQ(e.z0.size(), 0);  // no latent code in input space
    EXPECT_TRUE(e.commanded.back().allFinite()) << i;
  }
}

// Input-AM reaches p > 0.999 by its own classifier from every start within kInputBudget (the
// budget says nothing of real stability: that is Table I's business).
TEST(ActivationMaximisation, InputAmReachesItsOwnPStableWithinItsTickBudget) {
  AmOptions o;
  o.ticks = kInputBudget;
  const auto run = runActivationMaximisation(shippedModel(), AmSpace::Input, unstableStarts(), {stabilityTerm()}, o);
  expectAllHeldWithinBudget(run, unstableStarts().size(), kInputBudget);
}

TEST(ActivationMaximisation, SameInputsGiveIdenticalCommands) {
  for (AmSpace space : {AmSpace::Latent, AmSpace::Input}) {
    const AmOptions o = options(0.9, 100);
    const auto a = runActivationMaximisation(test::smallModel(), space, unstableStarts(), {stabilityTerm()}, o);
    const auto b = runActivationMaximisation(test::smallModel(), space, unstableStarts(), {stabilityTerm()}, o);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].commanded, b[i].commanded) << i;
      EXPECT_EQ(a[i].p_stable, b[i].p_stable) << i;
      EXPECT_EQ(a[i].hold_tick, b[i].hold_tick) << i;
    }
  }
}

// A stance goal beside stability, as the studio sets it: each start has one foot in the air
// (every unstable row is an odd stance), the goal is the four-feet stance that puts it down
// (1 -> 2, 3 -> 4, 5 -> 6, 7 -> 0). The hold needs p_stable > 0.999 and the stance BCE at most
// stop_term_value (0.05), within kStanceBudget for every start; the final stance is the goal's.
TEST(ActivationMaximisation, StanceGoalIsMetWithinItsTickBudget) {
  AmOptions o;
  o.ticks = kStanceBudget;
  ASSERT_EQ(o.stop_term_value, 0.05);
  int episodes = 0;
  for (int goal = 0; goal < kStances; goal += 2) {
    SCOPED_TRACE("goal stance " + std::to_string(goal));
    std::vector<FeatureVector> x0;
    for (std::size_t i = 0; i < unstableRows().size(); ++i)
      if ((test::smallDataset().stance(unstableRows()[i]) + 1) % kStances == goal) x0.push_back(unstableStarts()[i]);
    if (x0.empty()) continue;
    episodes += int(x0.size());
    const auto run = runActivationMaximisation(shippedModel(), AmSpace::Latent, x0, {stabilityTerm(), stanceTerm(goal)}, o);
    expectAllHeldWithinBudget(run, x0.size(), kStanceBudget);
    for (std::size_t i = 0; i < run.size(); ++i) {
      const AmEpisode& e = run[i];
      ASSERT_EQ(e.term_values.back().size(), 2u);
      EXPECT_GT(e.term_values.front()[1], 1.0) << i;  // far from the goal at the start
      EXPECT_LE(e.term_values.back()[1], 0.05) << i;
      EXPECT_EQ(likeliestStance(e.stance_probability.back()), goal) << i;
    }
  }
  EXPECT_EQ(episodes, kEpisodes);  // every start is in an odd stance
}

// Every term's gradient with respect to the predictor outputs (1 stability + 4 stance logits),
// and evaluateTerms' weighted sum and its gradient, against central differences of the values
// they return, all in double: stability BCE(1, sigmoid(l)) and the mean stance BCE of every stance.
TEST(ActivationMaximisation, TermGradientsMatchFiniteDifferences) {
  std::vector<AmTerm> terms{stabilityTerm(), stabilityTerm(2.5)};
  for (int s = 0; s < kStances; ++s) terms.push_back(stanceTerm(s, 0.5 + s));
  Rng rng(21);
  const double h = 1e-6;
  for (int trial = 0; trial < 6; ++trial) {
    PredictorOutputs out;
    for (int k = 0; k < 1 + kStanceOutputs; ++k) outputCoordinate(out, k) = rng.uniform(-6.0, 6.0);
    auto valueAt = [&](const AmTerm& term, int k, double delta) {
      PredictorOutputs moved = out, unused;
      outputCoordinate(moved, k) += delta;
      return term.evaluate(moved, unused);
    };
    for (const AmTerm& term : terms) {
      SCOPED_TRACE(term.name + ", trial " + std::to_string(trial));
      // evaluate adds into grad: start from a non-zero one.
      PredictorOutputs grad;
      for (int k = 0; k < 1 + kStanceOutputs; ++k) outputCoordinate(grad, k) = 0.25;
      const double value = term.evaluate(out, grad);
      EXPECT_GT(value, 0.0);  // a BCE against hard targets is positive
      for (int k = 0; k < 1 + kStanceOutputs; ++k) {
        const double fd = (valueAt(term, k, h) - valueAt(term, k, -h)) / (2 * h);
        EXPECT_NEAR(outputCoordinate(grad, k) - 0.25, fd, 1e-7 + 1e-6 * std::abs(fd)) << "output " << k;
      }
    }
    // The weighted sum: value, per-term values and gradient.
    PredictorOutputs grad;
    std::vector<double> values;
    const double total = evaluateTerms(terms, out, grad, &values);
    ASSERT_EQ(values.size(), terms.size());
    double expected = 0;
    for (std::size_t t = 0; t < terms.size(); ++t) {
      PredictorOutputs unused;
      EXPECT_EQ(values[t], terms[t].evaluate(out, unused)) << terms[t].name;
      expected += terms[t].weight * values[t];
    }
    EXPECT_NEAR(total, expected, 1e-12 * expected);
    for (int k = 0; k < 1 + kStanceOutputs; ++k) {
      PredictorOutputs plus = out, minus = out, unused;
      outputCoordinate(plus, k) += h;
      outputCoordinate(minus, k) -= h;
      const double fd = (evaluateTerms(terms, plus, unused) - evaluateTerms(terms, minus, unused)) / (2 * h);
      EXPECT_NEAR(outputCoordinate(grad, k), fd, 1e-7 + 1e-6 * std::abs(fd)) << "sum, output " << k;
    }
  }
}

// One plain gradient step of kGradientStep that never holds: z1 = z0 - step * g exactly (up to
// float rounding), so the step reads back the gradient the session moves along.
namespace {
AmOptions plainGradientStep() {
  AmOptions o;
  o.optimiser = AmOptimiser::PlainGd;
  o.step = kGradientStep;
  o.stop_probability = 0;  // never hold
  return o;
}
}  // namespace

// The gradient latent-AM steps along, read back from the session (PlainGd: z1 = z0 - step * g),
// against central differences with respect to the latent code of the loss of the latent
// stability and stance predictors (cast to double) at the code the session held. For each
// term alone, each stance, and a weighted sum; then the default NormalisedGd steps along -g/|g|.
TEST(ActivationMaximisation, LatentAmGradientMatchesFiniteDifferences) {
  const TrainedModel& model = test::smallModel();
  const nn::Mlp<double> stability = nn::castMlp<float, double>(model.latent.stability);
  const nn::Mlp<double> stance = nn::castMlp<float, double>(model.latent.stance);
  auto logits = [&](const nn::Matrix<double>& z) {
    nn::Matrix<double> out(1 + kStanceOutputs, z.cols());
    out.topRows(1) = predictorLogits(stability, z);
    out.bottomRows(kStanceOutputs) = predictorLogits(stance, z);
    return out;
  };
  const std::vector<FeatureVector> x0(unstableStarts().begin(), unstableStarts().begin() + kGradientEpisodes);
  for (const std::vector<AmTerm>& terms : gradientTermSets()) {
    SCOPED_TRACE(terms.back().name + " (" + std::to_string(terms.size()) + " terms)");
    AmSession session(model, AmSpace::Latent, x0, plainGradientStep());
    std::vector<Eigen::VectorXd> z0;
    for (int c = 0; c < kGradientEpisodes; ++c) z0.push_back(session.latentCode(c));
    session.tick(terms);
    for (int c = 0; c < kGradientEpisodes; ++c) {
      SCOPED_TRACE("episode " + std::to_string(c));
      const Eigen::VectorXd g = (z0[std::size_t(c)] - session.latentCode(c)) / kGradientStep;
      expectGradientMatches(g, finiteDifferenceGradient(terms, z0[std::size_t(c)], logits));
    }
  }
  // NormalisedGd: one step of exactly `step` against the same gradient.
  const std::vector<AmTerm> terms{stabilityTerm(), stanceTerm(2)};
  AmOptions o;
  o.stop_probability = 0;
  AmSession session(model, AmSpace::Latent, x0, o);
  std::vector<Eigen::VectorXd> z0;
  for (int c = 0; c < kGradientEpisodes; ++c) z0.push_back(session.latentCode(c));
  session.tick(terms);
  for (int c = 0; c < kGradientEpisodes; ++c) {
    const Eigen::VectorXd step = session.latentCode(c) - z0[std::size_t(c)];
    const Eigen::VectorXd fd = finiteDifferenceGradient(terms, z0[std::size_t(c)], logits);
    EXPECT_NEAR(step.norm(), o.step, 1e-3 * o.step) << c;  // the float rounding of z1 is ~1e-5 of the step
    EXPECT_GT(-step.dot(fd) / (step.norm() * fd.norm()), 1.0 - 1e-6) << c;  // along -g
  }
}

// The gradient input-AM steps along, with respect to the standardised input: the session starts
// at x0 standardised (in float) and PlainGd moves it to x1 = x0 - step * g; tick 1 commands
// x1 in SI units, standardised back here. Against central differences of the loss of the input
// classifier (cast to double) at x0, for the same term sets as latent-AM.
TEST(ActivationMaximisation, InputAmGradientMatchesFiniteDifferences) {
  const TrainedModel& model = test::smallModel();
  const nn::Mlp<double> classifier = nn::castMlp<float, double>(model.classifier);
  auto logits = [&](const nn::Matrix<double>& x) { return nn::Matrix<double>(predictorLogits(classifier, x)); };
  const std::vector<FeatureVector> x0(unstableStarts().begin(), unstableStarts().begin() + kGradientEpisodes);
  for (const std::vector<AmTerm>& terms : gradientTermSets()) {
    SCOPED_TRACE(terms.back().name + " (" + std::to_string(terms.size()) + " terms)");
    AmSession session(model, AmSpace::Input, x0, plainGradientStep());
    const std::vector<AmTickResult> first = session.tick(terms);
    const std::vector<AmTickResult> second = session.tick(terms, false);
    ASSERT_EQ(second.size(), std::size_t(kGradientEpisodes));
    for (int c = 0; c < kGradientEpisodes; ++c) {
      SCOPED_TRACE("episode " + std::to_string(c));
      EXPECT_EQ(first[std::size_t(c)].commanded, x0[std::size_t(c)]);
      const Eigen::VectorXd start = model.standardizer.apply(x0[std::size_t(c)]).cast<float>().cast<double>();
      const Eigen::VectorXd moved = model.standardizer.apply(second[std::size_t(c)].commanded);
      const Eigen::VectorXd g = (start - moved) / kGradientStep;
      expectGradientMatches(g, finiteDifferenceGradient(terms, start, logits));
    }
  }
}

}  // namespace lw
