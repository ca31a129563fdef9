#include "video_export.h"

#include <unistd.h>

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>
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

// Frames are encoded on a worker thread so that rendering the next frame overlaps encoding
// this one; the queue is bounded so memory stays at a few frames.
struct VideoExport::Impl {
  cv::VideoWriter writer;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<cv::Mat> queue;
  bool closing = false;
  std::thread worker;
  static constexpr std::size_t kMaxQueued = 4;

  void start() {
    worker = std::thread([this] {
      for (;;) {
        cv::Mat frame;
        {
          std::unique_lock<std::mutex> lock(mutex);
          changed.wait(lock, [this] { return closing || !queue.empty(); });
          if (queue.empty()) return;
          frame = std::move(queue.front());
          queue.pop_front();
        }
        changed.notify_all();
        writer.write(frame);
      }
    });
  }
  void push(const cv::Mat& frame) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [this] { return queue.size() < kMaxQueued; });
    queue.push_back(frame.clone());
    changed.notify_all();
  }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
    }
    changed.notify_all();
    if (worker.joinable()) worker.join();
    writer.release();
  }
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
      impl_->start();
      return;
    }
  }
  std::filesystem::remove(temp_path_);
  throw std::runtime_error("cannot write video '" + mp4_path + "' (codec " + (codec == "auto" ? "avc1/mp4v" : codec) +
                           " unavailable or directory not writable)");
}

VideoExport::~VideoExport() {
  if (!finished_) {
    impl_->stop();
    std::error_code ec;
    std::filesystem::remove(temp_path_, ec);
  }
}

void VideoExport::add(const cv::Mat& bgr) {
  impl_->push(bgr);
  ++frames_;
}

void VideoExport::finish() {
  impl_->stop();
  std::error_code ec;
  std::filesystem::rename(temp_path_, path_, ec);
  if (ec) {
    std::filesystem::remove(temp_path_, ec);
    throw std::runtime_error("cannot move the video into '" + path_ + "'");
  }
  finished_ = true;
}

}  // namespace lw::render
