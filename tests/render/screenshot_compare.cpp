#include "screenshot_compare.h"

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "image_compare.h"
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
  cv::Mat difference;
  const render::ImageComparison c = render::compareImages(actual, reference, tol.channel_tolerance, tol.max_fraction, &difference);
  r.fraction_differing = c.fraction_differing;
  r.match = c.match;
  if (!r.match) {
    render::writePng(actual_path, actual);
    render::writePng(diff_path, difference);
    r.message = std::to_string(100 * r.fraction_differing) + " % of pixels differ from " + reference_path +
                " (actual " + actual_path + ", difference " + diff_path + ")";
  }
  return r;
}

}  // namespace lw::test
