// Encoding a short MP4 with OpenCV and reading it back; cameras and bad sizes.
#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "camera.h"
#include "offscreen_context.h"
#include "video_export.h"

namespace lw {

TEST(VideoExport, ShortMp4ReadsBackWithItsFramesAndSize) {
  const std::string path = (std::filesystem::temp_directory_path() / "latentwalk_test.mp4").string();
  {
    render::VideoExport video(path, 30, 320, 240);
    for (int f = 0; f < 12; ++f) {
      cv::Mat img(240, 320, CV_8UC3, cv::Scalar(40, 80, 120));
      cv::circle(img, {20 + 20 * f, 120}, 15, cv::Scalar(255, 255, 255), cv::FILLED);
      video.add(img);
    }
    video.finish();
    EXPECT_EQ(video.frames(), 12);
  }
  cv::VideoCapture in(path);
  ASSERT_TRUE(in.isOpened());
  EXPECT_EQ(int(in.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
  EXPECT_EQ(int(in.get(cv::CAP_PROP_FRAME_HEIGHT)), 240);
  int frames = 0;
  cv::Mat frame;
  while (in.read(frame)) ++frames;
  EXPECT_EQ(frames, 12);
  std::filesystem::remove(path);
}

TEST(VideoExport, UnwritableDirectoryOrUnknownCodecThrowsAndLeavesNothing) {
  // A "directory" that is a regular file: unwritable even as root, nothing written outside /tmp.
  const auto file = std::filesystem::temp_directory_path() / ("latentwalk-not-a-dir-" + std::to_string(getpid()));
  std::ofstream(file) << "x";
  EXPECT_THROW(render::VideoExport((file / "x.mp4").string(), 30, 64, 48), std::runtime_error);
  std::filesystem::remove(file);
  const std::string path = (std::filesystem::temp_directory_path() / ("latentwalk_badcodec_" + std::to_string(getpid()) + ".mp4")).string();
  EXPECT_THROW(render::VideoExport(path, 30, 64, 48, "zzzz"), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Camera, PresetsAndUnknownName) {
  for (const auto& name : render::cameraPresetNames()) EXPECT_NO_THROW(render::cameraPreset(name));
  EXPECT_THROW(render::cameraPreset("isometric"), std::invalid_argument);
  const render::OrbitCamera top = render::cameraPreset("top");
  EXPECT_GT(top.eye().z(), 2.0);
}

TEST(OffscreenContext, RejectsSizesOutsideItsRange) {
  EXPECT_THROW(render::OffscreenContext(0, 100), std::runtime_error);
  EXPECT_THROW(render::OffscreenContext(100, 100000), std::runtime_error);
}

}  // namespace lw
