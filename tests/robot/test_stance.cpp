// The eight walk-gait stances: 4-bit labels, swing legs, contacts and nominal foot offsets.
#include <gtest/gtest.h>

#include <algorithm>

#include "stance.h"

namespace lw {
TEST(Stance, BitsAsInMethod) {
  const StanceBits expected[kStances] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {0, 1, 0, 0}, {0, 1, 1, 0},
                                         {0, 0, 1, 0}, {0, 0, 1, 1}, {0, 0, 0, 1}, {1, 0, 0, 1}};
  for (int s = 0; s < kStances; ++s) EXPECT_EQ(stanceBits(s), expected[s]) << "stance " << s;
}

TEST(Stance, SwingLegsAndContacts) {
  const int swing[kStances] = {-1, LH, -1, LF, -1, RH, -1, RF};
  for (int s = 0; s < kStances; ++s) {
    EXPECT_EQ(swingLeg(s), swing[s]) << "stance " << s;
    const ContactSet c = stanceContacts(s);
    for (int leg = 0; leg < kLegs; ++leg) EXPECT_EQ(c[leg], leg != swing[s]) << "stance " << s << " leg " << leg;
  }
}

TEST(Stance, LastSteppedFootIsMostForward) {
  for (int s = 0; s < kStances; s += 2) {
    const int last = swingLeg((s + kStances - 1) % kStances);  // in the air in the stance before
    const auto off = nominalFootOffsetSteps(s);
    for (int leg = 0; leg < kLegs; ++leg)
      if (leg != last) {
        EXPECT_GT(off[last], off[leg]) << "stance " << s;
      }
    // ... and the next foot to swing is the most backward.
    const int next = swingLeg(s + 1);
    for (int leg = 0; leg < kLegs; ++leg)
      if (leg != next) {
        EXPECT_LT(off[next], off[leg]) << "stance " << s;
      }
  }
}

TEST(Stance, OffsetsAreAboutTheFeetCentre) {
  for (int s = 0; s < kStances; ++s) {
    const auto off = nominalFootOffsetSteps(s);
    double mean = 0;
    for (double o : off) mean += o / kLegs;
    EXPECT_NEAR(mean, 0.0, 1e-15) << "stance " << s;
    EXPECT_LT(*std::max_element(off.begin(), off.end()) - *std::min_element(off.begin(), off.end()), 1.0);
  }
}
}  // namespace lw
