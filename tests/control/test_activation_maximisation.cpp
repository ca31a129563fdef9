// Latent-AM and input-AM on a small trained model: p_stable rises, x0 start, hold, determinism.
#include <gtest/gtest.h>

#include <algorithm>

#include "activation_maximisation.h"
#include "test_support.h"

namespace lw {
namespace {
constexpr int kEpisodes = 20;
constexpr int kTicks = 60;

// The first 20 unstable rows of the test split.
const std::vector<FeatureVector>& unstableStarts() {
  static const std::vector<FeatureVector> x0 = [] {
    const Dataset& data = test::smallDataset();
    std::vector<FeatureVector> out;
    for (int i = 0; i < data.rows && int(out.size()) < kEpisodes; ++i)
      if (data.isTest(i) && !data.stable(i)) out.push_back(data.features(i));
    return out;
  }();
  return x0;
}

AmOptions options(double stop_probability, int offset_ramp_ticks) {
  AmOptions o;
  o.ticks = kTicks;
  o.stop_probability = stop_probability;
  o.offset_ramp_ticks = offset_ramp_ticks;
  o.threads = 2;
  return o;
}

double meanAt(const std::vector<AmEpisode>& episodes, int tick) {
  double sum = 0;
  for (const auto& e : episodes) sum += e.p_stable.at(std::size_t(tick));
  return sum / double(episodes.size());
}

// Latent-AM without the stop and with the default 100-tick offset ramp.
const std::vector<AmEpisode>& latentRun() {
  static const std::vector<AmEpisode> run =
      runActivationMaximisation(test::smallModel(), AmSpace::Latent, unstableStarts(), {stabilityTerm()}, options(0.0, 100));
  return run;
}
}  // namespace

TEST(ActivationMaximisation, LatentAmRaisesPStable) {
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
  EXPECT_GT(meanAt(run, kTicks), meanAt(run, 0));
  // Most episodes individually gain as well.
  int rose = 0;
  for (const auto& e : run) rose += e.p_stable.back() > e.p_stable.front();
  EXPECT_GE(rose, kEpisodes * 3 / 4);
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

TEST(ActivationMaximisation, InputAmRaisesItsOwnPStable) {
  const auto run = runActivationMaximisation(test::smallModel(), AmSpace::Input, unstableStarts(), {stabilityTerm()}, options(0.0, 100));
  ASSERT_EQ(run.size(), std::size_t(kEpisodes));
  for (int i = 0; i < kEpisodes; ++i) {
    const AmEpisode& e = run[std::size_t(i)];
    ASSERT_EQ(e.commanded.size(), std::size_t(kTicks + 1));
    EXPECT_EQ(e.commanded[0], unstableStarts()[std::size_t(i)]) << i;
    EXPECT_EQ(e.z0.size(), 0);  // no latent code in input space
    EXPECT_TRUE(e.commanded.back().allFinite()) << i;
  }
  EXPECT_GT(meanAt(run, kTicks), meanAt(run, 0));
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

TEST(ActivationMaximisation, StanceTermPullsTowardsItsStance) {
  // Only the stance term: the mean log-likelihood of stance 0's bits must rise.
  const auto run = runActivationMaximisation(test::smallModel(), AmSpace::Latent, unstableStarts(), {stanceTerm(0)}, options(0.0, 100));
  double first = 0, last = 0;
  for (const auto& e : run) {
    first += e.term_values.front().at(0);
    last += e.term_values.back().at(0);
  }
  EXPECT_LT(last, first);  // the stance BCE falls
}

}  // namespace lw
