// Shared fixtures for the tests: the real ANYmal C model, loaded once.
#pragma once
#include "robot_config.h"
#include "robot_model.h"

namespace lw::test {
const RobotConfig& robotConfig();
const RobotModel& robotModel();
}  // namespace lw::test
