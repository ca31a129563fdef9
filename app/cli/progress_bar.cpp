#include "progress_bar.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace lw::app {

ProgressBar::ProgressBar(std::string label, long total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total > 0 ? total : 1),
      start_(std::chrono::steady_clock::now()), last_draw_(start_ - std::chrono::seconds(1)), tty_(::isatty(2)) {}

void ProgressBar::update(long done, const std::string& status) {
  const auto now = std::chrono::steady_clock::now();
  const double fraction = std::min(1.0, double(done) / double(total_));
  const int decile = int(fraction * 10);
  if (tty_ ? (now - last_draw_ < std::chrono::milliseconds(100) && done < total_) : decile == last_decile_) return;
  last_draw_ = now;
  last_decile_ = decile;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? double(done) / elapsed : 0.0;
  const double eta = rate > 0 ? double(total_ - done) / rate : 0.0;
  constexpr int kWidth = 30;
  const int filled = int(std::round(fraction * kWidth));
  std::string bar(filled, '#');
  bar += std::string(kWidth - filled, '-');
  std::fprintf(stderr, "%s%s [%s] %3.0f%% %ld/%ld %s  %.0f %s/s  ETA %.0fs  %s%s", tty_ ? "\r" : "", label_.c_str(),
               bar.c_str(), 100 * fraction, done, total_, unit_.c_str(), rate, unit_.c_str(), eta, status.c_str(),
               tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void ProgressBar::finish(const std::string& status) {
  if (finished_) return;
  finished_ = true;
  last_draw_ = std::chrono::steady_clock::time_point{};
  if (!tty_ && last_decile_ == 10 && status.empty()) return;  // the 100 % line is already out
  last_decile_ = -1;
  update(total_, status);
  if (tty_) std::fputc('\n', stderr);
}

}  // namespace lw::app
