#include "offscreen_context.h"

#include <GL/osmesa.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "gl.h"

namespace lw::render {

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
};

int OffscreenContext::maxSize() { return 8192; }  // llvmpipe's maximum viewport and texture size

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width < 1 || height < 1 || width > maxSize() || height > maxSize())
    throw std::runtime_error("image size " + std::to_string(width) + " x " + std::to_string(height) +
                             " is outside 1 .. " + std::to_string(maxSize()) + " pixels");
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8, OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) throw std::runtime_error("cannot create an OSMesa OpenGL 3.3 core context");
  width_ = width;
  height_ = height;
  makeCurrent();
}

OffscreenContext::~OffscreenContext() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

void OffscreenContext::makeCurrent() {
  impl_->buffer.assign(std::size_t(width_) * std::size_t(height_) * 4, 0);
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("cannot make the OSMesa context current at " + std::to_string(width_) + " x " + std::to_string(height_));
  OSMesaPixelStore(OSMESA_Y_UP, 1);
}

void OffscreenContext::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  if (width < 1 || height < 1 || width > maxSize() || height > maxSize())
    throw std::runtime_error("image size " + std::to_string(width) + " x " + std::to_string(height) + " is out of range");
  width_ = width;
  height_ = height;
  makeCurrent();
}

cv::Mat OffscreenContext::readBgr() const {
  glFinish();
  // The OSMesa buffer is bottom-up RGBA.
  cv::Mat rgba(height_, width_, CV_8UC4, impl_->buffer.data());
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::flip(bgr, bgr, 0);
  return bgr;
}

}  // namespace lw::render
