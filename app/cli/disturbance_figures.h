// The figures of `latentwalk evaluate` (paper Figs. 3-6), composed from a DisturbanceReport
// with render/plot.h. Returns the file names written into the output directory.
#pragma once
#include <string>
#include <vector>

#include "disturbance_rejection.h"

namespace lw::app {

std::vector<std::string> writeDisturbanceFigures(const DisturbanceReport& report, const Dataset& data,
                                                 const RobotConfig& config, const std::string& out_dir);

}  // namespace lw::app
