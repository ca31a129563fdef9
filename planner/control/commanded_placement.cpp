#include "commanded_placement.h"

#include <algorithm>

#include "kinematics.h"
#include "rigid_fit.h"

namespace lw {

PlacedPose placeCommandedPose(const RobotModel& model, const RobotConfig& config, const JointVector& q, const Eigen::Isometry3d& previous_base,
                              const ContactSet& previous_contact, FootPositions& feet_world, const std::optional<ContactSet>& allowed,
                              double tolerance_m) {
  FootPositions feet_base;
  forwardKinematics(model, q, feet_base);
  auto count = [](const ContactSet& c) { return int(std::count(c.begin(), c.end(), true)); };
  auto fitOn = [&](const ContactSet& use) { return count(use) >= 3 ? fitRigidTransform(feet_base, feet_world, use).transform : previous_base; };
  auto onGround = [&](const Eigen::Isometry3d& b) {
    ContactSet c{};
    for (int leg = 0; leg < kLegs; ++leg) {
      c[std::size_t(leg)] = (b * feet_base.col(leg)).z() - config.foot_radius < tolerance_m;
      if (allowed) c[std::size_t(leg)] = c[std::size_t(leg)] && (*allowed)[std::size_t(leg)];
    }
    return c;
  };
  PlacedPose out;
  out.base = fitOn(previous_contact);
  out.contact = onGround(out.base);
  if (count(previous_contact) == 4) {
    // Fitted on all four, one foot's lift of h shows as about h / 4 at it and at its diagonal
    // foot, which would cross the tolerance together (two feet "lifted", the robot on two). So
    // each foot is also judged against the base the other three make: the one that leaves the
    // best-matched three, when it stands more than the tolerance above their ground, is lifted.
    double best = 1e300;
    int lifted = -1;
    Eigen::Isometry3d best_base = out.base;
    for (int leg = 0; leg < kLegs; ++leg) {
      ContactSet others = previous_contact;
      others[std::size_t(leg)] = false;
      const RigidFit fit = fitRigidTransform(feet_base, feet_world, others);
      if (fit.rms_residual < best) best = fit.rms_residual, lifted = leg, best_base = fit.transform;
    }
    if ((best_base * feet_base.col(lifted)).z() - config.foot_radius >= tolerance_m) {
      out.base = best_base;
      out.contact = onGround(out.base);
    }
  }
  ContactSet stay{};
  for (int leg = 0; leg < kLegs; ++leg) stay[std::size_t(leg)] = out.contact[std::size_t(leg)] && previous_contact[std::size_t(leg)];
  if (count(stay) >= 3 && count(stay) < count(previous_contact)) {  // a standing foot lifted: the base follows the feet that stay
    out.base = fitOn(stay);
    out.contact = onGround(out.base);
  }
  for (int leg = 0; leg < kLegs; ++leg)
    if (out.contact[std::size_t(leg)] && !previous_contact[std::size_t(leg)]) {  // touch-down: the foot stands here, on the ground
      feet_world.col(leg) = out.base * feet_base.col(leg);
      feet_world(2, leg) = config.foot_radius;
    }
  return out;
}

}  // namespace lw
