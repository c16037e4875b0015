#include "launch/health.hpp"

namespace eco::launch {

const char* health_name(Health h) {
  switch (h) {
    case Health::starting:
      return "starting";
    case Health::healthy:
      return "healthy";
    case Health::unhealthy:
      return "unhealthy";
  }
  return "?";
}

HealthTracker::HealthTracker(const HealthCheck& check, TimePoint started)
    : check_(check), started_(started) {
  next_ = started + (in_start_period(started) ? check_.start_interval : check_.interval);
}

bool HealthTracker::in_start_period(TimePoint now) const {
  return !ever_passed_ && now < started_ + check_.start_period;
}

bool HealthTracker::record(bool passed, TimePoint now) {
  const Health before = status_;
  if (passed) {
    ever_passed_ = true;
    streak_ = 0;
    status_ = Health::healthy;
  } else if (!in_start_period(now)) {
    if (++streak_ >= check_.retries) status_ = Health::unhealthy;
  }
  next_ = now + (in_start_period(now) ? check_.start_interval : check_.interval);
  return status_ != before;
}

}  // namespace eco::launch
