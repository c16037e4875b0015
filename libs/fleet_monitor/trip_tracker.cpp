#include "fleet_monitor/trip_tracker.hpp"

#include <algorithm>

#include "metrics/trip_recorder.hpp"

namespace eco::fleet_monitor {

std::string_view to_string(TripEnd end) {
  switch (end) {
    case TripEnd::left_network:
      return "left_network";
    case TripEnd::episode_end:
      return "episode_end";
    case TripEnd::silence:
      return "silence";
    case TripEnd::superseded:
      return "superseded";
  }
  return "left_network";
}

TripTracker::TripTracker(std::string episode_id, bool observed_from_start)
    : episode_id_(std::move(episode_id)), observed_from_start_(observed_from_start) {}

void TripTracker::mark_recorded(const std::vector<std::string>& vehicle_ids) {
  recorded_.insert(vehicle_ids.begin(), vehicle_ids.end());
}

TripTracker::TickResult TripTracker::observe(const Tick& tick, std::span<const VehicleStep> steps,
                                             std::span<const std::string> unmeasured) {
  TickResult result;
  const double dt = tick.step_s;
  if (first_tick_) {
    first_tick_ = false;
    settling_ticks_left_ = !observed_from_start_ ? kSettlingTicks : tick.time_s == 0.0 ? 0 : 1;
  }
  for (const VehicleStep& s : steps) {
    auto it = open_.find(s.vehicle_id);
    if (it == open_.end()) {
      if (recorded_.contains(s.vehicle_id)) {
        result.reappeared.push_back(s.vehicle_id);
        continue;
      }
      Open o;
      o.trip.episode_id = episode_id_;
      o.trip.vehicle_id = s.vehicle_id;
      o.trip.vehicle_type = s.vehicle_type;
      o.trip.kind = s.kind;
      o.trip.first_edge = s.approach;
      o.trip.depart_s = tick.time_s;
      // Its start is unknown: it may have been driving when the monitor first looked, or its
      // first state was rejected.
      o.trip.partial = settling_ticks_left_ > 0 || unmeasured_before_.contains(s.vehicle_id);
      it = open_.emplace(s.vehicle_id, std::move(o)).first;
    }
    Open& o = it->second;
    Trip& t = o.trip;
    t.distance_m += s.speed_m_s * dt;
    t.co2_g += s.co2_g_per_s * dt;
    t.sumo_co2_g += s.sumo_co2_g_per_s * dt;
    const bool stopped = s.speed_m_s < metrics::kStoppedSpeed_m_s;
    if (stopped) {
      t.stopped_s += dt;
      if (!o.stopped) ++t.stops;
    }
    o.stopped = stopped;
    o.last_tick = tick.tick;
    t.arrival_s = tick.time_s + dt;  // end of the last step seen so far
  }
  std::unordered_set<std::string> unmeasured_now;
  for (const std::string& id : unmeasured) {
    const auto it = open_.find(id);
    if (it == open_.end()) {
      if (!recorded_.contains(id)) unmeasured_now.insert(id);
      continue;
    }
    Open& o = it->second;
    if (o.last_tick == tick.tick) continue;  // an accepted state of it came as well
    o.last_tick = tick.tick;
    o.trip.partial = true;
    o.trip.arrival_s = tick.time_s + dt;
  }
  unmeasured_before_ = std::move(unmeasured_now);
  if (settling_ticks_left_ > 0) --settling_ticks_left_;

  // Whoever was not in this tick has left the network.
  for (auto it = open_.begin(); it != open_.end();) {
    if (it->second.last_tick != tick.tick) {
      result.finished.push_back(finish(it->second, TripEnd::left_network));
      recorded_.insert(it->first);
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  // A stable order for the database and the tests.
  std::sort(result.finished.begin(), result.finished.end(),
            [](const Trip& a, const Trip& b) { return a.vehicle_id < b.vehicle_id; });
  return result;
}

std::vector<Trip> TripTracker::close_all(TripEnd why) {
  std::vector<Trip> out;
  out.reserve(open_.size());
  for (auto& [id, o] : open_) {
    Trip t = finish(o, why);
    t.partial = true;
    out.push_back(std::move(t));
    recorded_.insert(id);
  }
  open_.clear();
  std::sort(out.begin(), out.end(),
            [](const Trip& a, const Trip& b) { return a.vehicle_id < b.vehicle_id; });
  return out;
}

Trip TripTracker::finish(Open& open, TripEnd why) const {
  Trip t = std::move(open.trip);
  t.end = why;
  return t;
}

}  // namespace eco::fleet_monitor
