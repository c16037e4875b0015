#include "launch/restart_policy.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <csignal>
#include <cstring>

namespace eco::launch {

std::string ExitStatus::describe() const {
  if (!signaled) return "exited with code " + std::to_string(code);
  const char* abbrev = sigabbrev_np(signal);
  return std::string("killed by ") +
         (abbrev ? std::string("SIG") + abbrev : std::to_string(signal));
}

ExitStatus decode_wait_status(int status) {
  ExitStatus e;
  if (WIFSIGNALED(status)) {
    e.signaled = true;
    e.signal = WTERMSIG(status);
  } else {
    e.code = WEXITSTATUS(status);
  }
  return e;
}

bool restart_after_exit(const RestartPolicy& policy, const ExitStatus& exit, int restarts) {
  switch (policy.mode) {
    case RestartMode::no:
      return false;
    case RestartMode::on_failure:
      return !exit.success() && (policy.max_retries == 0 || restarts < policy.max_retries);
    case RestartMode::always:
    case RestartMode::unless_stopped:
      return true;
  }
  return false;
}

bool restart_when_unhealthy(const RestartPolicy& policy, int restarts) {
  switch (policy.mode) {
    case RestartMode::no:
      return false;
    case RestartMode::on_failure:
      return policy.max_retries == 0 || restarts < policy.max_retries;
    case RestartMode::always:
    case RestartMode::unless_stopped:
      return true;
  }
  return false;
}

Duration restart_backoff(int quick_failures) {
  const int doublings = std::clamp(quick_failures, 0, 5);
  return std::chrono::milliseconds(250) * (1 << doublings);
}

std::string restart_policy_name(const RestartPolicy& policy) {
  switch (policy.mode) {
    case RestartMode::no:
      return "no";
    case RestartMode::on_failure:
      return policy.max_retries == 0 ? "on-failure"
                                     : "on-failure:" + std::to_string(policy.max_retries);
    case RestartMode::always:
      return "always";
    case RestartMode::unless_stopped:
      return "unless-stopped";
  }
  return "?";
}

}  // namespace eco::launch
