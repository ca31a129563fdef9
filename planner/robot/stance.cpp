#include "stance.h"

#include <algorithm>
#include <cmath>

namespace lw {
namespace {
// The swing order and, for each four-feet stance, the feet from newest step to oldest.
constexpr std::array<int, 4> kSwingOrder{LH, LF, RH, RF};
}  // namespace

StanceBits stanceBits(int stance) {
  StanceBits bits{0, 0, 0, 0};
  const int k = stance / 2;
  bits[k] = 1;
  if (stance % 2 == 1) bits[(k + 1) % 4] = 1;
  return bits;
}

int swingLeg(int stance) { return stance % 2 == 1 ? kSwingOrder[stance / 2] : -1; }

int likeliestStance(const std::array<double, 4>& prob) {
  int best = 0;
  double best_log = -1e300;
  for (int stance = 0; stance < kStances; ++stance) {
    const StanceBits bits = stanceBits(stance);
    double log_likelihood = 0;
    for (std::size_t k = 0; k < 4; ++k)
      log_likelihood += std::log(std::clamp(bits[k] > 0.5 ? prob[k] : 1 - prob[k], 1e-12, 1.0));
    if (log_likelihood > best_log) {
      best_log = log_likelihood;
      best = stance;
    }
  }
  return best;
}

int swingStanceOfLeg(int leg) {
  for (int k = 0; k < 4; ++k)
    if (kSwingOrder[std::size_t(k)] == leg) return 2 * k + 1;
  return -1;
}

ContactSet stanceContacts(int stance) {
  ContactSet c{true, true, true, true};
  if (int leg = swingLeg(stance); leg >= 0) c[leg] = false;
  return c;
}

std::array<double, kLegs> nominalFootOffsetSteps(int stance) {
  // Four-feet stance 2k: the last foot to step (kSwingOrder[k-1]) is at +3/8 of a step,
  // the one before at +1/8, then -1/8, and the next to swing at -3/8.
  const int k = stance / 2;
  std::array<double, kLegs> offsets{};
  constexpr std::array<double, 4> by_age{3.0 / 8, 1.0 / 8, -1.0 / 8, -3.0 / 8};
  for (int age = 0; age < 4; ++age) offsets[kSwingOrder[(k + 3 - age) % 4]] = by_age[age];
  if (stance % 2 == 1) {
    // Halfway between -3/8 and its next touch-down at +3/8 of the following stance, which
    // sits a quarter step further on; then recentre so the four feet average zero.
    offsets[kSwingOrder[k]] = 1.0 / 8;
    double mean = 0;
    for (double o : offsets) mean += o / kLegs;
    for (double& o : offsets) o -= mean;
  }
  return offsets;
}

Eigen::Vector2d commandedFootPosition(int leg, double o, double nominal_x, double nominal_y, const StepCommand& c) {
  const double sx = isFrontLeg(leg) ? 1.0 : -1.0, sy = isLeftLeg(leg) ? 1.0 : -1.0;
  // One expression, as the walk's and the standing poses' footprints have always been written
  // (the compiler fuses it into the same multiply-add: their bits stay).
  if (c.straight()) return {sx * nominal_x + o * c.forward_m, sy * nominal_y};
  return Eigen::Rotation2Dd(o * c.yaw_rad) * Eigen::Vector2d(sx * nominal_x, sy * nominal_y) + o * Eigen::Vector2d(c.forward_m, c.lateral_m);
}

std::array<double, kLegs> footHeightsAboveGround(const FootPositions& feet, const Eigen::Vector3d& gravity) {
  const Eigen::Vector3d up = -gravity.normalized();
  std::array<double, kLegs> h{};
  for (int leg = 0; leg < kLegs; ++leg) h[std::size_t(leg)] = up.dot(feet.col(leg));
  std::array<double, kLegs> sorted = h;
  std::sort(sorted.begin(), sorted.end());
  const double ground = (sorted[0] + sorted[1] + sorted[2]) / 3.0;
  for (double& v : h) v -= ground;
  return h;
}

}  // namespace lw
