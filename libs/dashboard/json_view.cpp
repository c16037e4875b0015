#include "dashboard/json_view.hpp"

namespace eco::dashboard {
namespace fm = fleet_monitor;
using nlohmann::json;
namespace {

json totals_json(const fm::GroupTotals& g) {
  return {{"co2_g", g.co2_g},
          {"sumo_co2_g", g.sumo_co2_g},
          {"co2_rate_g_per_s", g.co2_rate_g_per_s},
          {"sumo_co2_rate_g_per_s", g.sumo_co2_rate_g_per_s},
          {"vehicles_in_network", g.vehicles_in_network},
          {"vehicles_finished", g.vehicles_finished},
          {"mean_speed_m_s", g.mean_speed_m_s}};
}

json record_json(const fm::EpisodeRecord& r) {
  return {{"episode_id", r.episode_id},
          {"scenario_id", r.scenario_id},
          {"seed", r.seed ? json(*r.seed) : json(nullptr)},
          {"status", std::string(fm::to_string(r.status))},
          {"observed_from_start", r.observed_from_start},
          {"resumptions", r.resumptions},
          {"first_tick", r.first_tick},
          {"last_tick", r.last_tick},
          {"first_time_s", r.first_time_s},
          {"last_time_s", r.last_time_s}};
}

}  // namespace

json point_json(const fm::SeriesPoint& p) {
  json classes = json::object();
  for (const auto& [name, c] : p.classes) {
    classes[name] = {{"co2_g", c.co2_g},
                     {"co2_rate_g_per_s", c.co2_rate_g_per_s},
                     {"vehicles_in_network", c.vehicles_in_network},
                     {"vehicles_finished", c.vehicles_finished},
                     {"mean_speed_m_s", c.mean_speed_m_s},
                     {"whole_trips", c.whole_trips},
                     {"whole_trip_co2_g", c.whole_trip_co2_g}};
  }
  return {{"tick", p.tick},
          {"time_s", p.time_s},
          {"classes", std::move(classes)},
          {"commands_applied", p.commands_applied},
          {"commands_missed", p.commands_missed},
          {"commands_stale_spat", p.commands_stale_spat}};
}

json series_json(const std::string& episode_id, const std::vector<fm::SeriesPoint>& points) {
  json list = json::array();
  for (const auto& p : points) list.push_back(point_json(p));
  return {{"episode_id", episode_id}, {"points", std::move(list)}};
}

json approaches_json(const fm::TotalsSnapshot& totals) {
  json rows = json::array();
  for (const auto& [key, g] : totals) {
    if (key.scope != fm::Scope::approach) continue;
    json row = totals_json(g);
    row["name"] = key.name;
    // Internal lanes count toward their junction: ":C" is intersection C.
    row["kind"] = !key.name.empty() && key.name.front() == ':' ? "intersection" : "approach";
    rows.push_back(std::move(row));
  }
  return rows;
}

json baseline_json(const std::optional<IdmBaseline>& b) {
  if (!b) return nullptr;
  return {{"scenario_id", b->scenario_id},
          {"seeds", b->seeds},
          {"co2_g_per_veh", b->co2_g_per_veh},
          {"mean_speed_m_s", b->mean_speed_m_s},
          {"throughput_veh_h", b->throughput_veh_h}};
}

json services_json(const std::vector<fm::ServiceStatus>& services) {
  json list = json::array();
  for (const auto& s : services) {
    list.push_back({{"name", s.name},
                    {"topic", s.topic},
                    {"up", s.up},
                    {"writers", s.writers},
                    {"last_seen_s", s.last_seen_s ? json(*s.last_seen_s) : json(nullptr)},
                    {"samples", s.samples}});
  }
  return list;
}

json lockstep_json(const fm::LockstepStatus& l) {
  return {{"episode_id", l.counts.episode_id},
          {"tick", l.counts.tick},
          {"commands_applied", l.counts.applied},
          {"commands_missed", l.counts.missed},
          {"commands_stale_spat", l.counts.stale_spat},
          {"missed_per_tick", l.missed_per_tick},
          {"stale_spat_per_tick", l.stale_spat_per_tick},
          {"policy", l.policy.empty() ? json(nullptr) : json(l.policy)},
          {"policy_version", l.policy.empty() ? json(nullptr) : json(l.policy_version)}};
}

json frame_json(const fm::FramePtr& frame, const IdmBaselines& baselines) {
  if (!frame) return {{"sequence", 0}, {"episode", nullptr}};
  const fm::MonitorSnapshot& s = frame->snapshot;
  json out = {{"sequence", frame->sequence},
              {"services", services_json(frame->services)},
              {"lockstep", lockstep_json(frame->lockstep)},
              {"samples_rejected", s.samples_rejected}};
  if (s.episode_id.empty()) {
    out["episode"] = nullptr;
    return out;
  }
  out["episode"] = {{"episode_id", s.episode_id},
                    {"scenario_id", s.scenario_id},
                    {"open", s.episode_open},
                    {"tick", s.tick},
                    {"time_s", s.time_s},
                    {"trips_recorded", s.trips_recorded},
                    {"partial_trips", s.partial_trips}};
  json totals = json::object();
  const auto get = [&](const fm::GroupKey& k) {
    const auto it = s.totals.find(k);
    return it == s.totals.end() ? fm::GroupTotals{} : it->second;
  };
  const fm::GroupTotals all = get(fm::fleet_group());
  const fm::GroupTotals av = get(fm::class_group(fm::VehicleKind::av));
  totals["all"] = totals_json(all);
  totals["av"] = totals_json(av);
  totals["human"] = totals_json(get(fm::class_group(fm::VehicleKind::human)));
  out["totals"] = std::move(totals);
  // The AV share of the vehicles in the network now (the scenario's penetration applies to
  // the studied approach only, so the fleet's share is lower).
  out["av_share"] = all.vehicles_in_network == 0
                        ? json(nullptr)
                        : json(static_cast<double>(av.vehicles_in_network) /
                               static_cast<double>(all.vehicles_in_network));
  out["approaches"] = approaches_json(s.totals);
  out["point"] = point_json(frame->point);
  out["idm_baseline"] = baseline_json(baselines.find(s.scenario_id));
  return out;
}

json episodes_json(const std::vector<fm::EpisodeListing>& episodes) {
  json list = json::array();
  for (const auto& e : episodes) {
    json row = record_json(e.record);
    row["updated_at"] = e.updated_at;
    row["co2_g"] = e.co2_g;
    list.push_back(std::move(row));
  }
  return {{"episodes", std::move(list)}};
}

json episode_json(const fm::EpisodeRecord& record, const fm::TotalsSnapshot& totals,
                  const IdmBaselines& baselines) {
  json out = record_json(record);
  json classes = json::object();
  for (const auto& [key, g] : totals) {
    if (key.scope != fm::Scope::approach) classes[key.name] = totals_json(g);
  }
  out["totals"] = std::move(classes);
  out["approaches"] = approaches_json(totals);
  out["idm_baseline"] = baseline_json(baselines.find(record.scenario_id));
  return out;
}

}  // namespace eco::dashboard
