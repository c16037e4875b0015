#include "fleet_monitor/emission_store.hpp"

#include <unistd.h>

#include <iostream>

namespace eco::fleet_monitor {
namespace {

constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

// Version 1. Times are simulated seconds unless named *_at (UTC wall time, ISO 8601). CO2 in
// grams: NeuralMOVES in co2_*, SUMO's HBEFA3 in sumo_co2_*.
constexpr const char* kSchema = R"sql(
CREATE TABLE schema_version(
  version INTEGER PRIMARY KEY,
  applied_at TEXT NOT NULL);

-- One row per start of the monitor process.
CREATE TABLE runs(
  run_id INTEGER PRIMARY KEY AUTOINCREMENT,
  monitor_id TEXT NOT NULL,
  started_at TEXT NOT NULL,
  stopped_at TEXT,                  -- NULL: still running, or it died
  pid INTEGER NOT NULL,
  fleet_config TEXT NOT NULL,
  window_s REAL NOT NULL);

CREATE TABLE episodes(
  episode_id TEXT PRIMARY KEY,
  scenario_id TEXT NOT NULL DEFAULT '',
  seed INTEGER,
  status TEXT NOT NULL CHECK(status IN ('running', 'finished', 'aborted', 'lost')),
  observed_from_start INTEGER NOT NULL CHECK(observed_from_start IN (0, 1)),
  resumptions INTEGER NOT NULL DEFAULT 0,   -- picked up again mid-way (restart, silence)
  first_tick INTEGER NOT NULL,
  last_tick INTEGER NOT NULL,
  first_time_s REAL NOT NULL,
  last_time_s REAL NOT NULL,
  first_run_id INTEGER NOT NULL REFERENCES runs(run_id),
  last_run_id INTEGER NOT NULL REFERENCES runs(run_id),
  updated_at TEXT NOT NULL);

-- Cumulative totals of an episode per group, as of episodes.last_tick: saved every report period,
-- every window and at the end. scope/name: fleet/all, class/av, class/human, approach/<edge>.
CREATE TABLE episode_totals(
  episode_id TEXT NOT NULL REFERENCES episodes(episode_id),
  scope TEXT NOT NULL CHECK(scope IN ('fleet', 'class', 'approach')),
  name TEXT NOT NULL,
  co2_g REAL NOT NULL,
  sumo_co2_g REAL NOT NULL,
  co2_rate_g_per_s REAL NOT NULL,         -- at the last tick
  sumo_co2_rate_g_per_s REAL NOT NULL,
  vehicles_in_network INTEGER NOT NULL,   -- at the last tick
  vehicles_finished INTEGER NOT NULL,     -- left the network
  mean_speed_m_s REAL NOT NULL,           -- at the last tick
  updated_at TEXT NOT NULL,
  PRIMARY KEY(episode_id, scope, name));

-- One trip per vehicle and episode. partial = 1: the monitor did not see all of it (joined or
-- restarted while it drove, or the episode ended or fell silent first); end_reason says which end.
CREATE TABLE trips(
  episode_id TEXT NOT NULL REFERENCES episodes(episode_id),
  vehicle_id TEXT NOT NULL,
  vehicle_type TEXT NOT NULL,
  is_av INTEGER NOT NULL CHECK(is_av IN (0, 1)),
  first_edge TEXT NOT NULL,
  depart_s REAL NOT NULL,
  arrival_s REAL NOT NULL,
  distance_m REAL NOT NULL,
  co2_g REAL NOT NULL,
  sumo_co2_g REAL NOT NULL,
  stopped_s REAL NOT NULL,
  stops INTEGER NOT NULL,
  partial INTEGER NOT NULL CHECK(partial IN (0, 1)),
  end_reason TEXT NOT NULL
    CHECK(end_reason IN ('left_network', 'episode_end', 'silence', 'superseded')),
  run_id INTEGER NOT NULL REFERENCES runs(run_id),
  recorded_at TEXT NOT NULL,
  PRIMARY KEY(episode_id, vehicle_id));

-- Totals per window of simulated time [start_s, end_s) and group; co2_* over the window, rates
-- their mean over observed_s, vehicles the distinct ones seen, trips_finished those that left.
CREATE TABLE windows(
  episode_id TEXT NOT NULL REFERENCES episodes(episode_id),
  window_index INTEGER NOT NULL,
  scope TEXT NOT NULL CHECK(scope IN ('fleet', 'class', 'approach')),
  name TEXT NOT NULL,
  start_s REAL NOT NULL,
  end_s REAL NOT NULL,
  observed_s REAL NOT NULL,
  partial INTEGER NOT NULL CHECK(partial IN (0, 1)),
  co2_g REAL NOT NULL,
  sumo_co2_g REAL NOT NULL,
  co2_rate_g_per_s REAL NOT NULL,
  sumo_co2_rate_g_per_s REAL NOT NULL,
  vehicles INTEGER NOT NULL,
  trips_finished INTEGER NOT NULL,
  mean_speed_m_s REAL NOT NULL,
  run_id INTEGER NOT NULL REFERENCES runs(run_id),
  PRIMARY KEY(episode_id, window_index, scope, name));
)sql";

// Version 2: the time series the dashboard draws, one row per report period and class
// (name: all, av, human) with the lockstep's command counts of the same tick.
constexpr const char* kSeriesSchema = R"sql(
CREATE TABLE series(
  episode_id TEXT NOT NULL REFERENCES episodes(episode_id),
  tick INTEGER NOT NULL,
  name TEXT NOT NULL CHECK(name IN ('all', 'av', 'human')),
  time_s REAL NOT NULL,
  co2_g REAL NOT NULL,                    -- cumulative over the episode
  co2_rate_g_per_s REAL NOT NULL,
  vehicles_in_network INTEGER NOT NULL,
  vehicles_finished INTEGER NOT NULL,
  mean_speed_m_s REAL NOT NULL,
  whole_trips INTEGER NOT NULL,           -- trips with partial = 0 so far, and their CO2
  whole_trip_co2_g REAL NOT NULL,
  commands_applied INTEGER NOT NULL,      -- cumulative, as the simulator's clock says
  commands_missed INTEGER NOT NULL,       -- AV-ticks that fell back
  commands_stale_spat INTEGER NOT NULL,
  PRIMARY KEY(episode_id, tick, name));
)sql";

