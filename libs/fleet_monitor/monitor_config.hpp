#pragma once
// configs/services/emission_monitor.yaml: validated like every config of the project (file,
// line, key and allowed range in each error; unknown keys refused).
#include <filesystem>
#include <string>

#include "dds/participant.hpp"
#include "fleet_monitor/emission_store.hpp"

namespace eco::fleet_monitor {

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
};

// Errors are eco::config::ConfigError.
MonitorConfig load_monitor_config(const std::filesystem::path& file);
// The same from text; `name` stands in for the file, in errors and for relative paths.
MonitorConfig parse_monitor_config(const std::string& text, const std::string& name);

}  // namespace eco::fleet_monitor
