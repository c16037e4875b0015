#include "launch/log_mux.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>

#include "config/yaml_section.hpp"

namespace eco::launch {
namespace {

// A whole line in one write, so lines of concurrent writers never interleave; a reader that went
// away (EPIPE, SIGPIPE is ignored) must not stop the services.
void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      return;
    }
  }
}

std::string timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm local{};
  ::localtime_r(&now, &local);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M:%S", &local);
  return buffer;
}

}  // namespace

void LineSplitter::feed(std::string_view bytes,
                        const std::function<void(std::string_view)>& on_line) {
  while (!bytes.empty()) {
    const auto newline = bytes.find('\n');
    if (newline == std::string_view::npos) {
      partial_.append(bytes);
      if (partial_.size() >= kMaxLine) {
        on_line(partial_);
        partial_.clear();
      }
      return;
    }
    partial_.append(bytes.substr(0, newline));
    if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
    on_line(partial_);
    partial_.clear();
    bytes.remove_prefix(newline + 1);
  }
}

void LineSplitter::finish(const std::function<void(std::string_view)>& on_line) {
  if (!partial_.empty()) on_line(partial_);
  partial_.clear();
}

std::string LogMux::prefix(const std::string& name, std::size_t width) {
  std::string p = name;
  if (p.size() < width) p.append(width - p.size(), ' ');
  return p + " | ";
}

LogMux::LogMux(const std::vector<std::string>& names, const std::filesystem::path& log_dir,
               bool color, int out_fd, int event_fd)
    : out_fd_(out_fd), event_fd_(event_fd) {
  std::error_code ec;
  std::filesystem::create_directories(log_dir, ec);
  if (ec)
    throw config::ConfigError(log_dir.string() + ": cannot create the log folder: " + ec.message());
  std::size_t width = 0;
  for (const auto& n : names) width = std::max(width, n.size());
  // Compose's palette: cyan, yellow, green, magenta, blue, then the bright ones.
  static constexpr const char* kColors[] = {"36", "33", "32", "35", "34",
                                            "96", "93", "92", "95", "94"};
  std::size_t i = 0;
  const std::string started = "----- eco-launch up " + timestamp() + " -----\n";
  for (const auto& n : names) {
    Target t;
    const auto file = log_dir / (n + ".log");
    t.file_fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (t.file_fd < 0) {
      throw config::ConfigError(file.string() + ": cannot be opened: " + std::strerror(errno));
    }
    write_all(t.file_fd, started);
    t.prefix = prefix(n, width);
    if (color) {
      t.prefix =
          std::string("\033[") + kColors[i++ % std::size(kColors)] + "m" + t.prefix + "\033[0m";
    }
    targets_[n] = t;
  }
}

LogMux::~LogMux() {
  for (auto& [name, t] : targets_) ::close(t.file_fd);
}

void LogMux::line(const std::string& service, std::string_view text) {
  const auto it = targets_.find(service);
  if (it == targets_.end()) return;
  std::string line(text);
  line += '\n';
  write_all(out_fd_, it->second.prefix + line);
  write_all(it->second.file_fd, line);
}

void LogMux::event(const std::string& service, const std::string& text) {
  write_all(event_fd_, "eco-launch: " + service + ": " + text + "\n");
  const auto it = targets_.find(service);
  if (it != targets_.end())
    write_all(it->second.file_fd, "[eco-launch " + timestamp() + "] " + text + "\n");
}

void LogMux::event(const std::string& text) { write_all(event_fd_, "eco-launch: " + text + "\n"); }

}  // namespace eco::launch