std::string_view synchronous_pragma(Synchronous s) {
  return s == Synchronous::full ? "PRAGMA synchronous=FULL" : "PRAGMA synchronous=NORMAL";
}

void bind_totals(Statement& st, int first, const GroupTotals& g) {
  st.bind(first, g.co2_g)
      .bind(first + 1, g.sumo_co2_g)
      .bind(first + 2, g.co2_rate_g_per_s)
      .bind(first + 3, g.sumo_co2_rate_g_per_s)
      .bind(first + 4, static_cast<std::int64_t>(g.vehicles_in_network))
      .bind(first + 5, static_cast<std::int64_t>(g.vehicles_finished))
      .bind(first + 6, g.mean_speed_m_s);
}

// The episodes columns read_record expects, first in a SELECT.
constexpr const char* kEpisodeColumns =
    "episodes.episode_id, scenario_id, seed, status, observed_from_start, resumptions, "
    "first_tick, last_tick, first_time_s, last_time_s";

EpisodeRecord read_record(const Statement& st) {
  EpisodeRecord r;
  r.episode_id = st.column_text(0);
  r.scenario_id = st.column_text(1);
  if (!st.column_is_null(2)) r.seed = st.column_int(2);
  const std::string status = st.column_text(3);
  const auto parsed = episode_status_from_string(status);
  if (!parsed) throw StoreError("episode '" + r.episode_id + "' has an unknown status " + status);
  r.status = *parsed;
  r.observed_from_start = st.column_int(4) != 0;
  r.resumptions = static_cast<std::uint32_t>(st.column_int(5));
  r.first_tick = static_cast<std::uint64_t>(st.column_int(6));
  r.last_tick = static_cast<std::uint64_t>(st.column_int(7));
  r.first_time_s = st.column_double(8);
  r.last_time_s = st.column_double(9);
  return r;
}

