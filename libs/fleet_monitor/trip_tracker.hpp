#pragma once
// Trip accounting per vehicle, from the ticks of one episode: pure bookkeeping, no DDS, no
// database. Conventions are those of the offline metrics (libs/metrics, libs/sumo/episode): a
// state at time t covers the step [t, t + step_s); each step adds rate × step_s of CO2 and
// speed × step_s of distance; a vehicle departs at its first state's time and arrives at the end
// of its last step, so trip time = steps × step_s; stopped below metrics::kStoppedSpeed_m_s, a
// stop being a moving → stopped transition (a vehicle that enters stopped makes one).
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "fleet_monitor/telemetry.hpp"

namespace eco::fleet_monitor {

// Why a trip record was written.
enum class TripEnd {
  left_network,  // no state in a tick after it had one: the trip is over
  episode_end,   // the episode finished or was aborted with the vehicle still driving
  silence,       // the simulator fell silent; it is presumed dead
  superseded,    // a new episode began without the end of this one
};
std::string_view to_string(TripEnd end);

struct Trip {
  std::string episode_id;
  std::string vehicle_id;
  std::string vehicle_type;
  VehicleKind kind = VehicleKind::human;
  std::string first_edge;  // approach of the first lane it was seen on
  double depart_s = 0.0;
  double arrival_s = 0.0;
  double distance_m = 0.0;
  double co2_g = 0.0;
  double sumo_co2_g = 0.0;
  double stopped_s = 0.0;
  std::uint32_t stops = 0;
  // Not a whole trip: the monitor did not see its start (it joined or restarted mid-episode) or
  // its end (episode end, silence). Partial trips are kept, never mixed with whole ones.
  bool partial = false;
  TripEnd end = TripEnd::left_network;

  friend bool operator==(const Trip&, const Trip&) = default;
};

class TripTracker {
 public:
  // Which vehicles get partial trips because their start was not seen: those of the first tick
  // observed, unless it is the episode's first tick at time 0 (the network starts empty: whoever
  // is in it has just been inserted); the real simulator publishes from the end of its warm-up
  // on, with vehicles driving already. `observed_from_start` false (a late join or a restart):
  // those of the first kSettlingTicks ticks, as the first tick may lack the states of vehicles in
  // the network (the state and clock readers match their writers at slightly different moments)
  // and those show up one tick later.
  static constexpr int kSettlingTicks = 2;
  TripTracker(std::string episode_id, bool observed_from_start);

  // Vehicles whose trip was recorded already (by an earlier run of the monitor): a state of one
  // starts no second trip for it.
  void mark_recorded(const std::vector<std::string>& vehicle_ids);

  struct TickResult {
    std::vector<Trip> finished;           // left the network in this tick
    std::vector<std::string> reappeared;  // a state of a vehicle whose trip is recorded already
  };
  // One tick and every vehicle in the network during it (at most one step per vehicle).
  // `unmeasured`: vehicles whose state in this tick was rejected. They are still in the network
  // (a bad sample must not end a trip), but the step is missing from their trip: it becomes
  // partial, as does a trip whose first state follows a rejected one.
  TickResult observe(const Tick& tick, std::span<const VehicleStep> steps,
                     std::span<const std::string> unmeasured = {});

  // Ends every open trip, as partial, at the end of its last step.
  std::vector<Trip> close_all(TripEnd why);

  std::size_t open_trips() const { return open_.size(); }
  bool is_open(const std::string& vehicle_id) const { return open_.contains(vehicle_id); }

 private:
  struct Open {
    Trip trip;
    std::uint64_t last_tick = 0;
    bool stopped = false;
  };
  Trip finish(Open& open, TripEnd why) const;

  std::string episode_id_;
  bool observed_from_start_;
  bool first_tick_ = true;
  int settling_ticks_left_ = 0;
  std::unordered_map<std::string, Open> open_;
  std::unordered_set<std::string> recorded_;
  // Vehicles without a trip whose state was rejected in the previous tick: if their first
  // accepted state follows, their trip misses its first step.
  std::unordered_set<std::string> unmeasured_before_;
};

}  // namespace eco::fleet_monitor
