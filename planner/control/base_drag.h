// Drag-perturbing a standing robot (the studio's "drag the body"): the base moves horizontally
// with the feet in contact fixed on the ground and the joints found by IK; an unreachable
// offset is clamped to the largest reachable fraction, so the result is always a valid pose.
#pragma once
#include <Eigen/Core>

#include "robot_config.h"
#include "snapshot.h"

namespace lw {

struct BaseDragResult {
  Snapshot snapshot;                                   // labelled (forces, torques, LP verdict)
  Eigen::Vector2d applied_offset = Eigen::Vector2d::Zero();  // world x y, m
  bool clamped = false;
};

// The feet of `start` in the world (forward kinematics of its joints at its base pose).
FootPositions feetInWorld(const RobotModel& model, const Snapshot& start);
// Moves the base of `start` by `offset_xy` (world, m). Swing feet keep their place in the base.
BaseDragResult dragBase(const RobotModel& model, const RobotConfig& config, const Snapshot& start,
                        const Eigen::Vector2d& offset_xy);

}  // namespace lw
