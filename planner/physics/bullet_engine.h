// The Bullet engine (Bullet 3.24, double precision): the robot as a btMultiBody built from the
// RobotModel, not Bullet's URDF importer (docs/method.md, "Engines"). Use it through PhysicsEngine.
#pragma once
#include <memory>

#include "physics_engine.h"

namespace lw {

std::unique_ptr<PhysicsEngine> makeBulletEngine(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground);

}  // namespace lw
