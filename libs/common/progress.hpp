#pragma once
// A progress bar on stderr for long batch jobs: redrawn in place on a terminal, one line per
// tenth of the work otherwise (logs stay readable). Safe to advance from several threads.
#include <chrono>
#include <mutex>
#include <string>

namespace eco {

class Progress {
 public:
  Progress(std::size_t total, std::string label, bool enabled = true);
  void advance(std::size_t done = 1);
  void finish();

 private:
  void draw(bool final_line);

  std::size_t total_;
  std::size_t done_ = 0;
  std::string label_;
  bool enabled_;
  bool terminal_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace eco
