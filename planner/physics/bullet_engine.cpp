#include "bullet_engine.h"

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace lw {
namespace {

// Contact solver iterations per step; Bullet's default of 10 leaves the standing force sum a
// few per cent off while the contacts settle. 30 (from 50), then 20, gave the same default walk
// to the printed digit (the 50-window walk: 59, 60, then 62 contact breaks, the largest slide
// 6.6-6.7 mm); 20 runs 11-14 % faster than 30 (`latentwalk bench`).
constexpr int kSolverIterations = 20;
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

// The robot as a btMultiBody (docs/method.md, "Engines"): one body per moving URDF body, each in its
// principal CoM frame, with the collision primitives and the foot spheres as compound shapes.
class BulletEngine final : public PhysicsEngine {
 public:
  double dt_;
  std::array<PrincipalFrame, kBodies> frames;
  std::array<Eigen::Vector3d, kLegs> foot_in_shank_frame;  // foot centre in the shank's CoM frame
  std::array<int, kLegs> foot_child_index{};                // the foot sphere within the shank compound

  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  std::unique_ptr<btStaticPlaneShape> ground_shape;
  std::unique_ptr<btRigidBody> ground;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::array<std::unique_ptr<btCompoundShape>, kBodies> compounds;
  std::array<std::unique_ptr<btMultiBodyLinkCollider>, kBodies> colliders;
  btAlignedObjectArray<btQuaternion> scratch_rotations;
  btAlignedObjectArray<btVector3> scratch_origins;

  double time = 0;
  FootPositions foot_force = FootPositions::Zero();  // ground on each foot sphere, world
  Eigen::Vector3d base_force = Eigen::Vector3d::Zero();   // world, at the base CoM (a push)
  Eigen::Vector3d base_torque = Eigen::Vector3d::Zero();  // world, about the base CoM

  BulletEngine(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground_plane)
      : PhysicsEngine(config, ground_plane), dt_(dt_s) {
    world.setGravity(btVector3(0, 0, -config.gravity));
    world.getSolverInfo().m_numIterations = kSolverIterations;

    addGround(config, ground_plane);
    addMultiBody(model);
    addCollisionShapes(model);
    setState(JointVector::Zero(), Eigen::Isometry3d::Identity());
  }

  // The ground plane through the origin, its normal as ground_plane.h turns it.
  void addGround(const RobotConfig& config, const GroundPlane& ground_plane) {
    ground_shape = std::make_unique<btStaticPlaneShape>(toBullet(ground_plane.normal()), 0);
    btRigidBody::btRigidBodyConstructionInfo ground_info(0, nullptr, ground_shape.get());
    ground = std::make_unique<btRigidBody>(ground_info);
    ground->setFriction(config.friction_coefficient);
    ground->setRestitution(0);
    world.addRigidBody(ground.get(), int(btBroadphaseProxy::StaticFilter),
                       int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter));
  }

  // The base and the 12 revolute links, Bullet's frames at each body's CoM on its principal axes.
  void addMultiBody(const RobotModel& model) {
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
  }

  // Each body's collision primitives in one compound (the feet: the config's sphere), one
  // collider a body, colliding with the ground only.
  void addCollisionShapes(const RobotModel& model) {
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
  }

  ~BulletEngine() override {
    for (auto& collider : colliders) world.removeCollisionObject(collider.get());
    world.removeMultiBody(body.get());
    world.removeRigidBody(ground.get());
  }

  void setState(const JointVector& q, const Eigen::Isometry3d& base_in_world) override {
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
    clearApplied();
    foot_force.setZero();
    base_force.setZero();
    base_torque.setZero();
  }
  void setBaseForce(const Eigen::Vector3d& force_in_world, const Eigen::Vector3d& torque_in_world) override {
    base_force = force_in_world;
    base_torque = torque_in_world;
  }

  // The ground's force on each foot sphere from the solver's impulses of the last step: the
  // normal impulse along the manifold normal and the two friction impulses along their
  // directions (Bullet's normal points from body 1 to body 0).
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
        if (child != foot_child_index[leg]) continue;
        const btVector3 impulse = pt.m_normalWorldOnB * pt.getAppliedImpulse() + pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                  pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
        foot_force.col(leg) += (robot_is_0 ? 1.0 : -1.0) * fromBullet(impulse) / dt_;
      }
    }
  }

  PhysicsEngineKind kind() const override { return PhysicsEngineKind::Bullet; }
  double dt() const override { return dt_; }
  double totalMass() const override {
    double mass = body->getBaseMass();
    for (int j = 0; j < body->getNumLinks(); ++j) mass += body->getLink(j).m_mass;
    return mass;
  }

  MeasuredState state() const override {
    MeasuredState m;
    m.time_s = time;
    joints(m.q, m.qd);
    const Eigen::Isometry3d com_frame = fromBullet(body->getBaseWorldTransform());
    m.base_in_world = com_frame * frames[0].body_to_frame.inverse();
    m.base_angular_velocity_in_world = fromBullet(body->getBaseOmega());
    m.base_velocity_in_world = fromBullet(body->getBaseVel()) +
                               m.base_angular_velocity_in_world.cross(m.base_in_world.translation() - com_frame.translation());
    for (int leg = 0; leg < kLegs; ++leg) {
      m.feet_in_world.col(leg) = fromBullet(body->localPosToWorld(shankLink(leg), toBullet(foot_in_shank_frame[leg])));
      const int b = 1 + shankLink(leg);
      m.shank_rotation_in_world[std::size_t(leg)] =
          fromBullet(colliders[std::size_t(b)]->getWorldTransform()).linear() * frames[std::size_t(b)].body_to_frame.linear().transpose();
    }
    m.foot_force_in_world = foot_force;
    m.foot_normal_force_n = normalForces(foot_force);
    return m;
  }

 protected:
  void advance(const JointVector& torque) override {
    body->clearForcesAndTorques();
    // The base link's frame is its centre of mass (see toBullet's frames): the force has no moment.
    if (base_force.squaredNorm() > 0) body->addBaseForce(toBullet(base_force));
    if (base_torque.squaredNorm() > 0) body->addBaseTorque(toBullet(base_torque));
    for (int j = 0; j < kJoints; ++j) body->addJointTorque(j, torque[j]);
    world.stepSimulation(dt_, 0, dt_);
    time += dt_;
    measureFootForces();
  }
  void joints(JointVector& q, JointVector& qd) const override {
    for (int j = 0; j < kJoints; ++j) {
      q[j] = body->getJointPos(j);
      qd[j] = body->getJointVel(j);
    }
  }
};

}  // namespace

std::unique_ptr<PhysicsEngine> makeBulletEngine(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground) {
  return std::make_unique<BulletEngine>(model, config, dt_s, ground);
}

}  // namespace lw
