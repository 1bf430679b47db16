// A live progress line on stderr: "eval  37/100  12.3 ep/s  ETA 5s". On a terminal the
// line is redrawn in place; otherwise (logs, CI) a plain line every ~10 %.
#pragma once
#include <chrono>
#include <cstddef>
#include <string>

namespace pinpoint {

class ProgressLine {
 public:
  // show_rate = false for a time budget ("done" counts seconds; a rate in s/s says nothing).
  ProgressLine(std::string label, std::string unit, bool show_rate = true);
  void update(size_t done, size_t total, const std::string& extra = "");
  // A message line that stays (printed above the live line).
  void note(const std::string& message);
  void finish();

 private:
  std::string label_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool show_rate_;
  bool tty_;
  int last_decile_ = -1;
  bool drawn_ = false;
};

std::string format_duration(double seconds);

}  // namespace pinpoint
