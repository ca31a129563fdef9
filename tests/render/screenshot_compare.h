// Comparing a rendered image with a reference PNG in screenshots/: a pixel differs when any
// channel differs by more than `channel_tolerance`; the images match when at most
// `max_fraction` of the pixels differ. On a mismatch the actual and a difference image are
// written to the build's test output directory. LATENTWALK_UPDATE_SCREENSHOTS=1 rewrites the
// references instead.
#pragma once
#include <opencv2/core.hpp>
#include <string>

namespace lw::test {

struct ScreenshotTolerance {
  int channel_tolerance = 40;
  double max_fraction = 0.01;
};

struct ScreenshotResult {
  bool match = false;
  double fraction_differing = 1.0;
  std::string message;
};

ScreenshotResult compareWithReference(const cv::Mat& actual, const std::string& reference_name,
                                      const ScreenshotTolerance& tolerance = {});

}  // namespace lw::test
