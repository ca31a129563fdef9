// A foot's contact as the engine's own force decides it, with hysteresis, and the slide of its
// contact point over the ground while the contact lasts: what every physics run (a tracked plan,
// a push trial) reports as contacts, contact breaks and slip. Engine-agnostic.
#pragma once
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
// shank's rotation (finite differences over one step).
class ContactTracker {
 public:
  ContactTracker(double radius, double on_n, double off_n, const GroundPlane& ground = {})
      : radius_(radius), on_n_(on_n), off_n_(off_n), ground_(ground) {}

  void reset(const MeasuredState& m) {
    previous_ = m;
    for (int leg = 0; leg < kLegs; ++leg) {
      contact_[std::size_t(leg)] = m.foot_normal_force_n[leg] > on_n_;
      slip_[leg] = 0;
    }
  }

  // After each step (its time step is the states' own); `phase_ended(leg, slip)` when a contact phase ends.
  template <class PhaseEnded>
  void update(const MeasuredState& m, PhaseEnded&& phase_ended) {
    for (int leg = 0; leg < kLegs; ++leg) {
      const bool was = contact_[std::size_t(leg)];
      const double fz = m.foot_normal_force_n[leg];
      const bool now = was ? fz > off_n_ : fz > on_n_;
      if (was && now) {
        slip_[leg] += contactPointSlide(previous_, m, leg, radius_, ground_);
      }
      if (was && !now) {
        phase_ended(leg, slip_[leg]);
        slip_[leg] = 0;
      }
      contact_[std::size_t(leg)] = now;
    }
    previous_ = m;
  }

  const std::array<bool, kLegs>& contact() const { return contact_; }
  const Eigen::Vector4d& slip() const { return slip_; }

 private:
  double radius_, on_n_, off_n_;
  GroundPlane ground_;
  MeasuredState previous_;
  std::array<bool, kLegs> contact_{};
  Eigen::Vector4d slip_ = Eigen::Vector4d::Zero();
};

}  // namespace lw
