#pragma once
// The emission monitor without its I/O: episode events, clocks and vehicle states go in (already
// converted from DDS, stamped with wall time), trips, windows, episode progress and final
// reports come out, to be stored and published by the caller (monitor_node). Everything about
// episodes lives here: which one is open, when it ends, what a restart resumes, what silence
// closes, which samples are rejected.
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fleet_monitor/emission_rates.hpp"
#include "fleet_monitor/episode_record.hpp"
#include "fleet_monitor/fleet_totals.hpp"
#include "fleet_monitor/rejection_log.hpp"
#include "fleet_monitor/tick_assembler.hpp"
#include "fleet_monitor/trip_tracker.hpp"

namespace eco::fleet_monitor {

struct MonitorTiming {
  double window_s = 60.0;  // simulated
  std::chrono::milliseconds silence_timeout{10'000};
  // A clock waits this long for states still in flight on the other reader.
  std::chrono::milliseconds tick_grace{20};
  // A clock that says how many states its tick has waits this long for those not yet in (a
  // reliable writer repairing a lost one sends it after later ticks' data).
  std::chrono::milliseconds repair_wait{2'000};
  // An end event waits this long for the episode's last clocks, which travel on another topic.
  std::chrono::milliseconds finish_grace{500};
  // States whose clock has not come after this long are dropped. Long enough for a monitor
  // stalled for a few seconds (its clocks repaired after it resumes) to keep them.
  std::chrono::milliseconds state_expiry{5'000};
};

// What a report says: the open episode, or the last one after it ended.
struct MonitorSnapshot {
  std::string episode_id;
  std::string scenario_id;
  bool episode_open = false;
  std::uint64_t tick = 0;
  double time_s = 0.0;
  TotalsSnapshot totals;
  std::optional<ClosedWindow> last_window;
  std::uint64_t trips_recorded = 0;
  std::uint64_t partial_trips = 0;
  std::uint64_t samples_rejected = 0;
};

struct MonitorOutput {
  std::vector<EpisodeProgress> progress;  // episode rows and totals to save, in order
  std::vector<Trip> trips;
  std::vector<ClosedWindow> windows;
  // Episodes that ended while no monitor watched them: finish their rows if still running.
  std::vector<std::pair<std::string, EpisodeStatus>> ended_unobserved;
  std::vector<MonitorSnapshot> final_reports;  // one per episode that ended

  bool empty() const {
    return progress.empty() && trips.empty() && windows.empty() && ended_unobserved.empty() &&
           final_reports.empty();
  }
  void append(MonitorOutput&& other);
};

class FleetMonitor {
 public:
  // All three must outlive the monitor.
  FleetMonitor(MonitorTiming timing, RateModel& rates, EpisodeHistory& history, RejectionLog& log);

  void on_episode_event(const EpisodeNotice& event, WallTime now);
  void on_clock(const TickClock& clock, WallTime now);
  void on_vehicle_state(const VehicleSample& state, WallTime now);

  // Processes the ticks that are complete, episode ends that are due and silence.
  MonitorOutput advance(WallTime now);
  // Shutdown: processes every tick whose clock is in, without waiting. Open trips stay open:
  // a restarted monitor resumes the episode and records them as partial.
  MonitorOutput flush(WallTime now);

  MonitorSnapshot snapshot() const;
  // The open episode's row and totals, for the periodic save.
  std::optional<EpisodeProgress> progress() const;

 private:
  struct Episode {
    Episode(const std::string& id, bool from_start, double window_s)
        : trips(id, from_start), windows(id, window_s), watched_from_start(from_start) {}
    EpisodeRecord record;
    TripTracker trips;
    FleetTotals totals;
    WindowAccumulator windows;
    bool watched_from_start;  // this run of the monitor saw its first tick
    bool has_tick = false;
    std::uint64_t trips_recorded = 0;
    std::uint64_t partial_trips = 0;
    std::optional<ClosedWindow> last_window;
  };
  struct FinishRequest {
    EpisodeStatus status;
    std::uint64_t tick;
    WallTime deadline;
  };

  void process(TickAssembler::Ready& ready, WallTime now, MonitorOutput& out);
  // `prior`: what the history holds of it (a restart), if anything.
  void open_episode(const TickClock& clock, std::optional<EpisodeResume> prior, WallTime now,
                    MonitorOutput& out);
  void close_episode(EpisodeStatus status, TripEnd why, WallTime now, MonitorOutput& out);
  void record_trip(Trip trip, MonitorOutput& out);
  void reject_states(std::vector<VehicleSample>& states, const std::string& reason, WallTime now);
  MonitorSnapshot snapshot_of(const Episode& episode) const;

  MonitorTiming timing_;
  RateModel& rates_;
  EpisodeHistory& history_;
  RejectionLog& log_;
  TickAssembler assembler_;
  std::optional<Episode> open_;
  MonitorSnapshot last_;  // of the last episode that ended
  // EPISODE_STARTED events, newest last, bounded: scenario, seed and first tick of each.
  std::map<std::string, EpisodeNotice> started_;
  std::deque<std::string> started_order_;
  std::map<std::string, FinishRequest> finishing_;
  std::set<std::string> ended_;  // finished or aborted: their samples are refused
  WallTime last_data_{};
  std::vector<double> rate_scratch_;
  std::vector<VehicleStep> step_scratch_;
};

}  // namespace eco::fleet_monitor
