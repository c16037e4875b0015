#pragma once
// Puts each tick together from two topics: the vehicle states of a tick are written before its
// clock, on another writer. A clock that says how many states its tick has completes the tick
// once they are all in (a state lost and repaired may come after later ticks' data), or after
// `repair_wait`; one that does not say completes it when data of a later tick shows up or a
// short grace has passed (allowing for a reader delivering a moment later). Clocks of an episode
// are taken in tick order, and a clock that skips a tick waits up to `repair_wait` for the
// skipped one (a lost clock repaired after the next).
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "fleet_monitor/telemetry.hpp"

namespace eco::fleet_monitor {

class TickAssembler {
 public:
  // Holds a state until its tick's clock; refuses a second state of a vehicle in a tick.
  std::optional<std::string> add_state(VehicleSample state, WallTime now);
  // A vehicle whose state for `tick` was rejected: it is in the network, unmeasured.
  void add_unmeasured(std::string vehicle_id, std::uint64_t tick, WallTime now);
  void add_clock(TickClock clock, WallTime now);

  struct Ready {
    TickClock clock;
    std::vector<VehicleSample> states;    // of clock.tick, in arrival order
    std::vector<VehicleSample> stale;     // of earlier ticks: late, or their clock never came
    std::vector<std::string> unmeasured;  // of clock.tick, without an accepted state
  };
  // The oldest clock whose tick is complete, with its states; with `force`, the oldest clock
  // regardless of the grace (the episode is ending and nothing more will come).
  std::optional<Ready> next(WallTime now, std::chrono::milliseconds grace,
                            std::chrono::milliseconds repair_wait, bool force = false);

  // States waiting longer than `max_age` for a clock that is not coming.
  std::vector<VehicleSample> expire(WallTime now, std::chrono::milliseconds max_age);
  // States of ticks up to `tick` that are still waiting: an episode ended at that tick, and they
  // belong to it (they must not be mistaken for the next episode's states of the same tick).
  std::vector<VehicleSample> drop_through(std::uint64_t tick);

  bool has_clock() const { return !clocks_.empty(); }
  bool has_clock_of(const std::string& episode_id) const;
  const TickClock& front_clock() const { return clocks_.front().clock; }
  std::size_t pending_states() const;

 private:
  struct QueuedClock {
    TickClock clock;
    WallTime received;
  };
  struct PendingTick {
    WallTime first_arrival;
    std::vector<VehicleSample> states;
    std::unordered_set<std::string> vehicles;
    std::unordered_set<std::string> unmeasured;
  };
  // States of `tick` in so far, accepted or not.
  std::size_t arrived(std::uint64_t tick) const;

  std::deque<QueuedClock> clocks_;  // in arrival order, but by tick within an episode
  std::map<std::uint64_t, PendingTick> pending_;
  // The last clock handed out: the next of its episode is expected at tick + 1.
  std::optional<TickClock> last_;
};

}  // namespace eco::fleet_monitor
