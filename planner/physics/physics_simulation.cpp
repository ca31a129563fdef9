#include "physics_simulation.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "kinematics.h"
#include "statics.h"

namespace lw {
namespace {

// Contact solver iterations per step; Bullet's default of 10 leaves the standing force sum a
// few per cent off while the contacts settle.
constexpr int kSolverIterations = 50;
constexpr double kRobotFriction = 1.0;  // Bullet multiplies it with the ground's mu

btVector3 toBullet(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d fromBullet(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btQuaternion toBullet(const Eigen::Quaterniond& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
btTransform toBullet(const Eigen::Isometry3d& t) {
  return btTransform(toBullet(Eigen::Quaterniond(t.linear()).normalized()), toBullet(Eigen::Vector3d(t.translation())));
}
Eigen::Isometry3d fromBullet(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  out.translation() = fromBullet(t.getOrigin());
  return out;
}

// btMultiBody wants each body's frame at its CoM along its principal axes: the body-to-that-
// frame transform and the diagonal inertia.
struct PrincipalFrame {
  Eigen::Isometry3d body_to_frame = Eigen::Isometry3d::Identity();
  Eigen::Vector3d inertia_diagonal = Eigen::Vector3d::Zero();
};

PrincipalFrame principalFrame(const RobotModel& model, int body) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(model.body_inertia[body]);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // a proper rotation
  PrincipalFrame f;
  f.body_to_frame.linear() = axes;
  f.body_to_frame.translation() = model.body_com[body];
  f.inertia_diagonal = eig.eigenvalues().cwiseMax(0.0);
  return f;
}

int shankLink(int leg) { return kJointsPerLeg * leg + 2; }  // link index = joint index

void rollPitch(const Eigen::Matrix3d& r, double& roll, double& pitch) {
  roll = std::atan2(r(2, 1), r(2, 2));
  pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
}

}  // namespace

struct PhysicsSimulation::Impl {
  double dt;
  double torque_limit;
  std::array<PrincipalFrame, kBodies> frames;
  std::array<Eigen::Vector3d, kLegs> foot_in_shank_frame;  // foot centre in the shank's CoM frame
  std::array<int, kLegs> foot_child_index{};                // the foot sphere within the shank compound

  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  std::unique_ptr<btRigidBody> ground;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::array<std::unique_ptr<btCompoundShape>, kBodies> compounds;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, kBodies> colliders;
  btAlignedObjectArray<btQuaternion> scratch_rotations;
  btAlignedObjectArray<btVector3> scratch_origins;

  double time = 0;
  JointVector applied = JointVector::Zero();
  Eigen::Vector4d foot_force = Eigen::Vector4d::Zero();

  Impl(const RobotModel& model, const RobotConfig& config, double dt_s) : dt(dt_s), torque_limit(config.torque_limit_nm) {
    world.setGravity(btVector3(0, 0, -config.gravity));
    world.getSolverInfo().m_numIterations = kSolverIterations;

    btRigidBody::btRigidBodyConstructionInfo ground_info(0, nullptr, &ground_shape);
    ground = std::make_unique<btRigidBody>(ground_info);
    ground->setFriction(config.friction_coefficient);
    ground->setRestitution(0);
    world.addRigidBody(ground.get(), int(btBroadphaseProxy::StaticFilter),
                       int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter));

    for (int b = 0; b < kBodies; ++b) frames[b] = principalFrame(model, b);
    body = std::make_unique<btMultiBody>(kJoints, model.body_mass[0], toBullet(frames[0].inertia_diagonal), false, false);
    for (int j = 0; j < kJoints; ++j) {
      const JointSpec& joint = model.joints[j];
      const int parent_body = RobotModel::parentBody(j), child_body = 1 + j;
      const Eigen::Matrix3d& rp = frames[parent_body].body_to_frame.linear();
      const Eigen::Matrix3d& rc = frames[child_body].body_to_frame.linear();
      const Eigen::Vector3d& cp = frames[parent_body].body_to_frame.translation();
      const Eigen::Vector3d& cc = frames[child_body].body_to_frame.translation();
      const Eigen::Matrix3d& joint_rotation = joint.parent_body_to_joint.linear();
      // The child body frame is the joint frame turned by q; Bullet's frames are the CoM frames.
      const Eigen::Matrix3d parent_to_child_at_zero = rc.transpose() * joint_rotation.transpose() * rp;
      const Eigen::Vector3d axis_in_child = rc.transpose() * joint.axis;
      const Eigen::Vector3d parent_com_to_pivot = rp.transpose() * (joint.parent_body_to_joint.translation() - cp);
      const Eigen::Vector3d pivot_to_child_com = rc.transpose() * cc;
      body->setupRevolute(j, model.body_mass[child_body], toBullet(frames[child_body].inertia_diagonal), parent_body - 1,
                          toBullet(Eigen::Quaterniond(parent_to_child_at_zero).normalized()), toBullet(axis_in_child),
                          toBullet(parent_com_to_pivot), toBullet(pivot_to_child_com), true);
    }
    body->finalizeMultiDof();
    body->setLinearDamping(0);
    body->setAngularDamping(0);
    body->setHasSelfCollision(false);
    body->setCanSleep(false);
    world.addMultiBody(body.get());

    for (int b = 0; b < kBodies; ++b) compounds[b] = std::make_unique<btCompoundShape>();
    auto addShape = [&](int b, const Eigen::Isometry3d& body_to_shape, std::unique_ptr<btCollisionShape> shape) {
      const int index = compounds[b]->getNumChildShapes();
      compounds[b]->addChildShape(toBullet(frames[b].body_to_frame.inverse() * body_to_shape), shape.get());
      shapes.push_back(std::move(shape));
      return index;
    };
    for (int leg = 0; leg < kLegs; ++leg) {
      const int b = 1 + shankLink(leg);
      foot_in_shank_frame[leg] = frames[b].body_to_frame.inverse() * model.shank_to_foot[leg].translation();
      Eigen::Isometry3d at_foot = Eigen::Isometry3d::Identity();
      at_foot.translation() = model.shank_to_foot[leg].translation();
      foot_child_index[leg] = addShape(b, at_foot, std::make_unique<btSphereShape>(model.foot_radius));
    }
    for (const CollisionPrimitive& prim : model.collisions) {
      // The URDF's own foot spheres are replaced by the config's foot sphere at <leg>_FOOT.
      const bool is_shank = prim.body >= 1 && (prim.body - 1) % kJointsPerLeg == 2;
      if (prim.type == CollisionPrimitive::Type::Sphere && is_shank) continue;
      switch (prim.type) {
        case CollisionPrimitive::Type::Box:
          addShape(prim.body, prim.body_to_shape, std::make_unique<btBoxShape>(toBullet(Eigen::Vector3d(prim.box_size / 2))));
          break;
        case CollisionPrimitive::Type::Cylinder:
          addShape(prim.body, prim.body_to_shape,
                   std::make_unique<btCylinderShapeZ>(btVector3(prim.radius, prim.radius, prim.length / 2)));
          break;
        case CollisionPrimitive::Type::Sphere:
          addShape(prim.body, prim.body_to_shape, std::make_unique<btSphereShape>(prim.radius));
          break;
      }
    }
    for (int b = 0; b < kBodies; ++b) {
      auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), b - 1);
      collider->setCollisionShape(compounds[b].get());
      collider->setFriction(kRobotFriction);
      collider->setRestitution(0);
      collider->setActivationState(DISABLE_DEACTIVATION);
      world.addCollisionObject(collider.get(), int(btBroadphaseProxy::DefaultFilter), int(btBroadphaseProxy::StaticFilter));
      if (b == 0)
        body->setBaseCollider(collider.get());
      else
        body->getLink(b - 1).m_collider = collider.get();
      colliders[b] = std::move(collider);
    }
    setState(JointVector::Zero(), Eigen::Isometry3d::Identity());
  }

