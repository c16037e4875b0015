#pragma once
// What the monitor can tell about the other services from the DDS topics it reads: each service
// publishes one topic the monitor subscribes to, so a matched writer says the service is up and
// its last sample is its heartbeat. The simulator's clock also carries the lockstep's command
// counts (misses are AV-ticks that fell back), and the policy's commands name the policy.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fleet_monitor/telemetry.hpp"

namespace eco::fleet_monitor {

struct ServiceStatus {
  std::string name;   // "simulator", "spat", "policy", "emission-monitor"
  std::string topic;  // what the monitor hears it on
  bool up = false;    // a writer of the topic is matched (DDS liveliness), or this monitor
  std::size_t writers = 0;
  std::optional<double> last_seen_s;  // wall seconds since its last sample; none heard yet
  std::uint64_t samples = 0;          // since the monitor started
};

// The lockstep counts as one clock carries them (cumulative over its episode).
struct LockstepCounts {
  std::string episode_id;
  std::uint64_t tick = 0;
  std::uint64_t applied = 0;
  std::uint64_t missed = 0;
  std::uint64_t stale_spat = 0;
};

struct LockstepStatus {
  LockstepCounts counts;  // of the newest clock; empty episode_id before the first
  // Per tick between the last two clocks seen of the episode (they may be ticks apart when
  // clocks were lost): AV-ticks that fell back and commands decided on stale SPaT.
  double missed_per_tick = 0.0;
  double stale_spat_per_tick = 0.0;
  std::string policy;  // of the newest command; empty before the first
  std::uint32_t policy_version = 0;
};

class HealthWatch {
 public:
  struct Service {
    std::string name;
    std::string topic;
  };
  // `self`: the monitor's own name, always up.
  HealthWatch(std::string self, std::vector<Service> services);

  // `count` samples of `service` arrived at `now`; unknown names are ignored.
  void heard(std::string_view service, std::size_t count, WallTime now);
  void matched(std::string_view service, std::size_t writers);
  void on_clock(const LockstepCounts& counts);
  void on_command(const std::string& policy, std::uint32_t version);

  std::vector<ServiceStatus> services(WallTime now) const;
  const LockstepStatus& lockstep() const { return lockstep_; }

 private:
  struct Watched {
    Service service;
    std::size_t writers = 0;
    std::optional<WallTime> last;
    std::uint64_t samples = 0;
  };
  std::string self_;
  std::vector<Watched> watched_;
  LockstepStatus lockstep_;
};

}  // namespace eco::fleet_monitor