GroupTotals read_totals(const Statement& st, int first) {
  GroupTotals g;
  g.co2_g = st.column_double(first);
  g.sumo_co2_g = st.column_double(first + 1);
  g.co2_rate_g_per_s = st.column_double(first + 2);
  g.sumo_co2_rate_g_per_s = st.column_double(first + 3);
  g.vehicles_in_network = static_cast<std::uint64_t>(st.column_int(first + 4));
  g.vehicles_finished = static_cast<std::uint64_t>(st.column_int(first + 5));
  g.mean_speed_m_s = st.column_double(first + 6);
  return g;
}

std::optional<TripEnd> trip_end_from_string(std::string_view name) {
  for (auto e :
       {TripEnd::left_network, TripEnd::episode_end, TripEnd::silence, TripEnd::superseded}) {
    if (to_string(e) == name) return e;
  }
  return std::nullopt;
}

}  // namespace

EmissionStore::EmissionStore(const std::filesystem::path& file, StoreOptions options)
    : db_(file, options.read_only) {
  // A second process (sqlite3 shell, a test) may hold a lock for a moment; wait rather than fail.
  sqlite3_busy_timeout(db_.handle(), 5000);
  if (options.read_only) {
    const int version = schema_version();
    if (version != kSchemaVersion) {
      throw StoreError(file.string() + ": schema version " + std::to_string(version) +
                       ", this monitor reads version " + std::to_string(kSchemaVersion));
    }
    return;
  }
  // WAL: readers (dashboards, the sqlite3 shell) never block the monitor's commits, and a
  // commit is one append to the log.
  db_.execute("PRAGMA journal_mode=WAL");
  if (pragma("journal_mode") != "wal") {
    throw StoreError(file.string() + ": cannot switch to WAL journal mode");
  }
  db_.execute(std::string(synchronous_pragma(options.synchronous)));
  db_.execute("PRAGMA foreign_keys=ON");
  create_or_check_schema();
  prepare_statements();
}

EmissionStore::~EmissionStore() = default;

std::string EmissionStore::pragma(const std::string& name) {
  Statement st = db_.prepare("PRAGMA " + name);
  return st.step() ? st.column_text(0) : std::string();
}

int EmissionStore::schema_version() {
  Statement exists = db_.prepare(
      "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'schema_version'");
  exists.step();
  if (exists.column_int(0) == 0) return 0;
  Statement st = db_.prepare("SELECT max(version) FROM schema_version");
  return st.step() && !st.column_is_null(0) ? static_cast<int>(st.column_int(0)) : 0;
}

void EmissionStore::create_or_check_schema() {
  Transaction tx(db_);
  const int version = schema_version();
  if (version == kSchemaVersion) return;  // the transaction rolls back: nothing was written
  if (version > kSchemaVersion) {
    throw StoreError(db_.file().string() + ": schema version " + std::to_string(version) +
                     " was written by a newer monitor (this one knows version " +
                     std::to_string(kSchemaVersion) + ")");
  }
  Statement tables = db_.prepare(
      "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'");
  tables.step();
  if (version == 0 && tables.column_int(0) > 0) {
    throw StoreError(db_.file().string() +
                     " holds tables but no schema_version: not an emission monitor database");
  }
  // Version 0 → 1 is the creation; each later version is one step from the one before.
  if (version < 1) db_.execute(kSchema);
  if (version < 2) db_.execute(kSeriesSchema);
  db_.execute("INSERT INTO schema_version(version, applied_at) VALUES(" +
              std::to_string(kSchemaVersion) + ", " + kNow + ")");
  tx.commit();
}