  ~Impl() {
    for (auto& collider : colliders) world.removeCollisionObject(collider.get());
    world.removeMultiBody(body.get());
    world.removeRigidBody(ground.get());
  }

  void setState(const JointVector& q, const Eigen::Isometry3d& base_in_world) {
    body->setBaseWorldTransform(toBullet(base_in_world * frames[0].body_to_frame));
    body->setBaseVel(btVector3(0, 0, 0));
    body->setBaseOmega(btVector3(0, 0, 0));
    for (int j = 0; j < kJoints; ++j) {
      body->setJointPos(j, q[j]);
      body->setJointVel(j, 0);
    }
    body->clearForcesAndTorques();
    body->forwardKinematics(scratch_rotations, scratch_origins);
    body->updateCollisionObjectWorldTransforms(scratch_rotations, scratch_origins);
    world.updateAabbs();
    applied.setZero();
    foot_force.setZero();
  }

  void measureFootForces() {
    foot_force.setZero();
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
      const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
      const bool robot_is_0 = manifold->getBody1() == ground.get();
      const btCollisionObject* robot_side = robot_is_0 ? manifold->getBody0() : manifold->getBody1();
      if (!robot_is_0 && manifold->getBody0() != ground.get()) continue;
      const auto* collider = btMultiBodyLinkCollider::upcast(robot_side);
      if (!collider || collider->m_link < 0 || collider->m_link % kJointsPerLeg != 2) continue;
      const int leg = collider->m_link / kJointsPerLeg;
      for (int c = 0; c < manifold->getNumContacts(); ++c) {
        const btManifoldPoint& pt = manifold->getContactPoint(c);
        const int child = robot_is_0 ? pt.m_index0 : pt.m_index1;
        if (child == foot_child_index[leg]) foot_force[leg] += pt.getAppliedImpulse() / dt;
      }
    }
  }
};

