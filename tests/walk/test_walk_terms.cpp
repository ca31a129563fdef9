// The walk's loss terms one by one (walk_terms.h): each term's gradient against central
// differences on a hand-made window (q near the nominal pose with a smooth random motion,
// contact ramps short enough that the window holds ramps and full contacts), and the sum and
// breakdown of the terms.
#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "random.h"
#include "sampling.h"
#include "self_collision.h"
#include "test_support.h"
#include "walk_terms.h"

namespace lw {
namespace {
constexpr int kTermTicks = 80;  // four transitions of 20 ticks

WalkOptions termOptions() {
  WalkOptions o;
  o.ticks_per_window = kTermTicks;
  o.contact_ramp_ticks = 5;
  o.clearance = 0.2;  // above what the decoded-like motion reaches, so the clearance hinge is active
  return o;
}

WalkWindowInputs randomInputs(std::uint64_t seed, bool last_window = false) {
  SelfCollisionChecker collisions(test::robotModel(), test::robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{test::robotModel(), test::robotConfig(), collisions};
  const JointVector q0 = nominalSnapshot(ctx)->q;
  Rng rng(seed);
  // A smooth motion: a few random sinusoids per joint, amplitude about 0.1 rad.
  JointVector amplitude, phase, frequency;
  for (int j = 0; j < kJoints; ++j) amplitude[j] = 0.1 * rng.normal(), phase[j] = 6.28 * rng.uniform01(), frequency[j] = 1 + 3 * rng.uniform01();
  WalkWindowInputs in;
  in.schedule = WalkSchedule{kTermTicks, 2, last_window};
  auto qOf = [&](int t) {
    JointVector q = q0;
    for (int j = 0; j < kJoints; ++j) q[j] += amplitude[j] * std::sin(frequency[j] * 6.28 * t / kTermTicks + phase[j]);
    return q;
  };
  in.q_before_1 = qOf(-1);
  in.q_before_2 = qOf(-2);
  for (int t = 0; t < kTermTicks; ++t) {
    in.q.push_back(qOf(t));
    in.up.push_back(Eigen::Vector3d(0.05 * std::sin(0.1 * t), 0.03, 1.0).normalized());
    in.stability_logit.push_back(rng.normal());
    std::array<double, kStanceOutputs> s{};
    for (double& v : s) v = 2 * rng.normal();
    in.stance_logits.push_back(s);
  }
  return in;
}

// Ticks whose feet other ticks' terms read as constants (the slip anchors): moving q there
// changes the loss through a path the gradient deliberately leaves out.
std::set<int> anchorTicks(const WalkWindow& w) {
  std::set<int> out;
  for (int t = 0; t < w.ticks; ++t) {
    out.insert(w.phase_start[std::size_t(t)]);
    for (int leg = 0; leg < kLegs; ++leg) out.insert(w.landed[std::size_t(t)][std::size_t(leg)]);
  }
  return out;
}

double termValue(const WalkTerm& term, const WalkWindowInputs& in, const WalkOptions& o, WalkGradient* gradient = nullptr) {
  const WalkWindow w = makeWalkWindow(test::robotModel(), in, o, term.needs_feet);
  WalkGradient g(w.ticks);
  const double value = term.evaluate(w, 1.0, g);
  g.applyFootGradients(w);
  if (gradient) *gradient = g;
  return value;
}

// Central differences of one term along random directions in q (all ticks but `frozen`) and in
// the logits, against the analytic directional derivative.
void expectTermGradientMatches(const WalkTerm& term, std::uint64_t seed, const std::set<int>& frozen = {}, bool last_window = false,
                               const GroundPlane& ground = {}) {
  WalkOptions o = termOptions();
  o.ground = ground;
  const WalkWindowInputs in = randomInputs(seed, last_window);
  WalkGradient g;
  const double value = termValue(term, in, o, &g);
  ASSERT_GT(value, 0.0) << term.name << " is zero on the test window: the test would check nothing";
  Rng rng(seed + 100);
  for (int trial = 0; trial < 4; ++trial) {
    WalkWindowInputs up = in, down = in;
    double analytic = 0;
    const double h = 1e-6;
    for (int t = 0; t < kTermTicks; ++t) {
      const std::size_t i = std::size_t(t);
      if (!frozen.count(t)) {
        JointVector d;
        for (int j = 0; j < kJoints; ++j) d[j] = rng.normal();
        up.q[i] += h * d, down.q[i] -= h * d;
        analytic += g.q[i].dot(d);
      }
      const double ds = rng.normal();
      up.stability_logit[i] += h * ds, down.stability_logit[i] -= h * ds;
      analytic += g.stability_logit[i] * ds;
      for (int k = 0; k < kStanceOutputs; ++k) {
        const double dk = rng.normal();
        up.stance_logits[i][std::size_t(k)] += h * dk, down.stance_logits[i][std::size_t(k)] -= h * dk;
        analytic += g.stance_logits[i][std::size_t(k)] * dk;
      }
    }
    const double numeric = (termValue(term, up, o) - termValue(term, down, o)) / (2 * h);
    EXPECT_NEAR(analytic, numeric, 1e-5 * std::abs(numeric) + 1e-9 * value) << term.name << ", trial " << trial;
  }
}
}  // namespace

TEST(WalkTerms, VelocityGradientMatchesFiniteDifferences) { expectTermGradientMatches(walkVelocityTerm(), 1); }
TEST(WalkTerms, AccelerationGradientMatchesFiniteDifferences) { expectTermGradientMatches(walkAccelerationTerm(), 2); }
TEST(WalkTerms, SpeedLimitGradientMatchesFiniteDifferences) {
  // A limit the random window's joints pass now and then (the default 11 rad/s they may not).
  WalkOptions o = termOptions();
  o.speed_limit_rad_s = 2.0;
  expectTermGradientMatches(walkSpeedLimitTerm(o), 12);
}
TEST(WalkTerms, SpeedLimitIsZeroUnderTheLimitAndCountsOnlyTheExcess) {
  WalkOptions o = termOptions();
  WalkWindowInputs in = randomInputs(13, false);
  for (std::size_t t = 0; t < in.q.size(); ++t) in.q[t] = in.q.front();  // standing still
  in.q_before_1 = in.q_before_2 = in.q.front();
  in.q[5][0] += 0.1;  // one joint out by 0.1 rad for one tick: 20 rad/s there and back
  o.speed_limit_rad_s = 11.0;
  const double value = termValue(walkSpeedLimitTerm(o), in, o);
  const double excess = 0.1 - 11.0 / o.tick_hz;
  EXPECT_NEAR(value, 2 * excess * excess, 1e-12) << "up and back down: two ticks over the limit";
  o.speed_limit_rad_s = 21.0;
  EXPECT_EQ(termValue(walkSpeedLimitTerm(o), in, o), 0.0);
}
TEST(WalkTerms, StabilityGradientMatchesFiniteDifferences) { expectTermGradientMatches(walkStabilityTerm(), 3); }
TEST(WalkTerms, StanceGradientMatchesFiniteDifferences) { expectTermGradientMatches(walkStanceTerm(), 4); }
TEST(WalkTerms, ClearanceGradientMatchesFiniteDifferences) { expectTermGradientMatches(walkClearanceTerm(termOptions()), 6); }
TEST(WalkTerms, FootprintGradientMatchesFiniteDifferences) {
  expectTermGradientMatches(walkFootprintTerm(termOptions()), 8);
  expectTermGradientMatches(walkFootprintTerm(termOptions()), 9, {}, true);  // the last window's end hold
}
TEST(WalkTerms, SwayGradientMatchesFiniteDifferences) { expectTermGradientMatches(walkSwayTerm(), 10); }
TEST(WalkTerms, SupportGradientMatchesFiniteDifferences) {
  WalkOptions o = termOptions();
  o.support_margin = 0.2;  // deep enough that the hinge is active on the test window's swings and ramps
  expectTermGradientMatches(walkSupportTerm(o), 11);
}

TEST(WalkTerms, FootTermsOnASlopeMatchFiniteDifferences) {
  // On 12 degrees of pitch and 4 of roll: heights along the ground's normal (ground, clearance),
  // the support triangle projected along gravity.
  const GroundPlane slope{12 * M_PI / 180, 4 * M_PI / 180};
  WalkOptions o = termOptions();
  o.ground = slope;
  expectTermGradientMatches(walkGroundTerm(), 21, {}, false, slope);
  expectTermGradientMatches(walkClearanceTerm(o), 22, {}, false, slope);
  o.support_margin = 0.2;
  expectTermGradientMatches(walkSupportTerm(o), 23, {}, false, slope);
}

TEST(WalkTerms, SlopeTurnsTheHeightsAndTheSupport) {
  // The same window on level ground and on a slope: the ground's normal in the base differs from
  // up by the slope, so the ground and support terms read different values.
  const WalkWindowInputs in = randomInputs(31);
  WalkOptions level = termOptions(), sloped = termOptions();
  sloped.ground = GroundPlane{12 * M_PI / 180, 0};
  level.support_margin = sloped.support_margin = 0.2;
  const WalkWindow w = makeWalkWindow(test::robotModel(), in, sloped, true);
  EXPECT_NEAR(std::acos(w.normal[0].dot(w.up[0])), 12 * M_PI / 180, 1e-9);
  EXPECT_FALSE(w.level);
  for (const WalkTerm& term : {walkGroundTerm(), walkSupportTerm(level)}) {
    const double a = termValue(term, in, level), b = termValue(term, in, sloped);
    EXPECT_GT(std::abs(a - b), 1e-6 * std::max(a, b)) << term.name;
  }
  EXPECT_TRUE(makeWalkWindow(test::robotModel(), in, level, true).level);
}

TEST(WalkTerms, SupportIsZeroWithTheCentreOfMassDeepInsideAndGrowsAsItLeaves) {
  // One tick, RH swinging: LF RF LH stand on a plane, the centre of mass moved towards the
  // RF-LH diagonal and beyond it.
  WalkWindow w;
  w.ticks = 1;
  w.has_feet = true;
  w.contact_weight = {{1.0, 1.0, 1.0, 0.0}};
  FootPositions feet;
  feet << 0.4, 0.4, -0.4, -0.4, 0.3, -0.3, 0.3, -0.3, -0.5, -0.5, -0.5, -0.2;
  w.feet = {feet};
  WalkOptions o;
  o.support_margin = 0.03;
  const WalkTerm term = walkSupportTerm(o);
  auto valueAt = [&](double toward_diagonal) {
    // The diagonal RF-LH passes through the origin; LF is at +(0.4, 0.3).
    w.com = {Eigen::Vector3d(0.4, 0.3, 0.0) * (1.0 - toward_diagonal)};
    WalkGradient g(1);
    return term.evaluate(w, 1.0, g);
  };
  EXPECT_EQ(valueAt(0.5), 0.0);  // 0.12 m from the diagonal
  const double near = valueAt(0.95), on = valueAt(1.0), beyond = valueAt(1.1);
  EXPECT_GT(near, 0.0);
  EXPECT_GT(on, near);
  EXPECT_GT(beyond, on);
  EXPECT_NEAR(on, 0.03 * 0.03, 1e-12);  // on the diagonal: the whole margin short on that edge alone
  w.contact_weight = {{1.0, 1.0, 1.0, 1.0}};  // all four fully loaded: nothing to ask
  EXPECT_EQ(valueAt(1.0), 0.0);
}

TEST(WalkTerms, SlipGradientMatchesFiniteDifferencesAwayFromItsAnchors) {
  // The anchors are a stop-gradient by design: the ticks they are read from stay fixed.
  for (bool from_touchdown : {true, false}) {
    WalkOptions o = termOptions();
    o.slip_from_touchdown = from_touchdown;
    const WalkWindow w = makeWalkWindow(test::robotModel(), randomInputs(7), o, true);
    const std::set<int> anchors = anchorTicks(w);
    ASSERT_LT(anchors.size(), 20u);
    expectTermGradientMatches(walkSlipTerm(o), 7, anchors);
  }
}

TEST(WalkTerms, GroundGradientMatchesFiniteDifferences) {
  // Every tick, contact ramps included: there the feet's weights differ, and the mean height
  // each foot is measured from depends on every other contact foot.
  const WalkWindow w = makeWalkWindow(test::robotModel(), randomInputs(5), termOptions(), true);
  int unequal = 0;
  for (int t = 0; t < w.ticks; ++t)
    for (int leg : w.contact[std::size_t(t)])
      unequal += w.contact_weight[std::size_t(t)][std::size_t(leg)] != w.contact_weight[std::size_t(t)][std::size_t(w.contact[std::size_t(t)][0])];
  ASSERT_GT(unequal, 5) << "the window should hold contact ramps";
  expectTermGradientMatches(walkGroundTerm(), 5);
}

TEST(WalkTerms, TheWindowHoldsSwingsRampsAndFullContacts) {
  const WalkWindow w = makeWalkWindow(test::robotModel(), randomInputs(1), termOptions(), true);
  int swings = 0, ramps = 0, full = 0;
  for (int t = 0; t < w.ticks; ++t) {
    swings += w.swing[std::size_t(t)] >= 0;
    for (int leg = 0; leg < kLegs; ++leg) {
      const double c = w.contact_weight[std::size_t(t)][std::size_t(leg)];
      ramps += c > 0 && c < 1;
      full += c == 1;
    }
  }
  EXPECT_GT(swings, 10);
  EXPECT_GT(ramps, 10);
  EXPECT_GT(full, 100);
}

TEST(WalkTerms, TheTermsAreElevenInOrderWithTheOptionsWeights) {
  WalkOptions o;
  o.sway_weight = 7;
  const auto terms = walkTerms(o);
  std::vector<std::string> names;
  for (const auto& t : terms) names.push_back(t.name);
  EXPECT_EQ(names, (std::vector<std::string>{"velocity", "acceleration", "stability", "stance", "ground", "clearance", "slip",
                                             "footprint", "sway", "support", "overspeed"}));
  EXPECT_EQ(terms[10].weight, o.speed_limit_weight);
  EXPECT_EQ(terms[0].weight, o.velocity_weight);
  EXPECT_EQ(terms[8].weight, 7.0);
  EXPECT_EQ(terms[9].weight, o.support_weight);
  for (const auto& t : terms) EXPECT_FALSE(t.description.empty()) << t.name;
}

TEST(WalkTerms, TheSumIsTheTermsAndASwitchedOffTermAddsNothing) {
  WalkOptions o = termOptions();
  o.speed_limit_weight = 1e3, o.speed_limit_rad_s = 2.0;  // on, and passed by the random window
  const WalkWindowInputs in = randomInputs(12);
  const WalkWindow w = makeWalkWindow(test::robotModel(), in, o, true);
  auto terms = walkTerms(o);
  WalkGradient all(w.ticks);
  std::vector<WalkTermValue> values;
  const double loss = sumWalkTerms(terms, w, all, &values);
  ASSERT_EQ(values.size(), terms.size());
  double sum = 0;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    EXPECT_GT(values[i].value, 0.0) << values[i].name;
    EXPECT_NEAR(values[i].value, terms[i].evaluate(w, terms[i].weight, *std::make_unique<WalkGradient>(w.ticks)), 1e-9 * loss);
    sum += values[i].value;
  }
  EXPECT_NEAR(loss, sum, 1e-12 * loss);
  const double ground = values[4].value;
  terms[4].weight = 0;  // ground off
  WalkGradient without(w.ticks);
  const double loss_without = sumWalkTerms(terms, w, without, &values);
  EXPECT_EQ(values[4].value, 0.0);
  EXPECT_NEAR(loss - loss_without, ground, 1e-9 * loss);
  // A term that needs the feet on a window without them is a programming error, not a zero.
  const WalkWindow no_feet = makeWalkWindow(test::robotModel(), in, o, false);
  WalkGradient g(no_feet.ticks);
  EXPECT_THROW(sumWalkTerms(walkTerms(o), no_feet, g), std::logic_error);
}

}  // namespace lw
