#include "fleet_monitor/emission_rates.hpp"

#include <stdexcept>

namespace eco::fleet_monitor {
namespace {

// Telemetry carries no road grade; the studied approaches are flat.
constexpr double kGradePct = 0.0;
// Distinct unknown types remembered; beyond it (a peer inventing ids) they are not cached.
constexpr std::size_t kMaxCachedTypes = 256;

}  // namespace

NeuralMovesRates::NeuralMovesRates(const emissions::FleetEmissions& fleet, RejectionLog& log)
    : fleet_(fleet), log_(log), batch_(fleet.make_batch()) {
  const emissions::FleetConfig& config = fleet.config();
  if (config.default_class) {
    // Any unlisted type maps to the default; "" is never a listed vType.
    fallback_group_ = fleet.group_of("");
    fallback_name_ = emissions::to_string(*config.default_class);
  } else if (!config.vehicle_types.empty()) {
    // No default in the fleet file: the monitor must still charge the vehicle something, and
    // the first listed class is as good a guess as any; the warning says which it took.
    const auto& [type, vehicle_class] = *config.vehicle_types.begin();
    fallback_group_ = fleet.group_of(type);
    fallback_name_ = emissions::to_string(vehicle_class) + " (of vehicle type '" + type +
                     "'; the fleet file has no default)";
  } else {
    throw std::invalid_argument("the fleet file defines no vehicle class");
  }
}

std::size_t NeuralMovesRates::group_for(const std::string& vehicle_type, WallTime now) {
  const auto it = groups_.find(vehicle_type);
  if (it != groups_.end()) return it->second;
  std::size_t group = fallback_group_;
  if (fleet_.config().vehicle_types.contains(vehicle_type)) {
    group = fleet_.group_of(vehicle_type);
  } else {
    // Named once per type while the cache has room; after that under one reason, so that a
    // peer inventing types cannot grow the log's table.
    const bool cached = groups_.size() < kMaxCachedTypes;
    log_.warn(cached ? "vehicle type '" + vehicle_type.substr(0, 64) + "' is not in the fleet file"
                     : std::string("vehicle type not in the fleet file"),
              "using " + fallback_name_, now);
  }
  if (groups_.size() < kMaxCachedTypes) groups_.emplace(vehicle_type, group);
  return group;
}

void NeuralMovesRates::rates(std::span<const VehicleSample> states, std::vector<double>& out,
                             WallTime now) {
  out.assign(states.size(), 0.0);
  batch_.clear();
  for (std::size_t i = 0; i < states.size(); ++i) {
    const VehicleSample& s = states[i];
    batch_.add(group_for(s.vehicle_type, now), i, s.speed_m_s, s.accel_m_s2, kGradePct);
  }
  batch_.evaluate();
  for (const auto& r : batch_.results()) out[r.vehicle] = r.co2_g_per_s;
}

}  // namespace eco::fleet_monitor
