#include "test_support.h"

#include "robot_path.h"

namespace lw::test {
const RobotConfig& robotConfig() {
  static const RobotConfig config = loadRobotConfig(defaultRobotConfigPath());
  return config;
}
const RobotModel& robotModel() {
  static const RobotModel model = [] {
    const std::string package = findRobotPackage("", robotConfig().urdf_relative_path);
    return loadRobotModel(package + "/" + robotConfig().urdf_relative_path, package, robotConfig());
  }();
  return model;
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
}  // namespace lw::test
