// Holds a window's frame rate at a target by choosing the resolution its 3D view is drawn at
// (Renderer::setResolutionScale): on a software rasteriser (llvmpipe under Xvfb) most of a
// frame is per-pixel work, and a machine's speed can halve from one day to the next. GL-free.
//
// Every `window_s` of frames it takes the median frame time (one slow frame, a model loading,
// does not count): under the target the scale steps down, above the target by `headroom` it
// steps back up; between the two it stays, so it does not hunt. Scales between `reduced_max`
// and 1 are skipped: on llvmpipe the stretch onto the viewport costs as much as a 0.6 view saves
// (docs/experiments.md, "Studio frame rate on slow days").
#pragma once
#include <vector>

namespace lw::render {

struct ResolutionGovernorOptions {
  double target_fps = 30;
  double min_scale = 0.5;
  double reduced_max = 0.6;     // the largest scale below full size
  double full_headroom = 1.6;   // from reduced_max back to full size above target x this
  double step_down = 0.1;
  double step_up = 0.05;
  double headroom = 1.3;   // step up only when the median frame rate is this far above the target
  double window_s = 0.5;   // wall time between two decisions
};

class ResolutionGovernor {
 public:
  explicit ResolutionGovernor(ResolutionGovernorOptions options = {});
  // One frame took `seconds` of wall time; returns the scale to draw the next frame at.
  double frame(double seconds);
  double scale() const { return scale_; }
  // The median frame rate of the last finished window (0 before the first).
  double medianFps() const { return median_fps_; }
  // Windows judged so far.
  int decisions() const { return decisions_; }

 private:
  ResolutionGovernorOptions options_;
  double scale_ = 1.0;
  double median_fps_ = 0;
  int decisions_ = 0;
  double window_elapsed_ = 0;
  std::vector<double> window_frames_;
};

}  // namespace lw::render
