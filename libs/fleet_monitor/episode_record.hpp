#pragma once
// What the monitor keeps about an episode beyond its trips and windows: the `episodes` row and
// its cumulative totals, and what an earlier run of the monitor left of it.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fleet_monitor/fleet_totals.hpp"

namespace eco::fleet_monitor {

enum class EpisodeStatus {
  running,
  finished,  // the simulator said so
  aborted,   // the simulator said so
  lost,      // no end was seen: the simulator fell silent or moved on to another episode
};
std::string_view to_string(EpisodeStatus status);
std::optional<EpisodeStatus> episode_status_from_string(std::string_view name);

struct EpisodeRecord {
  std::string episode_id;
  std::string scenario_id;
  std::optional<long> seed;
  EpisodeStatus status = EpisodeStatus::running;
  // The first monitor run that saw it saw its first tick.
  bool observed_from_start = false;
  // How often a monitor picked it up again mid-way (a restart, or the end of a silence).
  std::uint32_t resumptions = 0;
  std::uint64_t first_tick = 0;
  std::uint64_t last_tick = 0;
  double first_time_s = 0.0;
  double last_time_s = 0.0;
};

// An episode's row with its cumulative totals, written together so that they agree.
struct EpisodeProgress {
  EpisodeRecord record;
  TotalsSnapshot totals;
};

// What an earlier run of the monitor recorded of an episode, to continue from.
struct EpisodeResume {
  EpisodeRecord record;
  std::vector<std::string> recorded_vehicles;  // vehicles with a trip row already
  std::uint64_t partial_trips = 0;
  TotalsSnapshot totals;  // cumulative co2 as last saved; vehicles_finished from the trips
};

// Where the monitor looks up episodes it did not see begin (the database, in production).
class EpisodeHistory {
 public:
  virtual ~EpisodeHistory() = default;
  virtual std::optional<EpisodeResume> find(const std::string& episode_id) = 0;
};

}  // namespace eco::fleet_monitor
