// The contact set a closed-loop controller, its posture tracker and the LP use (the Closed loop
// issue): the engine's force contact (physics/contact_tracker.h, with its hysteresis) held
// through short losses. A foot leaves the estimate only once the engine has had it out of contact
// for `debounce_s`, or it is more than `lift_height_m` above the ground. By force alone a light
// robot's feet chattered in MuJoCo after a push (Go1: 658 touch-downs in 3 s for `hold`), the
// tracker swapping each foot between its gains.
#pragma once
#include <array>

#include "robot_model.h"

namespace lw {

class ContactEstimate {
 public:
  ContactEstimate(double foot_radius, double debounce_s, double lift_height_m)
      : foot_radius_(foot_radius), debounce_s_(debounce_s), lift_height_m_(lift_height_m) {}

  void reset(const ContactSet& force_contact) {
    estimate_ = force_contact;
    off_s_.fill(0);
  }

  // Each physics step: the engine's force contact and the feet's centres in the world (flat
  // ground at z = 0). Returns the touch-downs of this step (feet that joined the estimate).
  int update(const ContactSet& force_contact, const FootPositions& feet_in_world, double dt_s) {
    int touch_downs = 0;
    for (int leg = 0; leg < kLegs; ++leg) {
      const bool force = force_contact[std::size_t(leg)];
      double& off = off_s_[std::size_t(leg)];
      off = force ? 0.0 : off + dt_s;
      const bool lifted = feet_in_world(2, leg) > foot_radius_ + lift_height_m_;
      const bool now = force || (estimate_[std::size_t(leg)] && off < debounce_s_ && !lifted);
      if (now && !estimate_[std::size_t(leg)]) ++touch_downs;
      estimate_[std::size_t(leg)] = now;
    }
    return touch_downs;
  }

  const ContactSet& contact() const { return estimate_; }

 private:
  double foot_radius_, debounce_s_, lift_height_m_;
  ContactSet estimate_{};
  std::array<double, kLegs> off_s_{};  // how long the engine has had each foot out of contact
};

}  // namespace lw