void EmissionStore::prepare_statements() {
  upsert_episode_.emplace(db_.prepare(std::string(R"sql(
INSERT INTO episodes(episode_id, scenario_id, seed, status, observed_from_start, resumptions,
                     first_tick, last_tick, first_time_s, last_time_s, first_run_id, last_run_id,
                     updated_at)
VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?11, )sql") +
                                      kNow + R"sql()
ON CONFLICT(episode_id) DO UPDATE SET
  scenario_id = CASE WHEN excluded.scenario_id <> '' THEN excluded.scenario_id ELSE scenario_id END,
  seed = coalesce(excluded.seed, seed),
  status = excluded.status,
  resumptions = max(resumptions, excluded.resumptions),
  last_tick = max(last_tick, excluded.last_tick),
  last_time_s = max(last_time_s, excluded.last_time_s),
  last_run_id = excluded.last_run_id,
  updated_at = excluded.updated_at)sql"));
  upsert_totals_.emplace(db_.prepare(std::string(R"sql(
INSERT INTO episode_totals(episode_id, scope, name, co2_g, sumo_co2_g, co2_rate_g_per_s,
                           sumo_co2_rate_g_per_s, vehicles_in_network, vehicles_finished,
                           mean_speed_m_s, updated_at)
VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, )sql") +
                                     kNow + R"sql()
ON CONFLICT(episode_id, scope, name) DO UPDATE SET
  co2_g = excluded.co2_g, sumo_co2_g = excluded.sumo_co2_g,
  co2_rate_g_per_s = excluded.co2_rate_g_per_s,
  sumo_co2_rate_g_per_s = excluded.sumo_co2_rate_g_per_s,
  vehicles_in_network = excluded.vehicles_in_network,
  vehicles_finished = excluded.vehicles_finished,
  mean_speed_m_s = excluded.mean_speed_m_s, updated_at = excluded.updated_at)sql"));
  // A trip already recorded (by the run before a restart) is kept as it was.
  insert_trip_.emplace(db_.prepare(std::string(R"sql(
INSERT INTO trips(episode_id, vehicle_id, vehicle_type, is_av, first_edge, depart_s, arrival_s,
                  distance_m, co2_g, sumo_co2_g, stopped_s, stops, partial, end_reason, run_id,
                  recorded_at)
VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, )sql") +
                                   kNow + R"sql()
ON CONFLICT(episode_id, vehicle_id) DO NOTHING)sql"));
  insert_window_.emplace(db_.prepare(R"sql(
INSERT INTO windows(episode_id, window_index, scope, name, start_s, end_s, observed_s, partial,
                    co2_g, sumo_co2_g, co2_rate_g_per_s, sumo_co2_rate_g_per_s, vehicles,
                    trips_finished, mean_speed_m_s, run_id)
VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16)
ON CONFLICT(episode_id, window_index, scope, name) DO NOTHING)sql"));
  insert_series_.emplace(db_.prepare(R"sql(
INSERT OR REPLACE INTO series(episode_id, tick, name, time_s, co2_g, co2_rate_g_per_s,
                              vehicles_in_network, vehicles_finished, mean_speed_m_s, whole_trips,
                              whole_trip_co2_g, commands_applied, commands_missed,
                              commands_stale_spat)
VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14))sql"));
  end_episode_.emplace(db_.prepare(std::string(R"sql(
UPDATE episodes SET status = ?2, updated_at = )sql") +
                                   kNow + R"sql(
WHERE episode_id = ?1 AND status IN ('running', 'lost'))sql"));
}

std::int64_t EmissionStore::begin_run(const RunInfo& run) {
  Statement st = db_.prepare(
      std::string("INSERT INTO runs(monitor_id, started_at, pid, fleet_config, window_s) "
                  "VALUES(?1, ") +
      kNow + ", ?2, ?3, ?4)");
  st.bind(1, run.monitor_id)
      .bind(2, static_cast<std::int64_t>(::getpid()))
      .bind(3, run.fleet_config)
      .bind(4, run.window_s);
  st.run();
  return sqlite3_last_insert_rowid(db_.handle());
}

void EmissionStore::end_run(std::int64_t run_id) {
  Statement st =
      db_.prepare(std::string("UPDATE runs SET stopped_at = ") + kNow + " WHERE run_id = ?1");
  st.bind(1, run_id);
  st.run();
}

void EmissionStore::upsert(const EpisodeProgress& p, std::int64_t run_id) {
  const EpisodeRecord& r = p.record;
  Statement& e = *upsert_episode_;
  e.bind(1, r.episode_id)
      .bind(2, r.scenario_id)
      .bind(3, r.seed ? std::optional<std::int64_t>(*r.seed) : std::nullopt)
      .bind(4, to_string(r.status))
      .bind(5, r.observed_from_start)
      .bind(6, static_cast<std::int64_t>(r.resumptions))
      .bind(7, static_cast<std::int64_t>(r.first_tick))
      .bind(8, static_cast<std::int64_t>(r.last_tick))
      .bind(9, r.first_time_s)
      .bind(10, r.last_time_s)
      .bind(11, run_id);
  e.run();
  Statement& t = *upsert_totals_;
  for (const auto& [key, g] : p.totals) {
    t.bind(1, r.episode_id).bind(2, to_string(key.scope)).bind(3, key.name);
    bind_totals(t, 4, g);
    t.run();
  }
}

bool EmissionStore::insert(const Trip& trip, std::int64_t run_id) {
  Statement& st = *insert_trip_;
  st.bind(1, trip.episode_id)
      .bind(2, trip.vehicle_id)
      .bind(3, trip.vehicle_type)
      .bind(4, trip.kind == VehicleKind::av)
      .bind(5, trip.first_edge)
      .bind(6, trip.depart_s)
      .bind(7, trip.arrival_s)
      .bind(8, trip.distance_m)
      .bind(9, trip.co2_g)
      .bind(10, trip.sumo_co2_g)
      .bind(11, trip.stopped_s)
      .bind(12, static_cast<std::int64_t>(trip.stops))
      .bind(13, trip.partial)
      .bind(14, to_string(trip.end))
      .bind(15, run_id);
  st.run();
  return db_.changes() > 0;
}

void EmissionStore::insert(const ClosedWindow& w, std::int64_t run_id) {
  Statement& st = *insert_window_;
  for (const auto& [key, g] : w.groups) {
    st.bind(1, w.episode_id)
        .bind(2, static_cast<std::int64_t>(w.index))
        .bind(3, to_string(key.scope))
        .bind(4, key.name)
        .bind(5, w.start_s)
        .bind(6, w.end_s)
        .bind(7, w.observed_s)
        .bind(8, w.partial);
    bind_totals(st, 9, g);
    st.bind(16, run_id);
    st.run();
  }
}

WriteResult EmissionStore::write(const MonitorOutput& out, std::int64_t run_id) {
  WriteResult result;
  if (out.progress.empty() && out.trips.empty() && out.windows.empty() &&
      out.ended_unobserved.empty()) {
    return result;
  }
  Transaction tx(db_);
  // Rows the others refer to first.
  for (const auto& p : out.progress) upsert(p, run_id);
  for (const auto& trip : out.trips) {
    if (insert(trip, run_id)) {
      ++result.trips_inserted;
    } else {
      result.duplicate_trips.push_back(trip);
    }
  }
  for (const auto& w : out.windows) insert(w, run_id);
  for (const auto& [id, status] : out.ended_unobserved) {
    end_episode_->bind(1, id).bind(2, to_string(status));
    end_episode_->run();
  }
  tx.commit();
  return result;
}

std::optional<EpisodeRecord> EmissionStore::episode(const std::string& episode_id) {
  Statement st = db_.prepare(std::string("SELECT ") + kEpisodeColumns +
                             " FROM episodes WHERE episode_id = ?1");
  st.bind(1, episode_id);
  if (!st.step()) return std::nullopt;
  return read_record(st);
}

std::vector<EpisodeListing> EmissionStore::episodes(std::size_t limit) {
  Statement st = db_.prepare(std::string("SELECT ") + kEpisodeColumns +
                             ", episodes.updated_at, coalesce(t.co2_g, 0) FROM episodes "
                             "LEFT JOIN episode_totals t ON t.episode_id = episodes.episode_id "
                             "AND t.scope = 'fleet' AND t.name = 'all' "
                             "ORDER BY episodes.updated_at DESC, episodes.episode_id LIMIT ?1");
  st.bind(1, static_cast<std::int64_t>(limit));
  std::vector<EpisodeListing> out;
  while (st.step()) {
    out.push_back({read_record(st), st.column_text(10), st.column_double(11)});
  }
  return out;
}

WholeTripTally EmissionStore::whole_trips(const std::string& episode_id) {
  Statement st = db_.prepare(
      "SELECT is_av, count(*), sum(co2_g) FROM trips WHERE episode_id = ?1 AND partial = 0 "
      "GROUP BY is_av");
  st.bind(1, episode_id);
  WholeTripTally out;
  while (st.step()) {
    out[st.column_int(0) != 0 ? VehicleKind::av : VehicleKind::human] = {
        static_cast<std::uint64_t>(st.column_int(1)), st.column_double(2)};
  }
  return out;
}

void EmissionStore::append(const SeriesPoint& p) {
  if (p.episode_id.empty()) return;
  Transaction tx(db_);
  Statement& st = *insert_series_;
  for (const auto& [name, c] : p.classes) {
    st.bind(1, p.episode_id)
        .bind(2, static_cast<std::int64_t>(p.tick))
        .bind(3, name)
        .bind(4, p.time_s)
        .bind(5, c.co2_g)
        .bind(6, c.co2_rate_g_per_s)
        .bind(7, static_cast<std::int64_t>(c.vehicles_in_network))
        .bind(8, static_cast<std::int64_t>(c.vehicles_finished))
        .bind(9, c.mean_speed_m_s)
        .bind(10, static_cast<std::int64_t>(c.whole_trips))
        .bind(11, c.whole_trip_co2_g)
        .bind(12, static_cast<std::int64_t>(p.commands_applied))
        .bind(13, static_cast<std::int64_t>(p.commands_missed))
        .bind(14, static_cast<std::int64_t>(p.commands_stale_spat));
    st.run();
  }
  tx.commit();
}

std::vector<SeriesPoint> EmissionStore::series(const std::string& episode_id,
                                               std::optional<std::uint64_t> after_tick) {
  Statement st = db_.prepare(
      "SELECT tick, name, time_s, co2_g, co2_rate_g_per_s, vehicles_in_network, "
      "vehicles_finished, mean_speed_m_s, whole_trips, whole_trip_co2_g, commands_applied, "
      "commands_missed, commands_stale_spat FROM series WHERE episode_id = ?1 "
      "AND (?2 IS NULL OR tick > ?2) ORDER BY tick, name");
  st.bind(1, episode_id);
  if (after_tick) {
    st.bind(2, static_cast<std::int64_t>(*after_tick));
  } else {
    st.bind_null(2);
  }
  std::vector<SeriesPoint> out;
  while (st.step()) {
    const auto tick = static_cast<std::uint64_t>(st.column_int(0));
    if (out.empty() || out.back().tick != tick) {
      SeriesPoint p;
      p.episode_id = episode_id;
      p.tick = tick;
      p.time_s = st.column_double(2);
      p.commands_applied = static_cast<std::uint64_t>(st.column_int(10));
      p.commands_missed = static_cast<std::uint64_t>(st.column_int(11));
      p.commands_stale_spat = static_cast<std::uint64_t>(st.column_int(12));
      out.push_back(std::move(p));
    }
    ClassPoint& c = out.back().classes[st.column_text(1)];
    c.co2_g = st.column_double(3);
    c.co2_rate_g_per_s = st.column_double(4);
    c.vehicles_in_network = static_cast<std::uint64_t>(st.column_int(5));
    c.vehicles_finished = static_cast<std::uint64_t>(st.column_int(6));
    c.mean_speed_m_s = st.column_double(7);
    c.whole_trips = static_cast<std::uint64_t>(st.column_int(8));
    c.whole_trip_co2_g = st.column_double(9);
  }
  return out;
}

std::vector<Trip> EmissionStore::trips(const std::string& episode_id) {
  Statement st = db_.prepare(
      "SELECT vehicle_id, vehicle_type, is_av, first_edge, depart_s, arrival_s, distance_m, "
      "co2_g, sumo_co2_g, stopped_s, stops, partial, end_reason FROM trips "
      "WHERE episode_id = ?1 ORDER BY vehicle_id");
  st.bind(1, episode_id);
  std::vector<Trip> out;
  while (st.step()) {
    Trip t;
    t.episode_id = episode_id;
    t.vehicle_id = st.column_text(0);
    t.vehicle_type = st.column_text(1);
    t.kind = st.column_int(2) != 0 ? VehicleKind::av : VehicleKind::human;
    t.first_edge = st.column_text(3);
    t.depart_s = st.column_double(4);
    t.arrival_s = st.column_double(5);
    t.distance_m = st.column_double(6);
    t.co2_g = st.column_double(7);
    t.sumo_co2_g = st.column_double(8);
    t.stopped_s = st.column_double(9);
    t.stops = static_cast<std::uint32_t>(st.column_int(10));
    t.partial = st.column_int(11) != 0;
    t.end = trip_end_from_string(st.column_text(12)).value_or(TripEnd::left_network);
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<StoredWindow> EmissionStore::windows(const std::string& episode_id) {
  Statement st = db_.prepare(
      "SELECT window_index, scope, name, start_s, end_s, observed_s, partial, co2_g, sumo_co2_g, "
      "co2_rate_g_per_s, sumo_co2_rate_g_per_s, vehicles, trips_finished, mean_speed_m_s "
      "FROM windows WHERE episode_id = ?1 ORDER BY window_index, scope, name");
  st.bind(1, episode_id);
  std::vector<StoredWindow> out;
  while (st.step()) {
    StoredWindow w;
    w.episode_id = episode_id;
    w.index = static_cast<std::uint64_t>(st.column_int(0));
    w.group = {scope_from_string(st.column_text(1)).value_or(Scope::fleet), st.column_text(2)};
    w.start_s = st.column_double(3);
    w.end_s = st.column_double(4);
    w.observed_s = st.column_double(5);
    w.partial = st.column_int(6) != 0;
    w.totals = read_totals(st, 7);
    out.push_back(std::move(w));
  }
  return out;
}

TotalsSnapshot EmissionStore::totals(const std::string& episode_id) {
  Statement st = db_.prepare(
      "SELECT scope, name, co2_g, sumo_co2_g, co2_rate_g_per_s, sumo_co2_rate_g_per_s, "
      "vehicles_in_network, vehicles_finished, mean_speed_m_s FROM episode_totals "
      "WHERE episode_id = ?1");
  st.bind(1, episode_id);
  TotalsSnapshot out;
  while (st.step()) {
    const auto scope = scope_from_string(st.column_text(0));
    if (!scope) continue;
    out[{*scope, st.column_text(1)}] = read_totals(st, 2);
  }
  return out;
}

std::optional<EpisodeResume> EmissionStore::find(const std::string& episode_id) {
  try {
    auto record = episode(episode_id);
    if (!record) return std::nullopt;
    EpisodeResume resume;
    resume.record = *record;
    resume.totals = totals(episode_id);
    // Finished counts from the trips themselves: exact, whenever the totals were last saved.
    for (auto& [key, g] : resume.totals) g.vehicles_finished = 0;
    for (const Trip& t : trips(episode_id)) {
      resume.recorded_vehicles.push_back(t.vehicle_id);
      if (t.partial) ++resume.partial_trips;
      if (t.end != TripEnd::left_network) continue;
      ++resume.totals[fleet_group()].vehicles_finished;
      ++resume.totals[class_group(t.kind)].vehicles_finished;
      ++resume.totals[approach_group(t.first_edge)].vehicles_finished;
    }
    return resume;
  } catch (const StoreError& e) {
    std::cerr << "eco-emission-monitor: warning: cannot read episode '" << episode_id
              << "' from the database: " << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace eco::fleet_monitor
