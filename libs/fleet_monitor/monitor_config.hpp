#pragma once
// configs/services/emission_monitor.yaml: validated like every config of the project (file,
// line, key and allowed range in each error; unknown keys refused).
#include <filesystem>
#include <string>

#include "dds/participant.hpp"
#include "fleet_monitor/emission_store.hpp"

namespace eco::fleet_monitor {

// `http:` the live dashboard the monitor serves (README, "Dashboard"). Off unless enabled, so
// that a monitor started without it opens no port.
struct DashboardConfig {
  bool enabled = false;
  std::string bind = "127.0.0.1";  // an IPv4 or IPv6 address literal
  int port = 8787;                 // 0: any free port (the address is printed)
  std::size_t max_streams = 8;     // live streams (browsers) served at once
  // An eco-eval result CSV whose `idm` rows are the reference line of their scenario; empty:
  // none. Relative to the config file.
  std::filesystem::path idm_baseline;
};

struct MonitorConfig {
  // `dds: {profiles, domain}` as in every service config; --profiles and --domain override it.
  dds::ParticipantOptions dds;
  std::string monitor_id = "emission-monitor";
  std::filesystem::path fleet_config;  // relative: to the config file's folder
  double window_s = 60.0;              // simulated
  double report_period_s = 1.0;        // wall
  double silence_timeout_s = 10.0;     // wall
  std::filesystem::path db_path = "out/emission_monitor.sqlite";  // relative: to the cwd
  Synchronous synchronous = Synchronous::normal;
  DashboardConfig http;
};

// Errors are eco::config::ConfigError.
MonitorConfig load_monitor_config(const std::filesystem::path& file);
// The same from text; `name` stands in for the file, in errors and for relative paths.
MonitorConfig parse_monitor_config(const std::string& text, const std::string& name);

}  // namespace eco::fleet_monitor
