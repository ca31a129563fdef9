// A foot's contact as the engine's own force decides it, with hysteresis, and the slide of its
// contact point over the ground while the contact lasts: what every physics run (a tracked plan
// with a 5 ms bridge, a push trial with none) reports as contacts, contact breaks and slip.
// Engine-agnostic.
#pragma once
#include <algorithm>
#include <array>

#include "physics_engine.h"

namespace lw {

// How far the material point of a foot sphere at its contact (straight below the centre) slid
// over the ground from one step to the next: |horizontal part of v_centre + omega x (-r z)| dt,
// with the centre's velocity and the shank's angular velocity by finite differences. A sphere
// rolling without slipping slides 0. On a slope the contact point is -r n and the slide its part
// in the plane.
double contactPointSlide(const MeasuredState& before, const MeasuredState& after, int leg, double radius, const GroundPlane& ground = {});

// The engine's contact by force with hysteresis, and the slide of each foot's contact point over
// the ground while it lasts, integrated step by step from the foot centre's motion and the
// shank's rotation (finite differences over one step). A contact ends where the force falls under
// the lower threshold for `bridge_steps` steps in a row (1: at once), the phase ending at the
// first of them: a shorter dropout is bridged, its slide counted. MuJoCo's soft contact lets a
// lightly loaded foot hover within 50 um of the ground and its force drop to 0 for single 1 ms
// steps where the distance crosses it, the foot still on the ground (docs/method.md, "Engines").
class ContactTracker {
 public:
  ContactTracker(double radius, double on_n, double off_n, const GroundPlane& ground = {}, int bridge_steps = 1)
      : radius_(radius), on_n_(on_n), off_n_(off_n), ground_(ground), bridge_(std::max(1, bridge_steps)) {}

  void reset(const MeasuredState& m) {
    previous_ = m;
    for (int leg = 0; leg < kLegs; ++leg) {
      contact_[std::size_t(leg)] = m.foot_normal_force_n[leg] > on_n_;
      slip_[leg] = 0;
      pending_slip_[leg] = 0;
      low_steps_[std::size_t(leg)] = 0;
    }
  }

  // After each step (its time step is the states' own); `phase_ended(leg, slip)` when a contact phase ends.
  template <class PhaseEnded>
  void update(const MeasuredState& m, PhaseEnded&& phase_ended) {
    for (int leg = 0; leg < kLegs; ++leg) {
      const std::size_t l = std::size_t(leg);
      const double fz = m.foot_normal_force_n[leg];
      if (!contact_[l]) {
        contact_[l] = fz > on_n_;
        continue;
      }
      const double slide = contactPointSlide(previous_, m, leg, radius_, ground_);
      if (fz > off_n_) {
        slip_[leg] += pending_slip_[leg] + slide;
        pending_slip_[leg] = 0;
        low_steps_[l] = 0;
        continue;
      }
      if (++low_steps_[l] < bridge_) {
        pending_slip_[leg] += slide;
        continue;
      }
      phase_ended(leg, slip_[leg]);
      contact_[l] = false;
      slip_[leg] = pending_slip_[leg] = 0;
      low_steps_[l] = 0;
    }
    previous_ = m;
  }

  // In contact, a dropout shorter than the bridge included.
  const std::array<bool, kLegs>& contact() const { return contact_; }
  const Eigen::Vector4d& slip() const { return slip_; }

 private:
  double radius_, on_n_, off_n_;
  GroundPlane ground_;
  int bridge_;
  MeasuredState previous_;
  std::array<bool, kLegs> contact_{};
  std::array<int, kLegs> low_steps_{};          // steps in a row under off_n_ while in contact
  Eigen::Vector4d slip_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d pending_slip_ = Eigen::Vector4d::Zero();  // slid during the current dropout
};

}  // namespace lw
