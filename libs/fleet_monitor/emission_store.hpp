#pragma once
// The monitor's SQLite database: runs, episodes with their cumulative totals, trips and windows.
// Every batch of the monitor's output is one transaction, so a kill -9 at any moment leaves
// either all of a tick's records or none. Opening an existing file continues it: the schema is
// created if missing, checked against kSchemaVersion otherwise.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "fleet_monitor/episode_record.hpp"
#include "fleet_monitor/fleet_monitor.hpp"
#include "fleet_monitor/series.hpp"
#include "fleet_monitor/sqlite_db.hpp"

namespace eco::fleet_monitor {

// PRAGMA synchronous in WAL mode. normal: a commit survives the monitor being killed (the WAL is
// written before COMMIT returns) but the last commits may roll back on an OS crash or power
// loss; full: an fsync per commit makes them survive those too.
enum class Synchronous { normal, full };

struct StoreOptions {
  Synchronous synchronous = Synchronous::normal;
  bool read_only = false;  // for tools and tests reading a database a monitor is writing
};

struct RunInfo {
  std::string monitor_id;
  std::string fleet_config;
  double window_s = 60.0;
};

struct StoredWindow {
  std::string episode_id;
  std::uint64_t index = 0;
  GroupKey group;
  double start_s = 0.0;
  double end_s = 0.0;
  double observed_s = 0.0;
  bool partial = false;
  GroupTotals totals;
};

// An episode as the dashboard lists past runs: its row, when it was last written (UTC) and its
// fleet CO2 so far.
struct EpisodeListing {
  EpisodeRecord record;
  std::string updated_at;
  double co2_g = 0.0;
};

struct WriteResult {
  std::size_t trips_inserted = 0;
  std::vector<Trip> duplicate_trips;  // already in the database: kept as they were
};

class EmissionStore : public EpisodeHistory {
 public:
  static constexpr int kSchemaVersion = 2;

  EmissionStore(const std::filesystem::path& file, StoreOptions options = {});
  ~EmissionStore() override;

  std::int64_t begin_run(const RunInfo& run);
  void end_run(std::int64_t run_id);

  // One transaction: episode rows and totals, then trips, windows and the ends of unobserved
  // episodes. Throws StoreError (and writes nothing) on failure.
  WriteResult write(const MonitorOutput& output, std::int64_t run_id);

  // EpisodeHistory: what the database holds of an episode; nothing when it has no row. Errors
  // are reported on stderr and answered with nothing: the monitor then records the episode as
  // if new, and the unique keys still keep rows from being duplicated.
  std::optional<EpisodeResume> find(const std::string& episode_id) override;

  // One series point (its own transaction); a point of an episode without a row is refused by
  // the foreign key (StoreError). A point of a tick stored already replaces it.
  void append(const SeriesPoint& point);
  // Its points in tick order; with `after_tick`, only the later ones.
  std::vector<SeriesPoint> series(const std::string& episode_id,
                                  std::optional<std::uint64_t> after_tick = std::nullopt);
  // Newest first (by the last write).
  std::vector<EpisodeListing> episodes(std::size_t limit);
  WholeTripTally whole_trips(const std::string& episode_id);

  // Reading back, for tests and tools.
  std::optional<EpisodeRecord> episode(const std::string& episode_id);
  std::vector<Trip> trips(const std::string& episode_id);
  std::vector<StoredWindow> windows(const std::string& episode_id);
  TotalsSnapshot totals(const std::string& episode_id);
  int schema_version();
  std::string pragma(const std::string& name);  // e.g. "journal_mode", "synchronous"

 private:
  void create_or_check_schema();
  void prepare_statements();
  void upsert(const EpisodeProgress& progress, std::int64_t run_id);
  bool insert(const Trip& trip, std::int64_t run_id);
  void insert(const ClosedWindow& window, std::int64_t run_id);

  Database db_;
  std::optional<Statement> upsert_episode_;
  std::optional<Statement> upsert_totals_;
  std::optional<Statement> insert_trip_;
  std::optional<Statement> insert_window_;
  std::optional<Statement> insert_series_;
  std::optional<Statement> end_episode_;
};

}  // namespace eco::fleet_monitor
