// The flags of the studio, shared by `latentwalk studio` and `latentwalk-studio`.
#pragma once
#include <CLI/CLI.hpp>

#include "studio_state.h"

namespace lw::app {

void addStudioFlags(CLI::App& command, StudioOptions& o);

}  // namespace lw::app
