#include "video_export.h"

#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <vector>

#include "atomic_file.h"

namespace lw::render {

void writePng(const std::string& path, const cv::Mat& bgr) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", bgr, png)) throw std::runtime_error("cannot encode PNG for '" + path + "'");
  lw::writeFileAtomically(path, [&](std::ostream& out) { out.write(reinterpret_cast<const char*>(png.data()), std::streamsize(png.size())); });
}

struct VideoExport::Impl {
  cv::VideoWriter writer;
};

VideoExport::VideoExport(const std::string& mp4_path, double fps, int width, int height, const std::string& codec)
    : impl_(std::make_unique<Impl>()), path_(mp4_path) {
  // The temporary name keeps the .mp4 extension: OpenCV picks the container from it.
  temp_path_ = mp4_path + ".tmp." + std::to_string(::getpid()) + ".mp4";
  std::vector<std::string> codecs = codec == "auto" ? std::vector<std::string>{"avc1", "mp4v"} : std::vector<std::string>{codec};
  for (const auto& c : codecs) {
    if (c.size() != 4) throw std::runtime_error("video codec must be a four-character code, not '" + c + "'");
    impl_->writer.open(temp_path_, cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), fps, cv::Size(width, height), true);
    if (impl_->writer.isOpened()) {
      codec_ = c;
      return;
    }
  }
  std::filesystem::remove(temp_path_);
  throw std::runtime_error("cannot write video '" + mp4_path + "' (codec " + (codec == "auto" ? "avc1/mp4v" : codec) +
                           " unavailable or directory not writable)");
}

VideoExport::~VideoExport() {
  if (!finished_) {
    impl_->writer.release();
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

void VideoExport::add(const cv::Mat& bgr) {
  impl_->writer.write(bgr);
  ++frames_;
}

void VideoExport::finish() {
  impl_->writer.release();
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) {
    std::filesystem::remove(temp_path_, ec);
    throw std::runtime_error("cannot move the video into '" + path_ + "'");
  }
  finished_ = true;
}

}  // namespace lw::render
