// Trajectory CSV files shared by evaluate (AM episodes), walk and render/simulate: per tick
// `tick`, `t`, `p_stable`, optionally `stance_pred`, then the dataset CSV columns (without
// `split`) of the state. Reading checks every column and value and names what is wrong.
#pragma once
#include "ground_plane.h"
#include <stdexcept>
#include <string>
#include <vector>

#include "robot_config.h"
#include "snapshot.h"

namespace lw {

struct TrajectoryError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct TrajectoryTick {
  int tick = 0;
  double time = 0;
  double p_stable = 0;
  int stance_pred = -1;
  Snapshot state;
};

struct Trajectory {
  bool has_stance_pred = false;
  std::vector<TrajectoryTick> ticks;
};

// A snapshot for a commanded (decoded) feature vector: the features as given, the CoM from
// the joint angles, the LP verdict of that geometry with `contact` (on `ground`: its normal
// turned into the base by the world pose), and a world base pose.
Snapshot snapshotFromFeatures(const RobotModel& model, const RobotConfig& config, const FeatureVector& x,
                              const ContactSet& contact, int stance, const Eigen::Isometry3d& base_in_world,
                              const GroundPlane& ground = {});

std::vector<std::string> trajectoryColumnNames(bool with_stance_pred);
std::string trajectoryCsv(const Trajectory& trajectory);
void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory);
Trajectory parseTrajectoryCsv(const std::string& text, const std::string& origin);
Trajectory readTrajectoryCsv(const std::string& path);

}  // namespace lw
