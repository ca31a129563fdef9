// The eight stances of the walk gait (swing order LH, LF, RH, RF; docs/method.md "Stances"):
// their 4-bit labels, contact sets and nominal foot placements along the body.
#pragma once
#include <array>

#include "robot_model.h"

namespace lw {

constexpr int kStances = 8;
using StanceBits = std::array<double, 4>;

// Stances 0, 2, 4, 6 are one-hot e0..e3; 1, 3, 5, 7 are two-hot e0+e1, e1+e2, e2+e3, e3+e0.
StanceBits stanceBits(int stance);
// The leg in the air in an odd stance (LH, LF, RH, RF for 1, 3, 5, 7); -1 in four-feet stances.
int swingLeg(int stance);
ContactSet stanceContacts(int stance);
// The stance whose bits are likeliest under four independent bit probabilities (the stance
// predictor's sigmoid outputs).
int likeliestStance(const std::array<double, 4>& bit_probability);
// The odd stance in which `leg` is in the air (LH 1, LF 3, RH 5, RF 7).
int swingStanceOfLeg(int leg);
// Nominal longitudinal offset of each foot from the feet's centre, in step lengths. In a
// four-feet stance the foot that stepped last is the most forward; a swing foot is halfway.
std::array<double, kLegs> nominalFootOffsetSteps(int stance);

// A commanded step (the Walk issue): per gait cycle the body moves forward_m along its x and
// lateral_m to its left, and turns yaw_rad to the left about the ground's normal. The paper's
// gait is {step_length, 0, 0}.
struct StepCommand {
  double forward_m = 0.14;
  double lateral_m = 0;
  double yaw_rad = 0;
  bool straight() const { return lateral_m == 0 && yaw_rad == 0; }
  bool operator==(const StepCommand&) const = default;
};
// Where a foot stands along the ground (x forward, y left) relative to the feet's centre when it
// is `offset_steps` (nominalFootOffsetSteps) into its stance under `command`: its nominal place
// (+-nominal_x, +-nominal_y) turned by offset * yaw, plus offset * (forward, lateral). A foot
// standing still in the world then moves through the base frame as the inverse of the commanded
// twist (exactly in its turn, to first order in its translation). On
// a straight command: x = +-nominal_x + offset * forward_m, y = +-nominal_y.
Eigen::Vector2d commandedFootPosition(int leg, double offset_steps, double nominal_x, double nominal_y, const StepCommand& command);

// The height of each foot along gravity above the ground the feet stand on, taken as the mean
// height of the three lowest feet. (Heights above the plane through the other three cannot
// tell which foot is up: with one foot lifted, two diagonal feet read the same height.)
std::array<double, kLegs> footHeightsAboveGround(const FootPositions& feet, const Eigen::Vector3d& gravity);

}  // namespace lw
