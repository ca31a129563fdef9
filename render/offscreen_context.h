// The off-screen backend: an OSMesa OpenGL 3.3 core context rendering into client memory,
// read back as a top-down BGR image. Only executables that link libOSMesa may use it.
#pragma once
#include <memory>
#include <opencv2/core.hpp>

namespace lw::render {

class OffscreenContext {
 public:
  // Throws std::runtime_error (one line) for a size of 0 or beyond the context's limit.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;
  void resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  // Finishes rendering and returns the frame, top row first.
  cv::Mat readBgr() const;
  static int maxSize();

 private:
  void makeCurrent();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
};

}  // namespace lw::render