PhysicsSimulation::PhysicsSimulation(const RobotModel& model, const RobotConfig& config, double dt_s) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) throw std::invalid_argument("physics time step must be positive");
  impl_ = std::make_unique<Impl>(model, config, dt_s);
}

PhysicsSimulation::~PhysicsSimulation() = default;

double PhysicsSimulation::multibodyMass() const {
  double mass = impl_->body->getBaseMass();
  for (int j = 0; j < impl_->body->getNumLinks(); ++j) mass += impl_->body->getLink(j).m_mass;
  return mass;
}

double PhysicsSimulation::dt() const { return impl_->dt; }

void PhysicsSimulation::setState(const JointVector& q, const Eigen::Isometry3d& base_in_world) {
  impl_->setState(q, base_in_world);
}

void PhysicsSimulation::step(const JointVector& q_target, const JointVector& qd_target, const JointVector& feedforward_nm,
                             const JointPdGains& gains) {
  Impl& s = *impl_;
  s.body->clearForcesAndTorques();
  for (int j = 0; j < kJoints; ++j) {
    const double q = s.body->getJointPos(j), qd = s.body->getJointVel(j);
    const double tau = gains.kp_nm_per_rad * (q_target[j] - q) + gains.kd_nm_s_per_rad * (qd_target[j] - qd) + feedforward_nm[j];
    s.applied[j] = std::clamp(tau, -s.torque_limit, s.torque_limit);
    s.body->addJointTorque(j, s.applied[j]);
  }
  s.world.stepSimulation(s.dt, 0, s.dt);
  s.time += s.dt;
  s.measureFootForces();
}

MeasuredState PhysicsSimulation::state() const {
  const Impl& s = *impl_;
  MeasuredState m;
  m.time_s = s.time;
  for (int j = 0; j < kJoints; ++j) {
    m.q[j] = s.body->getJointPos(j);
    m.qd[j] = s.body->getJointVel(j);
  }
  m.base_in_world = fromBullet(s.body->getBaseWorldTransform()) * s.frames[0].body_to_frame.inverse();
  for (int leg = 0; leg < kLegs; ++leg)
    m.feet_in_world.col(leg) = fromBullet(s.body->localPosToWorld(shankLink(leg), toBullet(s.foot_in_shank_frame[leg])));
  m.foot_normal_force_n = s.foot_force;
  return m;
}

const JointVector& PhysicsSimulation::appliedTorques() const { return impl_->applied; }

JointVector gravityFeedforwardTorques(const RobotModel& model, const RobotConfig& config, const JointVector& q,
                                      const Eigen::Quaterniond& base_in_world, const ContactSet& contact) {
  BodyPoses poses;
  bodyPoses(model, q, poses);
  FootPositions feet;
  LegJacobians jacobians;
  forwardKinematics(model, q, feet, &jacobians);
  const Eigen::Vector3d gravity_in_base = base_in_world.conjugate() * Eigen::Vector3d(0, 0, -config.gravity);
  const ContactForces forces =
      minimumNormContactForces(feet, contact, centerOfMass(model, poses), model.total_mass * gravity_in_base);
  JointVector tau = staticJointTorques(jacobians, forces);
  // The legs' own weight: tau_j -= sum over the bodies j moves of m_b g . (axis_j x (c_b - o_j)).
  for (int j = 0; j < kJoints; ++j) {
    const Eigen::Vector3d axis = poses[1 + j].linear() * model.joints[j].axis;
    const Eigen::Vector3d origin = poses[1 + j].translation();
    const int last_body_of_leg = 1 + kJointsPerLeg * (j / kJointsPerLeg) + 2;
    for (int b = 1 + j; b <= last_body_of_leg; ++b)
      tau[j] -= model.body_mass[b] * gravity_in_base.dot(axis.cross(poses[b] * model.body_com[b] - origin));
  }
  return tau;
}

Eigen::Isometry3d baseOnGround(const RobotModel& model, const Snapshot& state) {
  FootPositions feet;
  forwardKinematics(model, state.q, feet);
  const Eigen::Matrix3d rotation = state.base_orientation_in_world.normalized().toRotationMatrix();
  const bool any_contact = std::any_of(state.contact.begin(), state.contact.end(), [](bool c) { return c; });
  double lowest = 1e300;
  for (int leg = 0; leg < kLegs; ++leg)
    if (state.contact[leg] || !any_contact) lowest = std::min(lowest, (rotation * feet.col(leg)).z());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.linear() = rotation;
  base.translation() = Eigen::Vector3d(state.base_position_in_world.x(), state.base_position_in_world.y(), model.foot_radius - lowest);
  return base;
}

