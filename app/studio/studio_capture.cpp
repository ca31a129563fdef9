#include "studio_capture.h"

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>

#include "atomic_file.h"
#include "gl.h"
#include "random.h"
#include "studio_session.h"

namespace lw::app {

cv::Mat readWindowBgr(int width, int height) {
  cv::Mat img(height, width, CV_8UC3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_BGR, GL_UNSIGNED_BYTE, img.data);
  cv::flip(img, img, 0);
  return img;
}

void stopRecording(StudioState& s) {
  s.capture.recording = false;
  if (!s.capture.video) return;
  try {
    s.capture.video->finish();
    showToast(s, "Recorded " + std::to_string(s.capture.video->frames()) + " frames to " + s.capture.video_path);
    std::printf("Wrote %s (%d frames)\n", s.capture.video_path.c_str(), s.capture.video->frames());
  } catch (const std::exception& e) {
    showToast(s, std::string("Video not written: ") + e.what(), 6.0);
  }
  s.capture.video.reset();
}

void serviceCapture(StudioState& s, int width, int height, const std::string& out_dir, double fps) {
  if (s.capture.screenshot_requested) {
    s.capture.screenshot_requested = false;
    const std::string path = out_dir + "/screenshot-" + std::to_string(++s.capture.screenshots_taken) + ".png";
    try {
      std::filesystem::create_directories(out_dir);
      render::writePng(path, readWindowBgr(width, height));
      showToast(s, "Screenshot: " + path);
      std::printf("Wrote %s\n", path.c_str());
    } catch (const std::exception& e) {
      showToast(s, std::string("Screenshot not written: ") + e.what(), 6.0);
    }
  }
  if (s.capture.recording && !s.capture.video) {
    s.capture.video_path = out_dir + "/session-" + std::to_string(++s.capture.recordings) + ".mp4";
    try {
      std::error_code ec;
      std::filesystem::create_directories(out_dir, ec);
      s.capture.video = std::make_unique<render::VideoExport>(s.capture.video_path, fps, width & ~1, height & ~1);
      showToast(s, "Recording to " + s.capture.video_path);
    } catch (const std::exception& e) {
      s.capture.recording = false;
      showToast(s, std::string("Cannot record: ") + e.what(), 6.0);
    }
  }
  if (s.capture.recording && s.capture.video) {
    try {
      cv::Mat img = readWindowBgr(width, height);
      s.capture.video->add(img(cv::Rect(0, 0, width & ~1, height & ~1)).clone());
    } catch (const std::exception& e) {
      s.capture.video.reset();
      s.capture.recording = false;
      showToast(s, std::string("Recording stopped: ") + e.what(), 6.0);
    }
  }
  if (!s.capture.recording && s.capture.video) stopRecording(s);
}

void autoPerturb(StudioState& s, std::uint64_t seed) {
  Rng rng(seed);
  // A drag that makes the robot unstable by the LP (a few tries), so that AM has work to do.
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double a = rng.uniform(0, 2 * M_PI), r = render::framingScale(s.robot.config) * rng.uniform(0.12, 0.3);
    resetToNominal(s);
    const Eigen::Vector3d anchor = s.pose.current.base_position_in_world;
    beginDrag(s, anchor);
    updateDrag(s, anchor + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0));
    if (!s.pose.current.stable || attempt == 19) break;
    s.drag.active = false;  // stable: let go without AM and try another drag
  }
  endDrag(s);
  if (!s.am.session) startAm(s);
}

}  // namespace lw::app
