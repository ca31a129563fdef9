// The push experiment's figures (`latentwalk push`, `merge`): success against impulse per method
// and engine with Wilson intervals (fig8_push_recovery.png) and the reliability diagram of the
// latent stability predictor on observed states (fig9_calibration.png), drawn from results.json.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "push_recovery.h"
#include "robot_config.h"

namespace lw::app {

// Returns the files written in out_dir.
std::vector<std::string> writePushFigures(const nlohmann::json& results, const std::string& out_dir);

// Every output of a set of trials: push_report.h's files, then the figures.
void writePushOutputs(const std::vector<PushTrialResult>& results, const RobotConfig& config, const nlohmann::json& run,
                      const std::string& out_dir);

}  // namespace lw::app
