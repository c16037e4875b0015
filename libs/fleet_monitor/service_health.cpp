#include "fleet_monitor/service_health.hpp"

namespace eco::fleet_monitor {

HealthWatch::HealthWatch(std::string self, std::vector<Service> services) : self_(std::move(self)) {
  for (auto& s : services) watched_.push_back({std::move(s), 0, std::nullopt, 0});
}

void HealthWatch::heard(std::string_view service, std::size_t count, WallTime now) {
  if (count == 0) return;
  for (auto& w : watched_) {
    if (w.service.name != service) continue;
    w.last = now;
    w.samples += count;
  }
}

void HealthWatch::matched(std::string_view service, std::size_t writers) {
  for (auto& w : watched_) {
    if (w.service.name == service) w.writers = writers;
  }
}

void HealthWatch::on_clock(const LockstepCounts& c) {
  LockstepCounts& last = lockstep_.counts;
  // Rates only between two clocks of one episode, in order; a new episode starts from its own.
  const bool follows = c.episode_id == last.episode_id && c.tick > last.tick &&
                       c.missed >= last.missed && c.stale_spat >= last.stale_spat;
  if (follows) {
    const auto ticks = static_cast<double>(c.tick - last.tick);
    lockstep_.missed_per_tick = static_cast<double>(c.missed - last.missed) / ticks;
    lockstep_.stale_spat_per_tick = static_cast<double>(c.stale_spat - last.stale_spat) / ticks;
  } else if (c.episode_id != last.episode_id) {
    lockstep_.missed_per_tick = 0.0;
    lockstep_.stale_spat_per_tick = 0.0;
  } else if (c.tick <= last.tick) {
    return;  // a repeated or older clock: the newer counts stay
  }
  last = c;
}

void HealthWatch::on_command(const std::string& policy, std::uint32_t version) {
  lockstep_.policy = policy;
  lockstep_.policy_version = version;
}

std::vector<ServiceStatus> HealthWatch::services(WallTime now) const {
  std::vector<ServiceStatus> out;
  out.push_back({self_, "", true, 0, 0.0, 0});
  for (const auto& w : watched_) {
    ServiceStatus s{w.service.name, w.service.topic, w.writers > 0,
                    w.writers,      std::nullopt,    w.samples};
    if (w.last) s.last_seen_s = std::chrono::duration<double>(now - *w.last).count();
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace eco::fleet_monitor
