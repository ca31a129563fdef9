// What `latentwalk push` and `latentwalk merge` write of push trials (planner/closed_loop/
// push_recovery.h): trials.csv and calibration.csv (the raw rows, which merge reads back, so a
// merged set is exactly the single run's), results.json (success per method, engine and impulse
// with Wilson intervals, medians, the calibration), push.md (laid out like Table I); the figures are
// app/cli/push_figures.h. Reports live in the app; the planner returns typed results.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "push_recovery.h"
#include "robot_config.h"

namespace lw::app {

std::string pushTrialsCsv(const std::vector<PushTrialResult>& results);
std::string pushCalibrationCsv(const std::vector<PushTrialResult>& results);
// Reads a trials.csv (and its calibration.csv beside it, when present) back; throws
// std::runtime_error naming the file and line on a bad one.
std::vector<PushTrialResult> readPushTrials(const std::string& trials_csv_path);

// results.json from the trials; `run` (the options and what the run drew) is stored as given.
nlohmann::json pushResults(const std::vector<PushTrialResult>& results, const RobotConfig& config, const nlohmann::json& run);
std::string pushMarkdown(const nlohmann::json& results);
// trials.csv, calibration.csv, results.json and push.md in out_dir (atomically, each file).
void writePushFiles(const std::vector<PushTrialResult>& results, const RobotConfig& config, const nlohmann::json& run,
                    const std::string& out_dir);

// An impulse as results.json keys it ("0.5").
std::string impulseKey(double impulse);

}  // namespace lw::app
