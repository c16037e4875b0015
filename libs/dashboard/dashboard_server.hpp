#pragma once
// The emission monitor's web dashboard over HTTP, on threads of its own: the page, JSON
// endpoints, a server-sent event stream of the live frames and Prometheus' /metrics. It reads
// the monitor only through the LiveBoard (latest frame, bounded streams) and the database
// through a read-only connection of its own (WAL: the monitor's commits never wait on it), so
// no client can hold up the DDS loop.
//
//   GET /                                   the page
//   GET /vendor/..., /dashboard.js, ...     its files
//   GET /api/live                           the latest frame (frame_json)
//   GET /api/events                         text/event-stream: one `frame` event per report
//   GET /api/episodes[?limit=N]             past and current episodes, newest first
//   GET /api/episodes/ID                    one episode: row, totals, approaches, baseline
//   GET /api/episodes/ID/series[?after_tick=N]  its time series
//   GET /metrics                            Prometheus text format
// Errors are JSON {"error": "..."}: 400 for a bad parameter or id, 404 for an unknown path or
// episode, 405 for another method, 503 when all streams are taken or the database is
// unreadable.
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "dashboard/idm_baseline.hpp"
#include "fleet_monitor/live_board.hpp"
#include "fleet_monitor/monitor_config.hpp"

namespace httplib {
class Server;
}

namespace eco::dashboard {

class DashboardError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DashboardServer {
 public:
  // Binds at once (throws DashboardError when it cannot: the port is taken, the address is not
  // this host's) and serves until destroyed.
  DashboardServer(const fleet_monitor::DashboardConfig& config, fleet_monitor::LiveBoard& board,
                  std::filesystem::path database, IdmBaselines baselines);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  int port() const { return port_; }
  std::string url() const;  // http://127.0.0.1:PORT/

 private:
  class Routes;
  fleet_monitor::DashboardConfig config_;
  std::unique_ptr<Routes> routes_;
  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  std::thread thread_;
};

}  // namespace eco::dashboard
