#pragma once
// Service output as lines: every line of a service goes to the runner's stdout as "name | line"
// (names padded to one width so the bars line up, coloured per service only on a terminal) and
// is appended to LOG_DIR/<service>.log. The runner's own events about a service go to stderr
// and, marked, into the same file, so the file alone tells what happened to the service.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace eco::launch {

// Cuts a byte stream into lines. A line without its newline waits for more, up to a limit that
// keeps one runaway writer from holding unbounded memory.
class LineSplitter {
 public:
  static constexpr std::size_t kMaxLine = 64 * 1024;

  void feed(std::string_view bytes, const std::function<void(std::string_view)>& on_line);
  // At the end of the stream: what is left, as a last line.
  void finish(const std::function<void(std::string_view)>& on_line);

 private:
  std::string partial_;
};

class LogMux {
 public:
  // Opens (appends to) LOG_DIR/<name>.log for every name, creating the folder.
  LogMux(const std::vector<std::string>& names, const std::filesystem::path& log_dir, bool color,
         int out_fd = 1, int event_fd = 2);
  ~LogMux();
  LogMux(const LogMux&) = delete;
  LogMux& operator=(const LogMux&) = delete;

  // One line of the service's output.
  void line(const std::string& service, std::string_view text);
  // One event of the runner about the service ("started (pid 12)").
  void event(const std::string& service, const std::string& text);
  // One event about the whole run.
  void event(const std::string& text);

  static std::string prefix(const std::string& name, std::size_t width);

 private:
  struct Target {
    int file_fd = -1;
    std::string prefix;  // padded, coloured when on a terminal
  };
  std::map<std::string, Target> targets_;
  int out_fd_;
  int event_fd_;
};

}  // namespace eco::launch
