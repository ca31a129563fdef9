#include "screenshot_compare.h"

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "video_export.h"

namespace lw::test {

ScreenshotResult compareWithReference(const cv::Mat& actual, const std::string& name, const ScreenshotTolerance& tol) {
  const std::string reference_path = std::string(LATENTWALK_SOURCE_DIR) + "/screenshots/" + name;
  ScreenshotResult r;
  const char* update = std::getenv("LATENTWALK_UPDATE_SCREENSHOTS");
  if (update && std::string(update) == "1") {
    render::writePng(reference_path, actual);
    r.match = true;
    r.fraction_differing = 0;
    r.message = "reference rewritten: " + reference_path;
    return r;
  }
  const cv::Mat reference = cv::imread(reference_path, cv::IMREAD_COLOR);
  const std::string out_dir = std::filesystem::temp_directory_path().string() + "/latentwalk-screenshots";
  std::filesystem::create_directories(out_dir);
  const std::string actual_path = out_dir + "/actual-" + name, diff_path = out_dir + "/diff-" + name;
  if (reference.empty()) {
    render::writePng(actual_path, actual);
    r.message = "no reference " + reference_path + " (actual written to " + actual_path +
                "; run with LATENTWALK_UPDATE_SCREENSHOTS=1 to create it)";
    return r;
  }
  if (reference.size() != actual.size()) {
    render::writePng(actual_path, actual);
    r.message = "size differs from " + reference_path + " (actual written to " + actual_path + ")";
    return r;
  }
  cv::Mat diff;
  cv::absdiff(actual, reference, diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat worst = cv::max(cv::max(channels[0], channels[1]), channels[2]);
  const cv::Mat over = worst > tol.channel_tolerance;
  r.fraction_differing = double(cv::countNonZero(over)) / double(over.total());
  r.match = r.fraction_differing <= tol.max_fraction;
  if (!r.match) {
    render::writePng(actual_path, actual);
    cv::Mat heat;
    cv::applyColorMap(worst * 4, heat, cv::COLORMAP_INFERNO);
    render::writePng(diff_path, heat);
    r.message = std::to_string(100 * r.fraction_differing) + " % of pixels differ from " + reference_path +
                " (actual " + actual_path + ", difference " + diff_path + ")";
  }
  return r;
}

}  // namespace lw::test
