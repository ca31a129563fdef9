// What `latentwalk evaluate` and `latentwalk reproduce` write of Table I's experiment
// (planner/control/disturbance_rejection.h): results.json with the paper's own figures beside
// ours, table1.md and tradeoff.md. The paper's Table I is one data file,
// assets/paper/table_one.json, read here. Reports live in the app; the planner returns results.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "disturbance_rejection.h"

namespace lw::app {

// The paper's Table I (ANYmal B at 12 rad/s): latent_am and input_am, each with
// success_by_margin (fractions keyed "0" ... "31"), dyn_feasible and success_and_feasible.
// Read once from assets/paper/table_one.json; throws std::runtime_error naming the file when it
// is missing or malformed.
const nlohmann::json& paperTableOne();

// A method's record in results.json (proportions as {p, lo, hi, n}; time_to_stable_median_s
// null when no episode ended stable).
nlohmann::json methodJson(const MethodSummary& summary);
// results.json's figures of a report: each method's record, the latent variance analysis, the
// kernel-PCA map's size, the robot and its velocity limits.
nlohmann::json disturbanceResults(const DisturbanceReport& report, const RobotConfig& config);
// results.json's "tradeoff": each method's points (a NaN time is null).
nlohmann::json tradeoffJson(const std::vector<TradeoffPoint>& points);
// results.json: disturbanceResults and the paper's figures under "paper".
nlohmann::json tableOneResults(const DisturbanceReport& report, const RobotConfig& config);
// Our Table I beside the paper's, with intervals, plus feasibility rows.
std::string tableOneMarkdown(const nlohmann::json& results);
std::string tradeoffMarkdown(const std::vector<TradeoffPoint>& points);

}  // namespace lw::app
