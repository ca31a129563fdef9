// Wilson score intervals (am_evaluation.h) against values worked out by hand with z = 1.959964.
#include <gtest/gtest.h>

#include <algorithm>

#include "am_evaluation.h"

namespace lw {
namespace {
// Wilson: centre = (p + z^2 / 2n) / (1 + z^2 / n), half = z sqrt(p (1 - p) / n + z^2 / 4n^2) / (1 + z^2 / n),
// with z^2 = 3.841458821.
constexpr double kTol = 1e-9;
}  // namespace

TEST(Wilson, NinetyFourPointSixOfAThousand) {
  // p = 0.946, z^2/n = 0.003841459, denominator 1.003841459;
  // centre = (0.946 + 0.001920729) / 1.003841459 = 0.9442932657;
  // half = 1.959964 * sqrt(0.946 * 0.054 / 1000 + 3.841459 / 4e6) / 1.003841459
  //      = 1.959964 * sqrt(5.10840e-5 + 9.60365e-7) / 1.003841459 = 0.0140854206;
  // so (0.9302078452, 0.9583786863), i.e. about (0.930, 0.958).
  const WilsonInterval w = wilsonInterval(946, 1000);
  EXPECT_DOUBLE_EQ(w.p, 0.946);
  EXPECT_NEAR(w.lo, 0.9302078452, kTol);
  EXPECT_NEAR(w.hi, 0.9583786863, kTol);
  EXPECT_EQ(w.successes, 946);
  EXPECT_EQ(w.n, 1000);
}

TEST(Wilson, NoneOfTen) {
  // p = 0: centre = half = (z^2 / 20) / (1 + z^2 / 10), so lo = 0 and
  // hi = z^2 / (10 + z^2) = 3.841458821 / 13.841458821 = 0.2775327999.
  const WilsonInterval w = wilsonInterval(0, 10);
  EXPECT_EQ(w.p, 0.0);
  EXPECT_NEAR(w.lo, 0.0, 1e-15);
  EXPECT_GE(w.lo, 0.0);
  EXPECT_NEAR(w.hi, 0.2775327999, kTol);
}

TEST(Wilson, AllOfTen) {
  // Mirror image of 0/10: lo = 10 / (10 + z^2) = 0.7224672001, hi = 1.
  const WilsonInterval w = wilsonInterval(10, 10);
  EXPECT_EQ(w.p, 1.0);
  EXPECT_NEAR(w.lo, 0.7224672001, kTol);
  EXPECT_NEAR(w.hi, 1.0, 1e-15);
  EXPECT_LE(w.hi, 1.0);
}

TEST(Wilson, EmptySampleGivesZeros) {
  const WilsonInterval w = wilsonInterval(0, 0);
  EXPECT_EQ(w.p, 0.0);
  EXPECT_EQ(w.lo, 0.0);
  EXPECT_EQ(w.hi, 0.0);
  EXPECT_EQ(w.n, 0);
}

TEST(Wilson, PapersInputAmSixtyTwoPointSix) {
  // p = 0.626: centre = (0.626 + 0.001920729) / 1.003841459 = 0.6255178284;
  // half = 1.959964 * sqrt(0.626 * 0.374 / 1000 + 9.60365e-7) / 1.003841459 = 0.0299360734;
  // so (0.5955817550, 0.6554539019).
  const WilsonInterval w = wilsonInterval(626, 1000);
  EXPECT_NEAR(w.lo, 0.5955817550, kTol);
  EXPECT_NEAR(w.hi, 0.6554539019, kTol);
}

TEST(Wilson, HalfIsSymmetricAndAWiderZWidens) {
  // 5/10: centre 0.5, half = 1.959964 * sqrt(0.025 + 0.00960365) / 1.384145882 = 0.2634069095.
  const WilsonInterval w = wilsonInterval(5, 10);
  EXPECT_NEAR(w.lo, 0.2365930905, kTol);
  EXPECT_NEAR(w.hi, 0.7634069095, kTol);
  EXPECT_NEAR(w.lo + w.hi, 1.0, 1e-12);
  const WilsonInterval wide = wilsonInterval(5, 10, 2.575829);
  EXPECT_LT(wide.lo, w.lo);
  EXPECT_GT(wide.hi, w.hi);
}

// Regression: at k = n the upper bound centre + half once rounded to 1 - 2^-53 for many n (10, 13,
// 25, ...), and at k = 0 the lower bound to a tiny positive number, so the interval did not
// contain its own p; the bounds are now clamped to [0, p] and [p, 1].
TEST(Wilson, EndpointsContainP) {
  for (int n = 1; n <= 1000; ++n) {
    const WilsonInterval none = wilsonInterval(0, n), all = wilsonInterval(n, n);
    EXPECT_EQ(none.lo, 0.0) << "0/" << n;
    EXPECT_EQ(all.hi, 1.0) << n << "/" << n;
    for (int k = 0; k <= n; k += std::max(1, n / 7)) {
      const WilsonInterval w = wilsonInterval(k, n);
      EXPECT_LE(w.lo, w.p) << k << "/" << n;
      EXPECT_LE(w.p, w.hi) << k << "/" << n;
    }
  }
}

}  // namespace lw
