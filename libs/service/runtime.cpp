#include "service/runtime.hpp"

#include <atomic>
#include <csignal>
#include <ctime>
#include <fstream>

namespace eco::service {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }
}  // namespace

void install_stop_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool stop_requested() { return g_stop; }

HealthFile::HealthFile(std::filesystem::path path) : path_(std::move(path)) {
  if (!path_.empty() && path_.has_parent_path()) {
    std::filesystem::create_directories(path_.parent_path());
  }
}

HealthFile::~HealthFile() {
  if (!path_.empty()) {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);  // a stopped service is not healthy
  }
}

void HealthFile::beat(const std::string& status) {
  if (path_.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::seconds(1)) return;
  last_ = now;
  const auto tmp = path_.string() + ".tmp";
  std::ofstream(tmp) << std::time(nullptr) << " " << status << "\n";
  std::filesystem::rename(tmp, path_);
}

}  // namespace eco::service
