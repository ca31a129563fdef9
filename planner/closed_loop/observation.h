// The state x of the paper as a physics engine measures it, each control tick (the Closed loop
// issue): q as measured, the feet in the base frame by forward kinematics, tau the joint torques
// applied in the last step, lambda each foot's contact force from the engine turned into the
// base frame, gravity m g in the base frame from the base's measured orientation, and the
// measured contact set; optional Gaussian noise per feature group. The same definitions as the
// dataset's (snapshot.h), so the model and the LP judge an observed state as they judge a
// sampled one. Not a controller.
#pragma once
#include "physics_engine.h"
#include "random.h"
#include "robot_config.h"
#include "robot_model.h"
#include "snapshot.h"

namespace lw {

// Standard deviations per feature group (0: none), SI units.
struct SensorNoise {
  double q_rad = 0;
  double feet_m = 0;
  double tau_nm = 0;
  double lambda_n = 0;
  double gravity_n = 0;
  bool any() const { return q_rad > 0 || feet_m > 0 || tau_nm > 0 || lambda_n > 0 || gravity_n > 0; }
};

// The observed snapshot (stable and stance are left false / 0; the base pose is the measured
// one). `noise` draws from `rng` when any deviation is positive.
Snapshot observeState(const RobotModel& model, const RobotConfig& config, const MeasuredState& measured,
                      const JointVector& applied_torque_nm, const ContactSet& contact, const SensorNoise& noise = {},
                      Rng* rng = nullptr);

// The stability LP's verdict on an observed snapshot: its q, contact set and gravity direction.
bool observedStaticallyStable(const RobotModel& model, const RobotConfig& config, const Snapshot& observed);

}  // namespace lw
