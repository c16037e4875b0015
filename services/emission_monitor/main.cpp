// eco-emission-monitor: the fleet emission view of the DDS deployment. Reads vehicle states,
// the simulator's clock and episode events; charges every vehicle its NeuralMOVES CO2 each tick;
// records trips and window totals in SQLite; publishes eco/fleet/emission_report (every report
// period and at episode end) and eco/fleet/trip.
//
//   eco-emission-monitor --config configs/services/emission_monitor.yaml [--db PATH]
//       [--profiles configs/dds/loopback.xml] [--domain N] [--health-file PATH] [--quiet]
//       [--http-port N] [--idm-baseline RESULTS.csv]
//
// With `http.enabled` in the config it serves the live dashboard (libs/dashboard) and prints its
// address on stderr.
//
// Exit status: 0 after SIGINT/SIGTERM, 2 for a bad argument, configuration or model file, 1 for
// any other failure (DDS, database).
#include <CLI/CLI.hpp>
#include <iostream>

#include "config/yaml_section.hpp"
#include "dashboard/dashboard_server.hpp"
#include "emissions/emission_error.hpp"
#include "fleet_monitor/monitor_config.hpp"
#include "fleet_monitor/monitor_node.hpp"
#include "service/runtime.hpp"

namespace {

namespace fm = eco::fleet_monitor;

constexpr int kBadInput = 2;
constexpr int kFailure = 1;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "eco-emission-monitor: fleet CO2 (NeuralMOVES and SUMO) per class, approach and window from "
      "the DDS vehicle states; trips and totals into SQLite, reports and trips over DDS"};
  std::string config_file;
  std::string db;
  std::string profiles;
  int domain = -1;
  std::string health_file;
  bool quiet = false;
  app.add_option("--config", config_file, "Service config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--db", db, "SQLite database (overrides the config's db_path)");
  app.add_option("--profiles", profiles, "Fast DDS XML profiles (overrides the config)")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain (overrides the config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--health-file", health_file, "Rewritten every second while healthy");
  app.add_flag("--quiet", quiet, "No live summary line on stdout");
  std::string idm_baseline;
  app.add_option("--idm-baseline", idm_baseline,
                 "eco-eval result CSV with idm rows (overrides http.idm_baseline)")
      ->check(CLI::ExistingFile);
  int http_port = -1;
  app.add_option("--http-port", http_port,
                 "Dashboard port (overrides http.port; 0: any free port); enables the dashboard")
      ->check(CLI::Range(0, 65535));
  CLI11_PARSE(app, argc, argv);

  fm::NodeOptions options;
  try {
    options.config = fm::load_monitor_config(config_file);
  } catch (const eco::config::ConfigError& e) {
    std::cerr << "eco-emission-monitor: " << e.what() << "\n";
    return kBadInput;
  }
  if (!db.empty()) options.config.db_path = db;
  if (!profiles.empty()) options.config.dds.profiles = profiles;
  if (domain >= 0) options.config.dds.domain = domain;
  options.health_file = health_file;
  options.quiet = quiet;
  fm::DashboardConfig& http = options.config.http;
  if (http_port >= 0) {
    http.enabled = true;
    http.port = http_port;
  }
  if (!idm_baseline.empty()) http.idm_baseline = idm_baseline;
  eco::dashboard::IdmBaselines baselines;
  try {
    if (http.enabled && !http.idm_baseline.empty()) {
      baselines = eco::dashboard::IdmBaselines::load(http.idm_baseline);
    }
  } catch (const eco::dashboard::BaselineError& e) {
    std::cerr << "eco-emission-monitor: " << e.what() << "\n";
    return kBadInput;
  }
  // Streams queue a few report periods; a browser further behind loses its stream.
  fm::LiveBoard board(http.max_streams, 8);
  if (http.enabled) options.board = &board;

  eco::service::install_stop_handlers();
  try {
    if (const auto dir = options.config.db_path.parent_path(); !dir.empty()) {
      std::filesystem::create_directories(dir);
    }
    const fm::DashboardConfig http_config = options.config.http;
    const std::filesystem::path db_path = options.config.db_path;
    fm::MonitorNode node(std::move(options));
    std::optional<eco::dashboard::DashboardServer> dashboard;
    if (http_config.enabled) {
      dashboard.emplace(http_config, board, db_path, std::move(baselines));
      std::cerr << "eco-emission-monitor: dashboard at " << dashboard->url() << std::endl;
    }
    node.run([] { return eco::service::stop_requested(); });
    board.close();
  } catch (const eco::config::ConfigError& e) {
    std::cerr << "eco-emission-monitor: " << e.what() << "\n";
    return kBadInput;
  } catch (const eco::dashboard::DashboardError& e) {
    std::cerr << "eco-emission-monitor: dashboard: " << e.what() << "\n";
    return kBadInput;
  } catch (const eco::emissions::EmissionModelError& e) {
    std::cerr << "eco-emission-monitor: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "eco-emission-monitor: error: " << e.what() << "\n";
    return kFailure;
  }
  return 0;
}
