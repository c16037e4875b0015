#pragma once
// Fleet emission totals of one episode, per group of vehicles (the fleet, each class, each
// approach), cumulative and per window of simulated time. Pure arithmetic over the ticks.
#include <compare>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <unordered_set>

#include "fleet_monitor/telemetry.hpp"
#include "fleet_monitor/trip_tracker.hpp"

namespace eco::fleet_monitor {

enum class Scope { fleet, vehicle_class, approach };
std::string_view to_string(Scope scope);  // "fleet", "class", "approach": the database's names
std::optional<Scope> scope_from_string(std::string_view name);

// A group of vehicles: {fleet, "all"}, {vehicle_class, "av" | "human"}, {approach, edge}.
struct GroupKey {
  Scope scope = Scope::fleet;
  std::string name;
  friend auto operator<=>(const GroupKey&, const GroupKey&) = default;
};
GroupKey fleet_group();
GroupKey class_group(VehicleKind kind);
GroupKey approach_group(std::string edge);

// Totals of one group. Over an episode: co2 cumulative, rates, vehicles in the network and mean
// speed at the last tick, finished vehicles those that left the network. Over a window: co2 in
// the window, rates its mean over the observed time, vehicles_in_network the distinct vehicles
// seen, vehicles_finished the trips that ended in it, mean speed over its vehicle-steps.
struct GroupTotals {
  double co2_g = 0.0;
  double sumo_co2_g = 0.0;
  double co2_rate_g_per_s = 0.0;
  double sumo_co2_rate_g_per_s = 0.0;
  std::uint64_t vehicles_in_network = 0;
  std::uint64_t vehicles_finished = 0;
  double mean_speed_m_s = 0.0;
};

// Always holds the fleet and both classes; approaches once a vehicle was seen on them.
using TotalsSnapshot = std::map<GroupKey, GroupTotals>;

class FleetTotals {
 public:
  FleetTotals();
  // One tick with every vehicle in the network: the current values are replaced, the
  // cumulative ones grow by rate × step_s.
  void observe(const Tick& tick, std::span<const VehicleStep> steps);
  // A recorded trip; only vehicles that left the network count as finished.
  void count_finished(const Trip& trip);
  // Cumulative values saved by an earlier run (co2 and finished counts), to continue from.
  void restore(const TotalsSnapshot& saved);

  const TotalsSnapshot& totals() const { return totals_; }
  const GroupTotals& group(const GroupKey& key) const;

 private:
  TotalsSnapshot totals_;
};

struct ClosedWindow {
  std::string episode_id;
  std::uint64_t index = 0;
  double start_s = 0.0;
  double end_s = 0.0;
  double observed_s = 0.0;  // simulated time of the ticks seen in it
  bool partial = false;     // some of its ticks were not seen
  TotalsSnapshot groups;
};

class WindowAccumulator {
 public:
  WindowAccumulator(std::string episode_id, double window_s);

  // One tick; `gap_before`: ticks before this one were missed (late join, restart, lost
  // clock). Returns the window that this tick's time closes, if any.
  std::optional<ClosedWindow> observe(const Tick& tick, std::span<const VehicleStep> steps,
                                      bool gap_before);
  // A trip recorded in the current tick counts in the open window.
  void count_finished(const Trip& trip);
  // The open window, ended at the end of its last observed step (episode end).
  std::optional<ClosedWindow> close();

  double window_s() const { return window_s_; }

 private:
  struct Accumulated {
    double co2_g = 0.0;
    double sumo_co2_g = 0.0;
    std::unordered_set<std::string> vehicles;
    std::uint64_t finished = 0;
    double speed_sum = 0.0;
    std::uint64_t steps = 0;
  };
  struct Open {
    std::uint64_t index = 0;
    double observed_s = 0.0;
    double last_end_s = 0.0;
    bool partial = false;
    std::map<GroupKey, Accumulated> groups;
  };
  ClosedWindow finish(Open& open, double end_s) const;

  std::string episode_id_;
  double window_s_;
  std::optional<Open> open_;
};

}  // namespace eco::fleet_monitor
