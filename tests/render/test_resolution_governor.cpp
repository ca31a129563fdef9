// The window's resolution governor: it lowers the 3D view's scale while the frame rate is under
// its target, raises it back with headroom, and ignores a single slow frame.
#include <gtest/gtest.h>

#include "resolution_governor.h"

namespace lw {
namespace {

// Feeds frames at `fps` until `windows` more windows are judged; returns the scale then.
double run(render::ResolutionGovernor& g, double fps, int windows) {
  const int until = g.decisions() + windows;
  double scale = g.scale();
  while (g.decisions() < until) scale = g.frame(1.0 / fps);
  return scale;
}

TEST(ResolutionGovernor, StepsDownUnderTheTargetToItsFloor) {
  render::ResolutionGovernor g;  // 30 fps; full size, then 0.6 down to 0.5 by 0.1 a half second
  EXPECT_DOUBLE_EQ(run(g, 60, 4), 1.0);
  EXPECT_DOUBLE_EQ(run(g, 25, 1), 0.6);  // no scale between 0.6 and 1
  EXPECT_NEAR(g.medianFps(), 25, 1e-9);
  EXPECT_DOUBLE_EQ(run(g, 25, 1), 0.5);
  EXPECT_DOUBLE_EQ(run(g, 20, 10), 0.5);
}

TEST(ResolutionGovernor, HoldsBetweenTargetAndHeadroomAndStepsBackUp) {
  render::ResolutionGovernor g;
  EXPECT_DOUBLE_EQ(run(g, 20, 2), 0.5);
  EXPECT_DOUBLE_EQ(run(g, 33, 10), 0.5);  // above 30, under 30 x 1.3: stays
  EXPECT_DOUBLE_EQ(run(g, 45, 1), 0.55);
  EXPECT_DOUBLE_EQ(run(g, 45, 1), 0.6);
  EXPECT_DOUBLE_EQ(run(g, 45, 6), 0.6);   // full size costs more: only above 30 x 1.6
  EXPECT_DOUBLE_EQ(run(g, 50, 1), 1.0);
}

TEST(ResolutionGovernor, OneSlowFrameDoesNotCount) {
  render::ResolutionGovernor g;
  for (int window = 0; window < 10; ++window) {
    g.frame(0.4);  // a model loading
    run(g, 40, 1);
  }
  EXPECT_EQ(g.decisions(), 10);
  g.frame(0.8);  // a stall longer than a window: no window of its own
  EXPECT_EQ(g.decisions(), 10);
  EXPECT_DOUBLE_EQ(g.scale(), 1.0);
  EXPECT_GT(g.medianFps(), 39);
}

TEST(ResolutionGovernor, OptionsAndBadFrameTimes) {
  render::ResolutionGovernorOptions o;
  o.target_fps = 50, o.min_scale = 0.7;
  render::ResolutionGovernor g(o);
  EXPECT_DOUBLE_EQ(g.frame(0.0), 1.0);
  EXPECT_DOUBLE_EQ(g.frame(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(g.frame(std::nan("")), 1.0);
  EXPECT_DOUBLE_EQ(g.medianFps(), 0.0);
  EXPECT_EQ(g.decisions(), 0);
  EXPECT_DOUBLE_EQ(run(g, 40, 10), 0.7);
}

}  // namespace
}  // namespace lw
