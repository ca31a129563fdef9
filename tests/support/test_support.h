// Shared fixtures for the tests: the real ANYmal C model, loaded once; a small generated
// dataset and a small model trained on it in a few epochs (for the AM and experiment tests).
#pragma once
#include "asset_paths.h"
#include "robot_config.h"
#include "robot_model.h"
#include "snapshot.h"
#include "training.h"

namespace lw::test {
const RobotConfig& robotConfig();
const RobotModel& robotModel();
// Any robot of assets/robots/ by name (anymal_c, anymal_b, go1), loaded once per process.
const RobotConfig& robotConfig(const std::string& name);
const RobotModel& robotModel(const std::string& name);
// 2000 samples (seed 17), 20 % test split; generated once per process.
// ANYmal C's nominal stance (sampling.h's nominalSnapshot), standing where it was solved.
Snapshot nominalStance();
const Dataset& smallDataset();
// Trained on smallDataset() for 3 epochs (seed 4, batch 128); once per process.
const TrainedModel& smallModel();
// A link's pose in the base frame for joint angles q, by walking the URDF (parsed here with
// urdfdom, independently of RobotModel) from the link up to the base.
Eigen::Isometry3d urdfLinkPose(const std::string& link, const JointVector& q);
// The same for any robot: its URDF, joints found by the config's naming.
Eigen::Isometry3d urdfLinkPose(const RobotModel& model, const RobotConfig& config, const std::string& link, const JointVector& q);
}  // namespace lw::test
