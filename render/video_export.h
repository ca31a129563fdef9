// Frame export: PNG frames and MP4 video (OpenCV VideoWriter, H.264 when available, else
// MPEG-4 part 2), streamed frame by frame and written under temporary names, then renamed.
#pragma once
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace lw::render {

void writePng(const std::string& path, const cv::Mat& bgr);  // atomic; throws on failure

class VideoExport {
 public:
  // Throws std::runtime_error when no MP4 codec opens or the path cannot be written.
  VideoExport(const std::string& mp4_path, double fps, int width, int height, const std::string& codec = "auto");
  ~VideoExport();  // an unfinished export removes its temporary file
  void add(const cv::Mat& bgr);
  void finish();  // closes the file and moves it into place
  const std::string& codec() const { return codec_; }
  int frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_, temp_path_, codec_;
  int frames_ = 0;
  bool finished_ = false;
};

}  // namespace lw::render
