// Self-collision of the robot with Bullet on the URDF's collision primitives (boxes,
// cylinders, spheres), one compound shape per body. Parent-child bodies and the pairs listed
// in the robot config are excluded. Not thread-safe: one checker per thread.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "robot_model.h"

namespace lw {

class SelfCollisionChecker {
 public:
  SelfCollisionChecker(const RobotModel& model, const std::vector<std::pair<std::string, std::string>>& excluded_pairs);
  ~SelfCollisionChecker();
  SelfCollisionChecker(const SelfCollisionChecker&) = delete;
  SelfCollisionChecker& operator=(const SelfCollisionChecker&) = delete;

  bool inCollision(const BodyPoses& poses_in_base);
  // Every pair of bodies (indices into model.body_names) whose primitives penetrate.
  std::vector<std::pair<int, int>> collidingPairs(const BodyPoses& poses_in_base);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lw
