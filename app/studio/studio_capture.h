// Reading the studio's whole window back from the current GL framebuffer (glReadPixels, works
// with libGL and with OSMesa) for screenshots and the session's MP4 recording; write failures
// become a message in the window and the session goes on.
#pragma once
#include <opencv2/core.hpp>
#include <string>

#include "studio_state.h"

namespace lw::app {

cv::Mat readWindowBgr(int width, int height);  // top row first
// Services state.capture.screenshot_requested and state.capture.recording after a frame was drawn.
void serviceCapture(StudioState& s, int width, int height, const std::string& out_dir, double fps);
void stopRecording(StudioState& s);
// Applies a random drag of the body and releases it (the --auto-perturb load for fps).
void autoPerturb(StudioState& s, std::uint64_t seed);

}  // namespace lw::app
