#include "fleet_monitor/monitor_node.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "dds/topics.hpp"
#include "fleet_monitor/dds_convert.hpp"

namespace eco::fleet_monitor {
namespace {

using std::chrono::milliseconds;

MonitorTiming timing_of(const MonitorConfig& c) {
  MonitorTiming t;
  t.window_s = c.window_s;
  t.silence_timeout = milliseconds(static_cast<long>(c.silence_timeout_s * 1000.0));
  return t;
}

// How long the last report and trips may take to reach their readers at shutdown.
constexpr milliseconds kShutdownFlush{300};
// How long one loop iteration waits for the next clock.
constexpr milliseconds kPollWait{20};

}  // namespace

MonitorNode::MonitorNode(NodeOptions options)
    : options_(std::move(options)),
      health_(options_.health_file),
      log_(&std::cerr),
      fleet_(emissions::FleetEmissions::from_config(options_.config.fleet_config)),
      rates_(fleet_, log_),
      store_(options_.config.db_path, {options_.config.synchronous, false}),
      run_id_(store_.begin_run({options_.config.monitor_id, options_.config.fleet_config.string(),
                                options_.config.window_s})),
      monitor_(timing_of(options_.config), rates_, store_, log_),
      participant_(options_.config.dds),
      episodes_(participant_, dds::topics::kEpisode),
      clocks_(participant_, dds::topics::kClock),
      states_(participant_, dds::topics::kVehicleState),
      reports_(participant_, dds::topics::kEmissionReport),
      trips_(participant_, dds::topics::kTrip),
      watch_(options_.config.monitor_id, {{"simulator", dds::topics::kClock},
                                          {"spat", dds::topics::kSpat},
                                          {"policy", dds::topics::kCommand}}),
      terminal_(::isatty(STDOUT_FILENO) != 0) {
  if (options_.board != nullptr) {
    spat_.emplace(participant_, dds::topics::kSpat);
    commands_.emplace(participant_, dds::topics::kCommand);
  }
  std::cerr << "eco-emission-monitor: monitor '" << options_.config.monitor_id << "' on DDS domain "
            << options_.config.dds.domain << ", database " << options_.config.db_path.string()
            << " (run " << run_id_ << "), fleet " << options_.config.fleet_config.string() << "\n";
}

MonitorNode::~MonitorNode() {
  try {
    shutdown();
  } catch (const std::exception& e) {
    std::cerr << "eco-emission-monitor: error during shutdown: " << e.what() << "\n";
  }
}

void MonitorNode::run(const std::function<bool()>& stop) {
  WallTime next_report = WallClock::now();
  const auto period = milliseconds(static_cast<long>(options_.config.report_period_s * 1000.0));
  while (!stop()) {
    clocks_.wait(kPollWait);
    WallTime now = WallClock::now();
    poll(now);
    if (now >= next_report) {
      const bool lagging = now - next_report > period;
      next_report = lagging ? now + period : next_report + period;
      if (const auto p = monitor_.progress()) {
        MonitorOutput save;
        save.progress.push_back(*p);
        persist(std::move(save), now);
      }
      const MonitorSnapshot snapshot = monitor_.snapshot();
      publish_report(snapshot, false);
      record_point(snapshot, now);
      if (!options_.quiet) print_summary(snapshot);
    }
    // Healthy: the loop runs and the database takes what it is given. beat() writes at most
    // once a second.
    if (database_ok_) {
      try {
        health_.beat("ok");
      } catch (const std::exception& e) {
        log_.warn("cannot write the health file", e.what(), now);
      }
    }
  }
  shutdown();
}

void MonitorNode::poll(WallTime now) {
  for (const auto& e : episodes_.take()) {
    if (const auto notice = from_dds(e)) {
      monitor_.on_episode_event(*notice, now);
    } else {
      log_.reject("episode event of an unknown kind", "episode '" + e.episode_id() + "'", now);
    }
  }
  // Clocks before states: a clock taken now has its tick's states, written before it, in the
  // state reader by the time that is read.
  auto clocks = clocks_.take();
  auto states = states_.take();
  watch_.heard("simulator", clocks.size(), now);
  for (const auto& c : clocks) watch_.on_clock(lockstep_of(c));
  watch_peers(now);
  if (!matched_) matched_ = clocks_.matched() > 0 && states_.matched() > 0;
  if (matched_) {
    for (const auto& c : clocks) monitor_.on_clock(from_dds(c), now);
    for (const auto& s : states) monitor_.on_vehicle_state(from_dds(s), now);
  }
  persist(monitor_.advance(now), now);
}

void MonitorNode::persist(MonitorOutput output, WallTime now) {
  if (!output.empty()) unsaved_.push_back(std::move(output));
  while (!unsaved_.empty()) {
    MonitorOutput& next = unsaved_.front();
    WriteResult result;
    try {
      result = store_.write(next, run_id_);
    } catch (const StoreError& e) {
      // Kept for the next try; the health file goes stale meanwhile, so the launcher sees it.
      database_ok_ = false;
      log_.warn("cannot write the database; will retry", e.what(), now);
      return;
    }
    database_ok_ = true;
    for (const auto& p : next.progress) {
      if (!p.record.scenario_id.empty()) scenario_of_[p.record.episode_id] = p.record.scenario_id;
    }
    for (const auto& dup : result.duplicate_trips) {
      log_.warn("trip recorded already; the stored one is kept",
                "episode '" + dup.episode_id + "' vehicle '" + dup.vehicle_id + "'", now);
    }
    // Only whole trips go out: TripRecord has no partial flag, and its readers count them as
    // the metrics do. Partial ones are in the database, marked.
    for (const Trip& t : next.trips) {
      if (t.partial) continue;
      bool duplicate = false;
      for (const auto& dup : result.duplicate_trips) {
        duplicate = duplicate || (dup.vehicle_id == t.vehicle_id && dup.episode_id == t.episode_id);
      }
      if (duplicate) continue;
      const auto scenario = scenario_of_.find(t.episode_id);
      trips_.write(to_trip_record(t, scenario == scenario_of_.end() ? "" : scenario->second));
    }
    for (const auto& report : next.final_reports) {
      publish_report(report, true);
      record_point(report, now);
    }
    unsaved_.pop_front();
  }
}

void MonitorNode::publish_report(const MonitorSnapshot& snapshot, bool final_report) {
  const bool matched = clocks_.matched() > 0 && states_.matched() > 0;
  reports_.write(to_report(snapshot, options_.config.monitor_id, final_report, matched));
}

void MonitorNode::watch_peers(WallTime now) {
  if (!spat_ || !commands_) return;
  watch_.heard("spat", spat_->take().size(), now);
  std::size_t commands = 0;
  const auto batches = commands_->take();
  const eco_msgs::control::ActuationCommand* newest = nullptr;
  for (const auto& batch : batches) {
    commands += batch.commands().size();
    if (!batch.commands().empty()) newest = &batch.commands().back();
  }
  watch_.heard("policy", commands, now);
  if (newest != nullptr) watch_.on_command(newest->policy(), newest->policy_version());
}

void MonitorNode::record_point(const MonitorSnapshot& snapshot, WallTime now) {
  SeriesPoint point;
  if (!snapshot.episode_id.empty()) {
    try {
      point =
          series_point(snapshot, store_.whole_trips(snapshot.episode_id), watch_.lockstep().counts);
      store_.append(point);
    } catch (const StoreError& e) {
      // The chart of a past run misses a point; the live one still gets it.
      log_.warn("cannot save the series point", e.what(), now);
    }
  }
  if (options_.board == nullptr) return;
  watch_.matched("simulator", clocks_.matched());
  watch_.matched("spat", spat_->matched());
  watch_.matched("policy", commands_->matched());
  LiveFrame frame;
  frame.snapshot = snapshot;
  frame.point = std::move(point);
  frame.services = watch_.services(now);
  frame.lockstep = watch_.lockstep();
  options_.board->publish(std::move(frame));
}

void MonitorNode::print_summary(const MonitorSnapshot& s) {
  const auto get = [&](const GroupKey& k) {
    const auto it = s.totals.find(k);
    return it == s.totals.end() ? GroupTotals{} : it->second;
  };
  const GroupTotals all = get(fleet_group());
  const GroupTotals av = get(class_group(VehicleKind::av));
  const GroupTotals human = get(class_group(VehicleKind::human));
  char line[512];
  if (s.episode_id.empty()) {
    std::snprintf(line, sizeof line, "waiting for an episode | rejected %llu",
                  static_cast<unsigned long long>(s.samples_rejected));
  } else {
    std::snprintf(
        line, sizeof line,
        "%s%s t=%.1f s | veh %llu (AV %llu, human %llu) | CO2 %.2f g/s (AV %.2f, human %.2f) | "
        "cum %.1f g (AV %.1f, human %.1f) | trips %llu (partial %llu) | rejected %llu",
        s.episode_id.c_str(), s.episode_open ? "" : " (ended)", s.time_s,
        static_cast<unsigned long long>(all.vehicles_in_network),
        static_cast<unsigned long long>(av.vehicles_in_network),
        static_cast<unsigned long long>(human.vehicles_in_network), all.co2_rate_g_per_s,
        av.co2_rate_g_per_s, human.co2_rate_g_per_s, all.co2_g, av.co2_g, human.co2_g,
        static_cast<unsigned long long>(s.trips_recorded),
        static_cast<unsigned long long>(s.partial_trips),
        static_cast<unsigned long long>(s.samples_rejected));
  }
  // Redrawn in place on a terminal; one line per report in a log.
  if (terminal_) {
    std::cout << "\r\033[K" << line << std::flush;
  } else {
    std::cout << line << "\n" << std::flush;
  }
}

void MonitorNode::shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  const WallTime now = WallClock::now();
  // Whatever arrived is processed and saved; open trips stay open for a restart to resume.
  poll(now);
  persist(monitor_.flush(now), now);
  if (!unsaved_.empty()) {
    std::cerr << "eco-emission-monitor: error: " << unsaved_.size()
              << " batches could not be written to the database\n";
  }
  const MonitorSnapshot last = monitor_.snapshot();
  publish_report(last, true);
  record_point(last, now);
  if (!options_.quiet) print_summary(last);
  // write() sent the samples already (synchronous publication); this only gives a lost
  // packet a chance to be repaired. Acknowledgements ride on heartbeats, which come every few
  // seconds by default, so the wait is short and its timeout no error.
  const auto left = [until = WallClock::now() + kShutdownFlush] {
    return std::max(milliseconds(0),
                    std::chrono::duration_cast<milliseconds>(until - WallClock::now()));
  };
  reports_.flush(left());
  trips_.flush(left());
  try {
    store_.end_run(run_id_);
  } catch (const StoreError& e) {
    std::cerr << "eco-emission-monitor: error: " << e.what() << "\n";
  }
  if (terminal_ && !options_.quiet) std::cout << "\n";
}

}  // namespace eco::fleet_monitor
