#include "fleet_monitor/series.hpp"

namespace eco::fleet_monitor {

SeriesPoint series_point(const MonitorSnapshot& s, const WholeTripTally& whole,
                         const LockstepCounts& lockstep) {
  SeriesPoint p;
  p.episode_id = s.episode_id;
  p.tick = s.tick;
  p.time_s = s.time_s;
  const auto fill = [&](const std::string& name, const GroupKey& key) {
    ClassPoint& c = p.classes[name];
    if (const auto it = s.totals.find(key); it != s.totals.end()) {
      const GroupTotals& g = it->second;
      c.co2_g = g.co2_g;
      c.co2_rate_g_per_s = g.co2_rate_g_per_s;
      c.vehicles_in_network = g.vehicles_in_network;
      c.vehicles_finished = g.vehicles_finished;
      c.mean_speed_m_s = g.mean_speed_m_s;
    }
  };
  fill("all", fleet_group());
  fill("av", class_group(VehicleKind::av));
  fill("human", class_group(VehicleKind::human));
  for (const auto& [kind, w] : whole) {
    for (const std::string& name : {std::string(to_string(kind)), std::string("all")}) {
      p.classes[name].whole_trips += w.count;
      p.classes[name].whole_trip_co2_g += w.co2_g;
    }
  }
  if (lockstep.episode_id == s.episode_id) {
    p.commands_applied = lockstep.applied;
    p.commands_missed = lockstep.missed;
    p.commands_stale_spat = lockstep.stale_spat;
  }
  return p;
}

}  // namespace eco::fleet_monitor
