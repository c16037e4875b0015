#pragma once
// The event loop of `eco-launch up`: starts the services of a plan in order (a dependent only
// once its service_healthy / service_started / service_completed_successfully dependencies are
// so), prints their output, runs their health checks, applies their restart policies, and on
// SIGINT / SIGTERM (or when the --exit-with service has ended) stops them in reverse dependency
// order: SIGTERM to a service's process group once its dependents have stopped, SIGKILL after the
// grace period. A second signal kills everything at once.
//
// One thread, one poll(): signals arrive through a signalfd, output through non-blocking pipes,
// and every timer (health checks, their timeouts, restart back-offs, kill deadlines) sets the
// poll timeout, so nothing races and nothing polls faster than it must.
#include <filesystem>
#include <optional>
#include <string>

#include "launch/duration.hpp"
#include "launch/plan.hpp"

namespace eco::launch {

inline constexpr Duration kDefaultGrace = std::chrono::seconds(10);

struct SupervisorOptions {
  std::filesystem::path log_dir;         // LOG_DIR/<service>.log
  std::optional<Duration> grace;         // replaces every stop_grace_period
  std::optional<std::string> exit_with;  // a service of the plan
  bool color = false;
  int out_fd = 1;    // service lines
  int event_fd = 2;  // the runner's events
};

// Runs until every service has ended, a signal asked for the end, or the --exit-with service has
// ended (and its restart policy does not restart it). Returns the exit code of eco-launch:
//   with --exit-with: that service's exit code (128 + signal when killed; 127 when it could not
//     be started; 1 when a dependency kept it from starting);
//   after a signal: 0 once everything is stopped;
//   when every service ended by itself: 0 if all exited with 0, else 1.
int supervise(const Plan& plan, const SupervisorOptions& options);

}  // namespace eco::launch
