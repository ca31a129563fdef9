// Model mismatch and faults for physics runs (the Closed loop issue): the engine simulates a
// robot that differs from the one the controllers know. A draw scales each body's mass (and its
// inertia with it) by up to +-15 %, moves its centre of mass by up to 1 cm along each axis, draws
// the ground's friction coefficient in [0.4, 1.0] and each motor's strength (the torque it
// delivers per torque commanded) within +-10 %; deterministic per seed. The latency buffer
// delays what a controller sees of the state. Controllers keep the nominal model.
#pragma once
#include <cstdint>
#include <deque>

#include "physics_engine.h"
#include "robot_config.h"
#include "robot_model.h"

namespace lw {

struct ModelMismatchRanges {
  double mass_scale = 0.15;        // each body's mass x U(1 - s, 1 + s)
  double com_shift_m = 0.01;       // each axis of each body's CoM + U(-d, d)
  double friction_low = 0.4, friction_high = 1.0;
  double motor_strength = 0.10;    // each joint's delivered torque x U(1 - s, 1 + s)
};

struct ModelMismatch {
  std::uint64_t seed = 0;
  std::array<double, kBodies> mass_scale{};
  std::array<Eigen::Vector3d, kBodies> com_shift{};
  double friction_coefficient = 0.5;
  JointVector motor_strength = JointVector::Ones();
};

ModelMismatch drawModelMismatch(std::uint64_t seed, const ModelMismatchRanges& ranges = {});

// The robot the engine simulates: masses, inertias and CoMs of `model`, friction of `config`
// changed by the draw (the total mass recomputed).
RobotModel mismatchedModel(const RobotModel& model, const ModelMismatch& mismatch);
RobotConfig mismatchedConfig(const RobotConfig& config, const ModelMismatch& mismatch);

// An engine of the mismatched robot, its motors' strength set.
std::unique_ptr<PhysicsEngine> makeMismatchedEngine(PhysicsEngineKind kind, const RobotModel& model, const RobotConfig& config,
                                                    const ModelMismatch& mismatch, double dt_s, const GroundPlane& ground = {});

// What a controller sees `delay_steps` physics steps late: push each step's state, read the one
// that many steps back (the oldest there is while the buffer fills). Joint angles and speeds come
// from `now` when `joints_now` (encoders at the joints; the base and contact estimate lags).
class LatencyBuffer {
 public:
  explicit LatencyBuffer(int delay_steps) : delay_(std::max(0, delay_steps)) {}
  void push(const MeasuredState& m, const JointVector& applied_torque);
  const MeasuredState& delayed() const { return states_.front().first; }
  const JointVector& delayedTorque() const { return states_.front().second; }
  MeasuredState delayedWithJointsOf(const MeasuredState& now) const;
  int delaySteps() const { return delay_; }

 private:
  int delay_;
  std::deque<std::pair<MeasuredState, JointVector>> states_;
};

}  // namespace lw
