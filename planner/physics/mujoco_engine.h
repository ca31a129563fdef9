// The MuJoCo engine (MuJoCo 2.2.2, Debian libmujoco-dev): the robot written as MJCF from the
// RobotModel (a free-floating base, 12 hinges, each body's URDF frame, CoM and full inertia,
// the collision primitives and the foot spheres), on a plane with the config's friction,
// elliptic friction cones. Use it through PhysicsEngine.
#pragma once
#include <memory>
#include <string>

#include "physics_engine.h"

namespace lw {

std::unique_ptr<PhysicsEngine> makeMujocoEngine(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground);

// The MJCF the MuJoCo engine loads (for inspection: `mujoco-compile` and MuJoCo's viewer read it).
std::string mujocoModelXml(const RobotModel& model, const RobotConfig& config, double dt_s, const GroundPlane& ground = {});

}  // namespace lw
