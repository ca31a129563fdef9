#include "model_mismatch.h"

#include "random.h"

namespace lw {

ModelMismatch drawModelMismatch(std::uint64_t seed, const ModelMismatchRanges& r) {
  ModelMismatch m;
  m.seed = seed;
  Rng rng(seed ^ 0x6d69736d61746368ull);  // "mismatch": a stream of its own, not the dataset's
  for (int b = 0; b < kBodies; ++b) {
    m.mass_scale[std::size_t(b)] = rng.uniform(1 - r.mass_scale, 1 + r.mass_scale);
    for (int a = 0; a < 3; ++a) m.com_shift[std::size_t(b)][a] = rng.uniform(-r.com_shift_m, r.com_shift_m);
  }
  m.friction_coefficient = rng.uniform(r.friction_low, r.friction_high);
  for (int j = 0; j < kJoints; ++j) m.motor_strength[j] = rng.uniform(1 - r.motor_strength, 1 + r.motor_strength);
  return m;
}

RobotModel mismatchedModel(const RobotModel& model, const ModelMismatch& mismatch) {
  RobotModel out = model;
  out.total_mass = 0;
  for (int b = 0; b < kBodies; ++b) {
    const double s = mismatch.mass_scale[std::size_t(b)];
    out.body_mass[std::size_t(b)] *= s;
    out.body_inertia[std::size_t(b)] *= s;
    out.body_com[std::size_t(b)] += mismatch.com_shift[std::size_t(b)];
    out.total_mass += out.body_mass[std::size_t(b)];
  }
  return out;
}

RobotConfig mismatchedConfig(const RobotConfig& config, const ModelMismatch& mismatch) {
  RobotConfig out = config;
  out.friction_coefficient = mismatch.friction_coefficient;
  return out;
}

std::unique_ptr<PhysicsEngine> makeMismatchedEngine(PhysicsEngineKind kind, const RobotModel& model, const RobotConfig& config,
                                                    const ModelMismatch& mismatch, double dt_s, const GroundPlane& ground) {
  auto engine = makePhysicsEngine(kind, mismatchedModel(model, mismatch), mismatchedConfig(config, mismatch), dt_s, ground);
  engine->setMotorStrength(mismatch.motor_strength);
  return engine;
}

void LatencyBuffer::push(const MeasuredState& m, const JointVector& applied_torque) {
  states_.emplace_back(m, applied_torque);
  while (int(states_.size()) > delay_ + 1) states_.pop_front();
}

MeasuredState LatencyBuffer::delayedWithJointsOf(const MeasuredState& now) const {
  MeasuredState m = delayed();
  m.q = now.q;
  m.qd = now.qd;
  return m;
}

}  // namespace lw
