#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace pinpoint {

std::string format_duration(double s) {
  char buf[32];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) % 3600) / 60);
  return buf;
}

ProgressLine::ProgressLine(std::string label, std::string unit, bool show_rate)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_),
      show_rate_(show_rate),
      tty_(::isatty(STDERR_FILENO) != 0) {}

void ProgressLine::update(size_t done, size_t total, const std::string& extra) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int decile = total ? static_cast<int>(10 * done / total) : 10;
  if (tty_) {
    if (done != total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  } else if (decile == last_decile_) {
    return;
  }
  last_draw_ = now;
  last_decile_ = decile;
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  char rate_text[64] = "";
  if (show_rate_) std::snprintf(rate_text, sizeof rate_text, "  %.1f %s/s", rate, unit_.c_str());
  std::fprintf(stderr, "%s%s %zu/%zu %s%s  elapsed %s  ETA %s%s%s", tty_ ? "\r\033[K" : "", label_.c_str(), done, total,
               unit_.c_str(), rate_text, format_duration(elapsed).c_str(),
               done > 0 ? format_duration(eta).c_str() : "?", extra.empty() ? "" : "  ", extra.c_str());
  if (!tty_) std::fprintf(stderr, "\n");
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::note(const std::string& message) {
  std::fprintf(stderr, "%s%s\n", tty_ && drawn_ ? "\r\033[K" : "", message.c_str());
  std::fflush(stderr);
  last_draw_ = std::chrono::steady_clock::time_point{};  // redraw the live line at the next update
}

void ProgressLine::finish() {
  if (tty_ && drawn_) std::fprintf(stderr, "\n");
}

}  // namespace pinpoint
