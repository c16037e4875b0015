#pragma once
// What a restart policy says when a service's process ends, or when its health check gives up.
// Pure functions, so the decisions are tested without processes.
#include <string>

#include "launch/compose_file.hpp"
#include "launch/duration.hpp"

namespace eco::launch {

// How a process ended, from its wait status.
struct ExitStatus {
  bool signaled = false;
  int code = 0;    // when !signaled
  int signal = 0;  // when signaled

  bool success() const { return !signaled && code == 0; }
  // The shell's convention: the code, or 128 + the signal.
  int shell_code() const { return signaled ? 128 + signal : code; }
  std::string describe() const;  // "exited with code 1", "killed by SIGTERM"
};

ExitStatus decode_wait_status(int status);

// After the process ended by itself (not stopped by eco-launch); `restarts` made so far.
// on-failure: a non-zero code or a signal; always / unless-stopped: any end; on-failure:N stops
// after N restarts. (unless-stopped and always are the same natively: nothing survives a reboot.)
bool restart_after_exit(const RestartPolicy& policy, const ExitStatus& exit, int restarts);

// After the health check declared the service unhealthy: every policy but `no` restarts it
// (Docker itself only reports; a supervisor that keeps an unhealthy DDS node alive helps nobody),
// within on-failure's limit.
bool restart_when_unhealthy(const RestartPolicy& policy, int restarts);

// The pause before a restart after `quick_failures` consecutive short runs: 250 ms doubling to
// 8 s, so a crash loop neither spins nor makes a one-off crash wait long.
Duration restart_backoff(int quick_failures);

// A run this long resets the back-off: the service was up, the next failure is a new one.
inline constexpr Duration kStableRun = std::chrono::seconds(10);

std::string restart_policy_name(const RestartPolicy& policy);

}  // namespace eco::launch
