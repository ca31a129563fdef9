#include "self_collision.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>

namespace lw {
namespace {
btTransform toBullet(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(basis, btVector3(t.translation().x(), t.translation().y(), t.translation().z()));
}

struct BodyPairFilter : btOverlapFilterCallback {
  std::array<std::array<bool, kBodies>, kBodies> allowed{};
  bool needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const override {
    const auto* oa = static_cast<const btCollisionObject*>(a->m_clientObject);
    const auto* ob = static_cast<const btCollisionObject*>(b->m_clientObject);
    return allowed[oa->getUserIndex()][ob->getUserIndex()];
  }
};
}  // namespace

struct SelfCollisionChecker::Impl {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  BodyPairFilter filter;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCompoundShape>> compounds;
  std::array<std::unique_ptr<btCollisionObject>, kBodies> objects;
};

SelfCollisionChecker::SelfCollisionChecker(const RobotModel& model,
                                           const std::vector<std::pair<std::string, std::string>>& excluded_pairs)
    : impl_(std::make_unique<Impl>()) {
  auto& f = impl_->filter;
  for (auto& row : f.allowed) row.fill(true);
  for (int b = 0; b < kBodies; ++b) f.allowed[b][b] = false;
  for (int j = 0; j < kJoints; ++j) {
    int parent = RobotModel::parentBody(j), child = 1 + j;
    f.allowed[parent][child] = f.allowed[child][parent] = false;
  }
  auto bodyIndex = [&](const std::string& name) {
    auto it = std::find(model.body_names.begin(), model.body_names.end(), name);
    if (it == model.body_names.end()) throw RobotModelError("self-collision exclusion names unknown body '" + name + "'");
    return int(it - model.body_names.begin());
  };
  for (const auto& [a, b] : excluded_pairs) {
    int ia = bodyIndex(a), ib = bodyIndex(b);
    f.allowed[ia][ib] = f.allowed[ib][ia] = false;
  }
  impl_->world.getPairCache()->setOverlapFilterCallback(&f);

  for (int b = 0; b < kBodies; ++b) impl_->compounds.push_back(std::make_unique<btCompoundShape>());
  for (const CollisionPrimitive& prim : model.collisions) {
    std::unique_ptr<btCollisionShape> shape;
    switch (prim.type) {
      case CollisionPrimitive::Type::Box:
        shape = std::make_unique<btBoxShape>(btVector3(prim.box_size.x() / 2, prim.box_size.y() / 2, prim.box_size.z() / 2));
        break;
      case CollisionPrimitive::Type::Cylinder:
        shape = std::make_unique<btCylinderShapeZ>(btVector3(prim.radius, prim.radius, prim.length / 2));
        break;
      case CollisionPrimitive::Type::Sphere:
        shape = std::make_unique<btSphereShape>(prim.radius);
        break;
    }
    impl_->compounds[prim.body]->addChildShape(toBullet(prim.body_to_shape), shape.get());
    impl_->shapes.push_back(std::move(shape));
  }
  for (int b = 0; b < kBodies; ++b) {
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(impl_->compounds[b].get());
    obj->setUserIndex(b);
    impl_->world.addCollisionObject(obj.get());
    impl_->objects[b] = std::move(obj);
  }
}

SelfCollisionChecker::~SelfCollisionChecker() {
  for (auto& obj : impl_->objects) impl_->world.removeCollisionObject(obj.get());
}

std::vector<std::pair<int, int>> SelfCollisionChecker::collidingPairs(const BodyPoses& poses_in_base) {
  for (int b = 0; b < kBodies; ++b) impl_->objects[b]->setWorldTransform(toBullet(poses_in_base[b]));
  impl_->world.updateAabbs();
  impl_->world.performDiscreteCollisionDetection();
  std::vector<std::pair<int, int>> pairs;
  btDispatcher* dispatcher = impl_->world.getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      if (manifold->getContactPoint(c).getDistance() < 0) {
        int a = manifold->getBody0()->getUserIndex(), b = manifold->getBody1()->getUserIndex();
        pairs.emplace_back(std::min(a, b), std::max(a, b));
        break;
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return pairs;
}

bool SelfCollisionChecker::inCollision(const BodyPoses& poses_in_base) { return !collidingPairs(poses_in_base).empty(); }

}  // namespace lw
