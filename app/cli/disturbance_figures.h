// The figures of `latentwalk evaluate` (paper Figs. 3-6), composed from a DisturbanceReport
// with render/plot.h. Returns the file names written into the output directory.
#pragma once
#include <string>
#include <vector>

#include "disturbance_rejection.h"

namespace lw::app {

std::vector<std::string> writeDisturbanceFigures(const DisturbanceReport& report, const Dataset& data,
                                                 const RobotConfig& config, const std::string& out_dir);

// Fig. 7 (ours): success at margins 0 and 31 % against median joint change and median time to
// stable, one line per AM method over its stop thresholds, one point per motion baseline.
void writeTradeoffFigure(const std::vector<TradeoffPoint>& points, const RobotConfig& config, const std::string& path);

}  // namespace lw::app