SimulationResult simulateTrajectory(const RobotModel& model, const RobotConfig& config, const Trajectory& trajectory,
                                    const SimulationOptions& options) {
  const auto& ticks = trajectory.ticks;
  if (ticks.empty()) throw std::invalid_argument("the trajectory has no ticks");
  for (std::size_t k = 1; k < ticks.size(); ++k)
    if (!(ticks[k].time > ticks[k - 1].time))
      throw std::invalid_argument("trajectory times must increase (tick " + std::to_string(ticks[k].tick) + ")");
  if (!(options.settle_seconds >= 0)) throw std::invalid_argument("settle time must not be negative");

  PhysicsSimulation sim(model, config, options.dt_s);
  SimulationResult result;
  result.min_base_height_m = 1e300;
  auto feedforward = [&](const Snapshot& s) -> JointVector {
    if (!options.gravity_feedforward) return JointVector::Zero();
    return gravityFeedforwardTorques(model, config, s.q, s.base_orientation_in_world, s.contact);
  };
  auto watch = [&](const MeasuredState& m) {
    double roll = 0, pitch = 0;
    rollPitch(m.base_in_world.linear(), roll, pitch);
    const double height = m.base_in_world.translation().z();
    result.min_base_height_m = std::min(result.min_base_height_m, height);
    result.max_roll_rad = std::max(result.max_roll_rad, std::abs(roll));
    result.max_pitch_rad = std::max(result.max_pitch_rad, std::abs(pitch));
    if (height < options.fall_height_m || std::abs(roll) > options.fall_angle_rad || std::abs(pitch) > options.fall_angle_rad)
      result.fell = true;
  };

  const Snapshot& first = ticks.front().state;
  sim.setState(first.q, baseOnGround(model, first));
  const Eigen::Vector3d settle_start = sim.state().base_in_world.translation();
  watch(sim.state());
  JointVector ff_previous = feedforward(first);
  const long settle_steps = std::lround(options.settle_seconds / options.dt_s);
  for (long s = 0; s < settle_steps; ++s) {
    sim.step(first.q, JointVector::Zero(), ff_previous, options.gains);
    watch(sim.state());
  }
  {
    SimulationRow row;
    row.tick = ticks.front().tick;
    row.time_s = ticks.front().time;
    row.q_planned = first.q;
    row.measured = sim.state();
    row.mean_foot_normal_force_n = row.measured.foot_normal_force_n;
    result.rows.push_back(row);
  }
  result.settle_drift_m = (sim.state().base_in_world.translation() - settle_start).norm();

  for (std::size_t k = 1; k < ticks.size(); ++k) {
    const Snapshot& from = ticks[k - 1].state;
    const Snapshot& to = ticks[k].state;
    const double span = ticks[k].time - ticks[k - 1].time;
    const long steps = std::max(1L, std::lround(span / options.dt_s));
    const JointVector qd_plan = options.plan_velocity_feedforward * (to.q - from.q) / span;
    const JointVector ff_next = feedforward(to);
    Eigen::Vector4d force_sum = Eigen::Vector4d::Zero();
    for (long s = 1; s <= steps; ++s) {
      const double alpha = double(s) / double(steps);
      sim.step(from.q + alpha * (to.q - from.q), qd_plan, ff_previous + alpha * (ff_next - ff_previous), options.gains);
      const MeasuredState m = sim.state();
      force_sum += m.foot_normal_force_n;
      watch(m);
    }
    ff_previous = ff_next;
    SimulationRow row;
    row.tick = ticks[k].tick;
    row.time_s = ticks[k].time;
    row.q_planned = to.q;
    row.measured = sim.state();
    row.mean_foot_normal_force_n = force_sum / double(steps);
    result.rows.push_back(row);
  }

  double squared = 0;
  for (const SimulationRow& row : result.rows) squared += (row.measured.q - row.q_planned).squaredNorm();
  result.tracking_rms_rad = std::sqrt(squared / double(result.rows.size() * kJoints));
  result.distance_m = result.rows.back().measured.base_in_world.translation().x() - result.rows.front().measured.base_in_world.translation().x();
  for (int leg = 0; leg < kLegs; ++leg) {
    std::size_t k = 0;
    while (k < ticks.size()) {
      if (!ticks[k].state.contact[leg]) {
        ++k;
        continue;
      }
      const Eigen::Vector2d anchor = result.rows[k].measured.feet_in_world.col(leg).head<2>();
      double slip = 0;
      for (; k < ticks.size() && ticks[k].state.contact[leg]; ++k)
        slip = std::max(slip, (result.rows[k].measured.feet_in_world.col(leg).head<2>() - anchor).norm());
      result.foot_slip_m += slip;
      result.foot_slip_max_m = std::max(result.foot_slip_max_m, slip);
      ++result.stance_phases;
    }
  }
  return result;
}

}  // namespace lw
