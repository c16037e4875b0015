#pragma once
// The health of one service as Docker computes it, without processes: checks are due every
// interval (every start_interval during the start period) after the previous one ended; failures
// in the start period do not count until a first success ends it; `retries` consecutive failures
// make the service unhealthy, one success makes it healthy again.
#include <chrono>

#include "launch/compose_file.hpp"

namespace eco::launch {

using Clock = std::chrono::steady_clock;
using TimePoint = Clock::time_point;

enum class Health { starting, healthy, unhealthy };

const char* health_name(Health h);

class HealthTracker {
 public:
  HealthTracker(const HealthCheck& check, TimePoint started);

  Health status() const { return status_; }
  int failing_streak() const { return streak_; }
  TimePoint next_check() const { return next_; }

  // One check ended at `now`; true when the status changed.
  bool record(bool passed, TimePoint now);

 private:
  bool in_start_period(TimePoint now) const;

  HealthCheck check_;
  TimePoint started_;
  TimePoint next_;
  Health status_ = Health::starting;
  int streak_ = 0;
  bool ever_passed_ = false;
};

}  // namespace eco::launch
