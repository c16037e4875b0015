#pragma once
// An episode as a time series: one point per report period (and one at its end), what the
// dashboard draws live and what the database keeps (table `series`) to draw past runs the same
// way.
#include <cstdint>
#include <map>
#include <string>

#include "fleet_monitor/fleet_monitor.hpp"
#include "fleet_monitor/service_health.hpp"

namespace eco::fleet_monitor {

// Whole trips (partial = 0) of an episode: how many and their CO2, per class.
struct WholeTrips {
  std::uint64_t count = 0;
  double co2_g = 0.0;
};
using WholeTripTally = std::map<VehicleKind, WholeTrips>;

// One class ("av", "human") or the fleet ("all") at one tick.
struct ClassPoint {
  double co2_g = 0.0;  // cumulative over the episode
  double co2_rate_g_per_s = 0.0;
  std::uint64_t vehicles_in_network = 0;
  std::uint64_t vehicles_finished = 0;
  double mean_speed_m_s = 0.0;
  std::uint64_t whole_trips = 0;  // their mean CO2 per vehicle is whole_trip_co2_g / whole_trips
  double whole_trip_co2_g = 0.0;
};

struct SeriesPoint {
  std::string episode_id;
  std::uint64_t tick = 0;
  double time_s = 0.0;
  std::map<std::string, ClassPoint> classes;  // "all", "av", "human"
  // The lockstep's cumulative counts (see LockstepCounts); zero when its clocks carry none.
  std::uint64_t commands_applied = 0;
  std::uint64_t commands_missed = 0;
  std::uint64_t commands_stale_spat = 0;
};

// The names of SeriesPoint::classes, in the order the dashboard lists them.
inline constexpr const char* kSeriesClasses[] = {"all", "av", "human"};

// The point of `snapshot`'s episode; the lockstep counts only when they are of that episode.
SeriesPoint series_point(const MonitorSnapshot& snapshot, const WholeTripTally& whole,
                         const LockstepCounts& lockstep);

}  // namespace eco::fleet_monitor
