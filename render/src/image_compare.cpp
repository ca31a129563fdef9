#include "image_compare.h"

#include <opencv2/imgproc.hpp>
#include <vector>

namespace lw::render {

ImageComparison compareImages(const cv::Mat& actual, const cv::Mat& reference, int channel_tolerance, double max_fraction,
                              cv::Mat* difference) {
  ImageComparison r;
  if (actual.size() != reference.size() || actual.type() != reference.type()) return r;
  cv::Mat diff;
  cv::absdiff(actual, reference, diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat worst = channels[0];
  for (std::size_t c = 1; c < channels.size(); ++c) worst = cv::max(worst, channels[c]);
  const cv::Mat differing = worst > channel_tolerance;
  r.fraction_differing = double(cv::countNonZero(differing)) / double(differing.total());
  r.match = r.fraction_differing <= max_fraction;
  if (difference) {
    cv::Mat grey;
    cv::cvtColor(reference, grey, cv::COLOR_BGR2GRAY);
    cv::cvtColor(grey / 3, *difference, cv::COLOR_GRAY2BGR);
    difference->setTo(cv::Scalar(0, 0, 255), differing);
  }
  return r;
}

}  // namespace lw::render
