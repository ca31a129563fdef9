// A frame's content as plain data: the robot's pose in the world and the overlays drawn with
// it (support polygon and its shrunk copy, CoM and its ground projection, contact forces,
// foot targets, a trail). Built from a Snapshot; drawn by Renderer.
#pragma once
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "ground_plane.h"
#include "robot_model.h"
#include "snapshot.h"

namespace lw::render {

struct SceneOverlays {
  std::vector<Eigen::Vector3d> support_polygon;         // world, on the ground
  std::vector<Eigen::Vector3d> support_polygon_margin;  // shrunk by the margin
  bool show_com = false;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // world
  bool com_inside = true;
  double com_ground_z = 0;  // the ground's height under the CoM (0 on level ground)
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> forces;  // origin, force (N), world
  std::vector<Eigen::Vector3d> foot_targets;                        // world
  std::vector<Eigen::Vector3d> trail;                               // world, oldest first
  // A push on the body (a closed-loop run's): drawn as a red arrow ending at push_at (world).
  Eigen::Vector3d push_at = Eigen::Vector3d::Zero();
  Eigen::Vector3d push_force = Eigen::Vector3d::Zero();  // N, world; zero: none
  // A walk's goal (`walk --goal`): a green disc on the ground with an arrow along its heading.
  bool show_goal = false;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();          // world, on the ground
  Eigen::Vector3d goal_heading = Eigen::Vector3d::UnitX();  // world, unit, along the ground
};

struct Scene {
  Eigen::Isometry3d base_in_world = Eigen::Isometry3d::Identity();
  lw::BodyPoses bodies_in_base;
  Eigen::Vector3f tint{0.9f, 0.15f, 0.1f};
  float tint_strength = 0.0f;  // 0: the meshes' own colours
  SceneOverlays overlays;
  bool grid = true;
  bool shadow = true;
  lw::GroundPlane ground;  // drawn inclined, the shadow cast onto it (ground_plane.h)
};

struct SceneOptions {
  bool support_polygon = true;
  double margin = 0.0;  // area margin of the shrunk polygon (0: none drawn)
  bool com = true;
  bool forces = true;
  bool tint_unstable = true;
  lw::GroundPlane ground;  // the polygon and the CoM's foot are drawn on it
};

// The robot of a snapshot, placed at its base pose, with overlays computed from its geometry.
Scene sceneFromSnapshot(const lw::RobotModel& model, const lw::Snapshot& snapshot, const SceneOptions& options = {});

}  // namespace lw::render
