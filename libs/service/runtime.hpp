#pragma once
// What every long-running service shares: a stop flag raised by SIGINT/SIGTERM, and a health
// file rewritten while the service is healthy, for the launcher's and Docker's health checks.
#include <chrono>
#include <filesystem>
#include <string>

namespace eco::service {

// Installs the SIGINT/SIGTERM handlers (idempotent).
void install_stop_handlers();
bool stop_requested();

class HealthFile {
 public:
  explicit HealthFile(std::filesystem::path path);  // empty path: disabled
  ~HealthFile();
  // Rewrites the file at most once a second with the time and a short status.
  void beat(const std::string& status = "ok");

 private:
  std::filesystem::path path_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace eco::service
