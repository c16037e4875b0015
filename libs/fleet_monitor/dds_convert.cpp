#include "fleet_monitor/dds_convert.hpp"

namespace eco::fleet_monitor {
namespace {

eco_msgs::fleet::EmissionTotals to_dds(const GroupTotals& g) {
  eco_msgs::fleet::EmissionTotals t;
  t.co2_g(g.co2_g);
  t.sumo_co2_g(g.sumo_co2_g);
  t.co2_rate_g_per_s(g.co2_rate_g_per_s);
  t.sumo_co2_rate_g_per_s(g.sumo_co2_rate_g_per_s);
  t.vehicles_in_network(static_cast<std::uint32_t>(g.vehicles_in_network));
  t.vehicles_finished(static_cast<std::uint32_t>(g.vehicles_finished));
  t.mean_speed_m_s(g.mean_speed_m_s);
  return t;
}

GroupTotals group(const TotalsSnapshot& totals, const GroupKey& key) {
  const auto it = totals.find(key);
  return it == totals.end() ? GroupTotals{} : it->second;
}

}  // namespace

VehicleSample from_dds(const eco_msgs::v2x::VehicleState& s) {
  VehicleSample v;
  v.vehicle_id = s.vehicle_id();
  v.tick = s.tick();
  v.time_s = s.time_s();
  v.vehicle_type = s.vehicle_type();
  v.is_av = s.is_av();
  v.lane_id = s.lane_id();
  v.lane_position_m = s.lane_position_m();
  v.speed_m_s = s.speed_m_s();
  v.accel_m_s2 = s.accel_m_s2();
  v.x_m = s.x_m();
  v.y_m = s.y_m();
  v.sumo_co2_mg_per_s = s.sumo_co2_mg_per_s();
  return v;
}

TickClock from_dds(const eco_msgs::sim::Clock& c) {
  return {c.simulation_id(), c.episode_id(), c.tick(), c.time_s(), c.step_s(), c.vehicle_states()};
}

LockstepCounts lockstep_of(const eco_msgs::sim::Clock& c) {
  return {c.episode_id(), c.tick(), c.commands_applied(), c.commands_missed(),
          c.commands_stale_spat()};
}

std::optional<EpisodeNotice> from_dds(const eco_msgs::sim::EpisodeEvent& e) {
  EpisodeNotice n;
  switch (e.kind()) {
    case eco_msgs::sim::EPISODE_STARTED:
      n.kind = EpisodeEventKind::started;
      break;
    case eco_msgs::sim::EPISODE_FINISHED:
      n.kind = EpisodeEventKind::finished;
      break;
    case eco_msgs::sim::EPISODE_ABORTED:
      n.kind = EpisodeEventKind::aborted;
      break;
    default:
      return std::nullopt;
  }
  n.episode_id = e.episode_id();
  n.scenario_id = e.scenario_id();
  n.seed = e.seed();
  n.tick = e.tick();
  n.time_s = e.time_s();
  return n;
}

eco_msgs::fleet::EmissionReport to_report(const MonitorSnapshot& s, const std::string& monitor_id,
                                          bool final_report, bool simulator_matched) {
  eco_msgs::fleet::EmissionReport r;
  r.monitor_id(monitor_id);
  r.episode_id(s.episode_id);
  r.scenario_id(s.scenario_id);
  r.episode_open(s.episode_open);
  r.final_report(final_report);
  r.tick(s.tick);
  r.time_s(s.time_s);
  r.av(to_dds(group(s.totals, class_group(VehicleKind::av))));
  r.human(to_dds(group(s.totals, class_group(VehicleKind::human))));
  r.all(to_dds(group(s.totals, fleet_group())));
  for (const auto& [key, g] : s.totals) {
    if (key.scope != Scope::approach) continue;
    eco_msgs::fleet::ApproachTotals a;
    a.approach(key.name);
    a.totals(to_dds(g));
    r.approaches().push_back(std::move(a));
  }
  r.has_window(s.last_window.has_value());
  if (s.last_window) {
    const ClosedWindow& w = *s.last_window;
    eco_msgs::fleet::EmissionWindow out;
    out.index(static_cast<std::uint32_t>(w.index));
    out.start_s(w.start_s);
    out.end_s(w.end_s);
    out.observed_s(w.observed_s);
    out.partial(w.partial);
    out.av(to_dds(group(w.groups, class_group(VehicleKind::av))));
    out.human(to_dds(group(w.groups, class_group(VehicleKind::human))));
    out.all(to_dds(group(w.groups, fleet_group())));
    r.last_window(std::move(out));
  }
  r.trips_recorded(static_cast<std::uint32_t>(s.trips_recorded));
  r.partial_trips(static_cast<std::uint32_t>(s.partial_trips));
  r.samples_rejected(s.samples_rejected);
  r.simulator_matched(simulator_matched);
  return r;
}

eco_msgs::fleet::TripRecord to_trip_record(const Trip& t, const std::string& scenario_id) {
  eco_msgs::fleet::TripRecord r;
  r.vehicle_id(t.vehicle_id);
  r.scenario_id(scenario_id);
  r.approach_edge(t.first_edge);
  r.kind(t.kind == VehicleKind::av ? eco_msgs::fleet::AV : eco_msgs::fleet::HUMAN);
  r.depart_s(t.depart_s);
  r.arrival_s(t.arrival_s);
  r.distance_m(t.distance_m);
  r.co2_g(t.co2_g);
  r.sumo_co2_g(t.sumo_co2_g);
  r.stopped_s(t.stopped_s);
  r.stops(t.stops);
  return r;
}

}  // namespace eco::fleet_monitor
