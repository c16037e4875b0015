#include "common/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace eco {
namespace {

std::string format_duration(double seconds) {
  char buffer[32];
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s / 60) % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  }
  return buffer;
}

}  // namespace

Progress::Progress(std::size_t total, std::string label, bool enabled)
    : total_(total),
      label_(std::move(label)),
      enabled_(enabled && total > 0),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

void Progress::advance(std::size_t done) {
  std::lock_guard lock(mutex_);
  done_ += done;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const int decile = static_cast<int>(10 * done_ / total_);
  if (terminal_ ? now - last_draw_ > std::chrono::milliseconds(200) : decile != last_decile_) {
    last_decile_ = decile;
    last_draw_ = now;
    draw(false);
  }
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (enabled_ && (terminal_ || last_decile_ != 10)) draw(true);
  enabled_ = false;
}

void Progress::draw(bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = static_cast<double>(done_) / static_cast<double>(total_);
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  const std::string eta = done_ > 0 && done_ < total_
                              ? " eta " + format_duration(elapsed * (1 - fraction) / fraction)
                              : "";
  std::fprintf(stderr, "%s%s [%s] %zu/%zu %3d%% %s%s%s", terminal_ ? "\r" : "", label_.c_str(),
               bar.c_str(), done_, total_, static_cast<int>(100 * fraction),
               format_duration(elapsed).c_str(), eta.c_str(),
               terminal_ && !final_line ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace eco
