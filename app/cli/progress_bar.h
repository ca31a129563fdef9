// A terminal progress bar for long work (generate, train, ...): fraction, rate, ETA, and a
// free-text status. Redraws in place on a terminal, prints every 10 % otherwise.
#pragma once
#include <chrono>
#include <string>

namespace lw::app {

class ProgressBar {
 public:
  ProgressBar(std::string label, long total, std::string unit = "samples");
  void update(long done, const std::string& status = "");
  void finish(const std::string& status = "");

 private:
  std::string label_, unit_;
  long total_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  int last_decile_ = -1;
  bool tty_;
  bool finished_ = false;
};

}  // namespace lw::app
