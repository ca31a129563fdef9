// Where a commanded pose stands in the world (the studio's live AM, moved out of the studio by
// the Shape issue): the base placed so that the commanded feet that stood best match where they
// stand; a foot is on the ground when it is within a tolerance of it (so a lifted foot that AM
// puts down counts, and one it lifts does not); a standing foot that lifts leaves the base to the
// feet that stay; a touch-down anchors the foot where it lands, on the ground.
#pragma once
#include <Eigen/Geometry>
#include <optional>

#include "robot_config.h"
#include "robot_model.h"

namespace lw {

struct PlacedPose {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // world
  ContactSet contact{};
};

// `feet_world` holds where the standing feet stand (world) and gains a touch-down's anchor.
// `allowed`, when given (a stance goal's predicted contacts), keeps the feet it lifts lifted.
// With fewer than three feet to fit to, the base stays `previous_base`.
PlacedPose placeCommandedPose(const RobotModel& model, const RobotConfig& config, const JointVector& q, const Eigen::Isometry3d& previous_base,
                              const ContactSet& previous_contact, FootPositions& feet_world, const std::optional<ContactSet>& allowed,
                              double tolerance_m);

}  // namespace lw
