// The headless studio: the whole window drawn off-screen (OSMesa + our compiled ImGui OpenGL3
// backend, no platform backend) while a replay script feeds mouse and key events; screenshots
// are saved or compared with references; without a script, the drag-and-recover demo.
#pragma once
#include <string>

#include "studio_state.h"

namespace lw::app {

// Returns the process exit code (1 when a screenshot differs from its reference).
int runHeadlessStudio(StudioOptions options);

}  // namespace lw::app
