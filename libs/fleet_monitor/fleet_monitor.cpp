#include "fleet_monitor/fleet_monitor.hpp"

#include <cmath>

#include "fleet_monitor/approach.hpp"
#include "fleet_monitor/sample_check.hpp"

namespace eco::fleet_monitor {
namespace {

constexpr std::size_t kStartedEventsKept = 256;

template <typename T>
void move_append(std::vector<T>& to, std::vector<T>& from) {
  for (auto& x : from) to.push_back(std::move(x));
}

bool ends_cleanly(EpisodeStatus s) {
  return s == EpisodeStatus::finished || s == EpisodeStatus::aborted;
}

}  // namespace

std::string_view to_string(EpisodeStatus status) {
  switch (status) {
    case EpisodeStatus::running:
      return "running";
    case EpisodeStatus::finished:
      return "finished";
    case EpisodeStatus::aborted:
      return "aborted";
    case EpisodeStatus::lost:
      return "lost";
  }
  return "running";
}

std::optional<EpisodeStatus> episode_status_from_string(std::string_view name) {
  for (auto s : {EpisodeStatus::running, EpisodeStatus::finished, EpisodeStatus::aborted,
                 EpisodeStatus::lost}) {
    if (to_string(s) == name) return s;
  }
  return std::nullopt;
}

void MonitorOutput::append(MonitorOutput&& other) {
  move_append(progress, other.progress);
  move_append(trips, other.trips);
  move_append(windows, other.windows);
  move_append(ended_unobserved, other.ended_unobserved);
  move_append(final_reports, other.final_reports);
}

FleetMonitor::FleetMonitor(MonitorTiming timing, RateModel& rates, EpisodeHistory& history,
                           RejectionLog& log)
    : timing_(timing), rates_(rates), history_(history), log_(log) {
  last_.totals = FleetTotals().totals();
}

void FleetMonitor::on_episode_event(const EpisodeNotice& event, WallTime now) {
  if (const auto why = check(event)) {
    log_.reject(*why, "episode '" + event.episode_id.substr(0, 64) + "'", now);
    return;
  }
  last_data_ = now;
  if (event.kind == EpisodeEventKind::started) {
    if (!started_.contains(event.episode_id)) {
      started_order_.push_back(event.episode_id);
      if (started_order_.size() > kStartedEventsKept) {
        started_.erase(started_order_.front());
        started_order_.pop_front();
      }
    }
    started_[event.episode_id] = event;
    if (ended_.contains(event.episode_id)) {
      log_.warn(
          "start of an episode id that has ended already",
          "episode '" + event.episode_id + "': episode ids must be unique; its samples are refused",
          now);
    }
    if (open_ && open_->record.episode_id == event.episode_id) {
      open_->record.scenario_id = event.scenario_id;
      open_->record.seed = event.seed;
    }
    return;
  }
  const EpisodeStatus status =
      event.kind == EpisodeEventKind::finished ? EpisodeStatus::finished : EpisodeStatus::aborted;
  finishing_[event.episode_id] = {status, event.tick, now + timing_.finish_grace};
}

void FleetMonitor::on_clock(const TickClock& clock, WallTime now) {
  if (const auto why = check(clock)) {
    log_.reject(*why, "tick " + std::to_string(clock.tick), now);
    return;
  }
  last_data_ = now;
  assembler_.add_clock(clock, now);
}

void FleetMonitor::on_vehicle_state(const VehicleSample& state, WallTime now) {
  if (const auto why = check(state)) {
    log_.reject(
        *why, "vehicle '" + state.vehicle_id.substr(0, 64) + "' tick " + std::to_string(state.tick),
        now);
    // The vehicle is still there, only its numbers are not to be trusted.
    if (!state.vehicle_id.empty() && state.tick <= kMaxTick) {
      last_data_ = now;
      assembler_.add_unmeasured(state.vehicle_id, state.tick, now);
    }
    return;
  }
  last_data_ = now;
  if (const auto why = assembler_.add_state(state, now)) {
    log_.reject(*why, "vehicle '" + state.vehicle_id + "' tick " + std::to_string(state.tick), now);
  }
}

MonitorOutput FleetMonitor::advance(WallTime now) {
  MonitorOutput out;
  // Complete ticks, oldest first. An episode that is ending has sent everything: no grace, but a
  // clock that says how many states its tick has still waits for a repair in flight.
  while (true) {
    const bool force = assembler_.has_clock() && assembler_.front_clock().vehicle_states == 0 &&
                       finishing_.contains(assembler_.front_clock().episode_id);
    auto ready = assembler_.next(now, timing_.tick_grace, timing_.repair_wait, force);
    if (!ready) break;
    process(*ready, now, out);
  }
  auto expired = assembler_.expire(now, timing_.state_expiry);
  reject_states(expired, "vehicle state of a tick whose clock never came", now);

  for (auto it = finishing_.begin(); it != finishing_.end();) {
    const std::string& id = it->first;
    const FinishRequest& r = it->second;
    if (open_ && open_->record.episode_id == id) {
      // The simulator leaves the event's tick at 0 when it does not fill it in: then only the
      // grace tells when its last clocks are in.
      const bool caught_up = r.tick > 0 && open_->has_tick && open_->record.last_tick >= r.tick;
      if (!caught_up && now < r.deadline) {
        ++it;
        continue;
      }
      const EpisodeStatus status = r.status;
      it = finishing_.erase(it);
      close_episode(status, TripEnd::episode_end, now, out);
      continue;
    }
    if (assembler_.has_clock_of(id)) {  // its clocks are still to be processed
      ++it;
      continue;
    }
    // Not being watched: an episode of the past (the event topic keeps them for late joiners),
    // or one closed earlier as lost. Its row, if any, learns how it ended.
    out.ended_unobserved.emplace_back(id, r.status);
    ended_.insert(id);
    it = finishing_.erase(it);
  }

  if (open_ && now - last_data_ > timing_.silence_timeout) {
    log_.warn("no data from the simulator for the silence timeout",
              "closing episode '" + open_->record.episode_id + "' as lost", now);
    close_episode(EpisodeStatus::lost, TripEnd::silence, now, out);
  }
  return out;
}

MonitorOutput FleetMonitor::flush(WallTime now) {
  MonitorOutput out;
  while (auto ready = assembler_.next(now, timing_.tick_grace, timing_.repair_wait, true)) {
    process(*ready, now, out);
  }
  if (const auto p = progress()) out.progress.push_back(*p);
  return out;
}

void FleetMonitor::process(TickAssembler::Ready& ready, WallTime now, MonitorOutput& out) {
  const TickClock& c = ready.clock;
  const std::string tick_text = "episode '" + c.episode_id + "' tick " + std::to_string(c.tick);
  if (ended_.contains(c.episode_id)) {
    log_.reject("clock of an episode that has ended", tick_text, now);
    reject_states(ready.states, "vehicle state of an episode that has ended", now);
    reject_states(ready.stale, "vehicle state arrived after its tick was closed", now);
    return;
  }
  if (!open_ || open_->record.episode_id != c.episode_id) {
    std::optional<EpisodeResume> prior = history_.find(c.episode_id);
    if (prior && ends_cleanly(prior->record.status)) {
      // A straggler of an episode that ended (in an earlier run of the monitor): it must not
      // close the open one.
      ended_.insert(c.episode_id);
      log_.reject("clock of an episode that has ended", tick_text, now);
      reject_states(ready.states, "vehicle state of an episode that has ended", now);
      reject_states(ready.stale, "vehicle state arrived after its tick was closed", now);
      return;
    }
    // A clock of another episode: the simulator moved on (or restarted) without ending this one.
    if (open_) close_episode(EpisodeStatus::lost, TripEnd::superseded, now, out);
    open_episode(c, std::move(prior), now, out);
  }
  Episode& e = *open_;
  if (e.has_tick && c.tick <= e.record.last_tick) {
    log_.reject("clock of a tick already closed (duplicate or out of order)", tick_text, now);
    reject_states(ready.states, "vehicle state arrived after its tick was closed", now);
    reject_states(ready.stale, "vehicle state arrived after its tick was closed", now);
    return;
  }
  if (e.has_tick && c.time_s <= e.record.last_time_s) {
    log_.reject("clock whose time does not advance", tick_text, now);
    reject_states(ready.states, "vehicle state of a rejected tick", now);
    reject_states(ready.stale, "vehicle state arrived after its tick was closed", now);
    return;
  }
  for (auto& s : ready.stale) {
    const bool late = e.has_tick && s.tick <= e.record.last_tick;
    log_.reject(late ? "vehicle state arrived after its tick was closed"
                     : "vehicle state of a tick whose clock never came",
                "vehicle '" + s.vehicle_id + "' tick " + std::to_string(s.tick), now);
  }

  // States of the tick that agree with its clock.
  std::vector<VehicleSample> states;
  states.reserve(ready.states.size());
  const double tolerance = 1e-6 * std::max(1.0, std::abs(c.time_s));
  for (auto& s : ready.states) {
    if (std::abs(s.time_s - c.time_s) > tolerance) {
      log_.reject("vehicle state whose time_s disagrees with its tick's clock",
                  "vehicle '" + s.vehicle_id + "' tick " + std::to_string(s.tick), now);
      ready.unmeasured.push_back(s.vehicle_id);
      continue;
    }
    states.push_back(std::move(s));
  }

  rates_.rates(states, rate_scratch_, now);
  step_scratch_.clear();
  for (std::size_t i = 0; i < states.size(); ++i) {
    const VehicleSample& s = states[i];
    step_scratch_.push_back({s.vehicle_id, s.vehicle_type,
                             s.is_av ? VehicleKind::av : VehicleKind::human, approach_of(s.lane_id),
                             s.speed_m_s, rate_scratch_[i], s.sumo_co2_mg_per_s * 1e-3});
  }

  // The first tick of a late join or restart follows unseen ones; so does a skipped tick.
  const bool gap = e.has_tick ? c.tick != e.record.last_tick + 1 : !e.watched_from_start;
  const Tick tick{c.tick, c.time_s, c.step_s};
  auto closed_window = e.windows.observe(tick, step_scratch_, gap);
  e.totals.observe(tick, step_scratch_);
  auto result = e.trips.observe(tick, step_scratch_, ready.unmeasured);
  for (auto& trip : result.finished) {
    e.totals.count_finished(trip);
    e.windows.count_finished(trip);
    record_trip(std::move(trip), out);
  }
  for (const auto& id : result.reappeared) {
    log_.warn("state of a vehicle whose trip is recorded already",
              "vehicle '" + id + "' in " + tick_text + "; counted in the totals, no second trip",
              now);
  }
  if (!e.has_tick) {
    e.record.first_tick = c.tick;
    e.record.first_time_s = c.time_s;
  }
  e.has_tick = true;
  e.record.last_tick = c.tick;
  e.record.last_time_s = c.time_s;
  if (closed_window) {
    e.last_window = *closed_window;
    out.windows.push_back(std::move(*closed_window));
    out.progress.push_back({e.record, e.totals.totals()});
  }
}

void FleetMonitor::open_episode(const TickClock& clock, std::optional<EpisodeResume> prior,
                                WallTime now, MonitorOutput& out) {
  const auto started = started_.find(clock.episode_id);
  // Seen from its first tick: the one its start event names, or tick 0 without an event.
  const bool from_start =
      !prior && (started != started_.end() ? clock.tick <= started->second.tick : clock.tick == 0);
  Episode e(clock.episode_id, from_start, timing_.window_s);
  EpisodeRecord& r = e.record;
  if (prior) {
    r = prior->record;
    ++r.resumptions;
    e.trips.mark_recorded(prior->recorded_vehicles);
    e.totals.restore(prior->totals);
    e.trips_recorded = prior->recorded_vehicles.size();
    e.partial_trips = prior->partial_trips;
    log_.warn("resuming an episode recorded in part before",
              "episode '" + clock.episode_id + "' at tick " + std::to_string(clock.tick) +
                  ": the trips of vehicles already driving are partial",
              now);
  } else {
    r.episode_id = clock.episode_id;
    r.observed_from_start = from_start;
    r.first_tick = clock.tick;
    r.first_time_s = clock.time_s;
  }
  if (started != started_.end()) {
    r.scenario_id = started->second.scenario_id;
    r.seed = started->second.seed;
  }
  r.status = EpisodeStatus::running;
  r.last_tick = clock.tick;
  r.last_time_s = clock.time_s;
  open_.emplace(std::move(e));
  out.progress.push_back({open_->record, open_->totals.totals()});
}

void FleetMonitor::close_episode(EpisodeStatus status, TripEnd why, WallTime now,
                                 MonitorOutput& out) {
  Episode& e = *open_;
  for (auto& trip : e.trips.close_all(why)) record_trip(std::move(trip), out);
  if (auto w = e.windows.close()) {
    e.last_window = *w;
    out.windows.push_back(std::move(*w));
  }
  e.record.status = status;
  out.progress.push_back({e.record, e.totals.totals()});
  last_ = snapshot_of(e);
  last_.episode_open = false;
  out.final_reports.push_back(last_);
  // States still waiting for a tick of this episode belong to it, not to the next one.
  if (e.has_tick) {
    auto leftover = assembler_.drop_through(e.record.last_tick);
    reject_states(leftover, "vehicle state arrived after its episode ended", now);
  }
  finishing_.erase(e.record.episode_id);
  if (ends_cleanly(status)) ended_.insert(e.record.episode_id);
  open_.reset();
}

void FleetMonitor::record_trip(Trip trip, MonitorOutput& out) {
  Episode& e = *open_;
  ++e.trips_recorded;
  if (trip.partial) ++e.partial_trips;
  out.trips.push_back(std::move(trip));
}

void FleetMonitor::reject_states(std::vector<VehicleSample>& states, const std::string& reason,
                                 WallTime now) {
  for (const auto& s : states) {
    log_.reject(reason, "vehicle '" + s.vehicle_id + "' tick " + std::to_string(s.tick), now);
  }
  states.clear();
}

MonitorSnapshot FleetMonitor::snapshot_of(const Episode& e) const {
  MonitorSnapshot s;
  s.episode_id = e.record.episode_id;
  s.scenario_id = e.record.scenario_id;
  s.episode_open = true;
  s.tick = e.record.last_tick;
  s.time_s = e.record.last_time_s;
  s.totals = e.totals.totals();
  s.last_window = e.last_window;
  s.trips_recorded = e.trips_recorded;
  s.partial_trips = e.partial_trips;
  s.samples_rejected = log_.total();
  return s;
}

MonitorSnapshot FleetMonitor::snapshot() const {
  if (open_) return snapshot_of(*open_);
  MonitorSnapshot s = last_;
  s.samples_rejected = log_.total();
  return s;
}

std::optional<EpisodeProgress> FleetMonitor::progress() const {
  if (!open_) return std::nullopt;
  return EpisodeProgress{open_->record, open_->totals.totals()};
}

}  // namespace eco::fleet_monitor
