#include "fleet_monitor/fleet_totals.hpp"

#include <cmath>

namespace eco::fleet_monitor {
namespace {

// The three groups every vehicle step counts in.
template <typename F>
void for_groups(VehicleKind kind, const std::string& approach, F&& f) {
  f(fleet_group());
  f(class_group(kind));
  f(approach_group(approach));
}

}  // namespace

std::string_view to_string(Scope scope) {
  switch (scope) {
    case Scope::fleet:
      return "fleet";
    case Scope::vehicle_class:
      return "class";
    case Scope::approach:
      return "approach";
  }
  return "fleet";
}

std::optional<Scope> scope_from_string(std::string_view name) {
  if (name == "fleet") return Scope::fleet;
  if (name == "class") return Scope::vehicle_class;
  if (name == "approach") return Scope::approach;
  return std::nullopt;
}

GroupKey fleet_group() { return {Scope::fleet, "all"}; }
GroupKey class_group(VehicleKind kind) {
  return {Scope::vehicle_class, std::string(to_string(kind))};
}
GroupKey approach_group(std::string edge) { return {Scope::approach, std::move(edge)}; }

FleetTotals::FleetTotals() {
  totals_[fleet_group()];
  totals_[class_group(VehicleKind::av)];
  totals_[class_group(VehicleKind::human)];
}

void FleetTotals::observe(const Tick& tick, std::span<const VehicleStep> steps) {
  for (auto& [key, g] : totals_) {
    g.co2_rate_g_per_s = g.sumo_co2_rate_g_per_s = g.mean_speed_m_s = 0.0;
    g.vehicles_in_network = 0;
  }
  for (const VehicleStep& s : steps) {
    for_groups(s.kind, s.approach, [&](const GroupKey& key) {
      GroupTotals& g = totals_[key];
      g.co2_g += s.co2_g_per_s * tick.step_s;
      g.sumo_co2_g += s.sumo_co2_g_per_s * tick.step_s;
      g.co2_rate_g_per_s += s.co2_g_per_s;
      g.sumo_co2_rate_g_per_s += s.sumo_co2_g_per_s;
      g.mean_speed_m_s += s.speed_m_s;  // a sum until divided below
      ++g.vehicles_in_network;
    });
  }
  for (auto& [key, g] : totals_) {
    if (g.vehicles_in_network > 0) g.mean_speed_m_s /= static_cast<double>(g.vehicles_in_network);
  }
}

void FleetTotals::count_finished(const Trip& trip) {
  if (trip.end != TripEnd::left_network) return;
  for_groups(trip.kind, trip.first_edge,
             [&](const GroupKey& key) { ++totals_[key].vehicles_finished; });
}

void FleetTotals::restore(const TotalsSnapshot& saved) {
  for (const auto& [key, s] : saved) {
    GroupTotals& g = totals_[key];
    g.co2_g = s.co2_g;
    g.sumo_co2_g = s.sumo_co2_g;
    g.vehicles_finished = s.vehicles_finished;
  }
}

const GroupTotals& FleetTotals::group(const GroupKey& key) const {
  static const GroupTotals kEmpty;
  const auto it = totals_.find(key);
  return it == totals_.end() ? kEmpty : it->second;
}

WindowAccumulator::WindowAccumulator(std::string episode_id, double window_s)
    : episode_id_(std::move(episode_id)), window_s_(window_s) {}

std::optional<ClosedWindow> WindowAccumulator::observe(const Tick& tick,
                                                       std::span<const VehicleStep> steps,
                                                       bool gap_before) {
  // Tick times are multiples of the step: the epsilon only guards against a time computed as
  // 59.999999 for 60.
  const auto index = static_cast<std::uint64_t>(std::floor(tick.time_s / window_s_ + 1e-9));
  std::optional<ClosedWindow> closed;
  if (open_ && open_->index != index) {
    closed = finish(*open_, static_cast<double>(open_->index + 1) * window_s_);
    open_.reset();
  }
  if (!open_) {
    open_ = Open{};
    open_->index = index;
    // Every window keeps the three fixed groups, so its rows always say "zero" explicitly.
    open_->groups[fleet_group()];
    open_->groups[class_group(VehicleKind::av)];
    open_->groups[class_group(VehicleKind::human)];
  }
  Open& w = *open_;
  if (gap_before) w.partial = true;
  w.observed_s += tick.step_s;
  w.last_end_s = tick.time_s + tick.step_s;
  for (const VehicleStep& s : steps) {
    for_groups(s.kind, s.approach, [&](const GroupKey& key) {
      Accumulated& a = w.groups[key];
      a.co2_g += s.co2_g_per_s * tick.step_s;
      a.sumo_co2_g += s.sumo_co2_g_per_s * tick.step_s;
      a.vehicles.insert(s.vehicle_id);
      a.speed_sum += s.speed_m_s;
      ++a.steps;
    });
  }
  return closed;
}

void WindowAccumulator::count_finished(const Trip& trip) {
  if (!open_ || trip.end != TripEnd::left_network) return;
  for_groups(trip.kind, trip.first_edge,
             [&](const GroupKey& key) { ++open_->groups[key].finished; });
}

std::optional<ClosedWindow> WindowAccumulator::close() {
  if (!open_) return std::nullopt;
  ClosedWindow closed = finish(*open_, open_->last_end_s);
  open_.reset();
  return closed;
}

ClosedWindow WindowAccumulator::finish(Open& open, double end_s) const {
  ClosedWindow c;
  c.episode_id = episode_id_;
  c.index = open.index;
  c.start_s = static_cast<double>(open.index) * window_s_;
  c.end_s = end_s;
  c.observed_s = open.observed_s;
  c.partial = open.partial;
  for (auto& [key, a] : open.groups) {
    GroupTotals& g = c.groups[key];
    g.co2_g = a.co2_g;
    g.sumo_co2_g = a.sumo_co2_g;
    if (open.observed_s > 0.0) {
      g.co2_rate_g_per_s = a.co2_g / open.observed_s;
      g.sumo_co2_rate_g_per_s = a.sumo_co2_g / open.observed_s;
    }
    g.vehicles_in_network = a.vehicles.size();
    g.vehicles_finished = a.finished;
    g.mean_speed_m_s = a.steps > 0 ? a.speed_sum / static_cast<double>(a.steps) : 0.0;
  }
  return c;
}

}  // namespace eco::fleet_monitor
