#include "resolution_governor.h"

#include <algorithm>
#include <cmath>

namespace lw::render {
namespace {
constexpr std::size_t kMinFrames = 5;  // a window of one long stall is no frame rate
}

ResolutionGovernor::ResolutionGovernor(ResolutionGovernorOptions options) : options_(options) {}

double ResolutionGovernor::frame(double seconds) {
  if (!(seconds > 0) || !std::isfinite(seconds)) return scale_;
  window_frames_.push_back(seconds);
  window_elapsed_ += seconds;
  if (window_elapsed_ < options_.window_s || window_frames_.size() < kMinFrames) return scale_;
  const auto middle = window_frames_.begin() + std::ptrdiff_t(window_frames_.size() / 2);
  std::nth_element(window_frames_.begin(), middle, window_frames_.end());
  median_fps_ = 1.0 / *middle;
  window_frames_.clear();
  window_elapsed_ = 0;
  ++decisions_;
  // Steps land on multiples of 0.05, so the off-screen target is remade only at those sizes.
  auto snap = [](double s) { return std::round(s * 20.0) / 20.0; };
  // Between full size and reduced_max the stretch costs more than the pixels save: full size
  // steps to reduced_max, and reduced_max back to full size only with the headroom it costs.
  const double top = std::max(options_.min_scale, options_.reduced_max);
  if (median_fps_ < options_.target_fps)
    scale_ = scale_ >= 1.0 ? top : std::max(options_.min_scale, snap(scale_ - options_.step_down));
  else if (scale_ >= top - 1e-9 && scale_ < 1.0)
    scale_ = median_fps_ > options_.target_fps * options_.full_headroom ? 1.0 : scale_;
  else if (scale_ < 1.0 && median_fps_ > options_.target_fps * options_.headroom)
    scale_ = std::min(top, snap(scale_ + options_.step_up));
  return scale_;
}

}  // namespace lw::render
