#include "test_support.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "asset_paths.h"
#include "process_setup.h"
#include "robot_path.h"
#include "sampling.h"
#include "self_collision.h"

namespace lw::test {
namespace {
// As the executables do (process_setup.h): MuJoCo's warnings to stderr, not MUJOCO_LOG.TXT.
[[maybe_unused]] const bool kMujocoWarningsToStderr = (app::sendMujocoWarningsToStderr(), true);
}  // namespace
const RobotConfig& robotConfig() {
  static const RobotConfig config = loadRobotConfig(robotConfigPath(app::assetsDirectory(), kDefaultRobot));
  return config;
}
const RobotModel& robotModel() {
  static const RobotModel model = [] {
    const std::string package = findRobotPackage("", robotConfig(), app::robotPackageFolders());
    return loadRobotModel(package + "/" + robotConfig().urdf_relative_path, package, robotConfig());
  }();
  return model;
}
Snapshot nominalStance() {
  SelfCollisionChecker checker(robotModel(), robotConfig().self_collision_excluded_pairs);
  SamplingContext ctx{robotModel(), robotConfig(), checker};
  return *nominalSnapshot(ctx);
}
const RobotConfig& robotConfig(const std::string& name) {
  static std::map<std::string, std::unique_ptr<RobotConfig>> configs;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto& c = configs[name];
  if (!c) c = std::make_unique<RobotConfig>(loadRobotConfig(robotConfigPath(app::assetsDirectory(), name)));
  return *c;
}
const RobotModel& robotModel(const std::string& name) {
  static std::map<std::string, std::unique_ptr<RobotModel>> models;
  static std::mutex mutex;
  const RobotConfig& config = robotConfig(name);
  std::lock_guard<std::mutex> lock(mutex);
  auto& m = models[name];
  if (!m) {
    const std::string package = findRobotPackage("", config, app::robotPackageFolders());
    m = std::make_unique<RobotModel>(loadRobotModel(package + "/" + config.urdf_relative_path, package, config));
  }
  return *m;
}
const Dataset& smallDataset() {
  static const Dataset data = [] {
    GenerationOptions g;
    g.samples = 2000;
    g.seed = 17;
    g.threads = 2;
    return generateDataset(robotModel(), robotConfig(), g);
  }();
  return data;
}
const TrainedModel& smallModel() {
  static const TrainedModel model = [] {
    TrainOptions o;
    o.epochs = 3;
    o.batch = 128;
    o.seed = 4;
    o.threads = 2;
    return trainModels(smallDataset(), robotConfig().hash, o);
  }();
  return model;
}
Eigen::Isometry3d urdfLinkPose(const std::string& link_name, const JointVector& q) {
  return urdfLinkPose(robotModel(), robotConfig(), link_name, q);
}

Eigen::Isometry3d urdfLinkPose(const RobotModel& model, const RobotConfig& config, const std::string& link_name, const JointVector& q) {
  static std::map<std::string, urdf::ModelInterfaceSharedPtr> parsed;
  static std::mutex mutex;
  urdf::ModelInterfaceSharedPtr urdf;
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto& entry = parsed[model.urdf_path];
    if (!entry) {
      console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
      entry = urdf::parseURDFFile(model.urdf_path);
    }
    urdf = entry;
  }
  if (!urdf) throw std::runtime_error("cannot parse the URDF");
  auto toIsometry = [](const urdf::Pose& p) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
    t.translation() << p.position.x, p.position.y, p.position.z;
    return t;
  };
  const urdf::LinkConstSharedPtr link = urdf->getLink(link_name);
  if (!link) throw std::runtime_error("no URDF link " + link_name);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (urdf::LinkConstSharedPtr l = link; l->getParent(); l = l->getParent()) {
    const urdf::Joint& joint = *l->parent_joint;
    Eigen::Isometry3d step = toIsometry(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::REVOLUTE) {
      int index = -1;
      for (int j = 0; j < kJoints; ++j)
        if (config.naming.jointName(j / kJointsPerLeg, j % kJointsPerLeg) == joint.name) index = j;
      if (index < 0) throw std::runtime_error("unknown revolute joint " + joint.name);
      step.rotate(Eigen::AngleAxisd(q[index], Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z).normalized()));
    }
    pose = step * pose;
  }
  return pose;
}
}  // namespace lw::test
