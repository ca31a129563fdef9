// Comparing a rendered image with a reference, as the screenshot tests of the renderer and of
// the studio do: a pixel differs when any channel differs by more than `channel_tolerance`;
// the images match when at most `max_fraction` of the pixels differ.
#pragma once
#include <opencv2/core.hpp>

namespace lw::render {

struct ImageComparison {
  bool match = false;
  double fraction_differing = 1.0;  // 1 when the sizes or types differ
};

// `difference` (optional) receives the reference in dim grey with differing pixels in red.
ImageComparison compareImages(const cv::Mat& actual, const cv::Mat& reference, int channel_tolerance, double max_fraction,
                              cv::Mat* difference = nullptr);

}  // namespace lw::render
