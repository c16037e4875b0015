#include "fleet_monitor/monitor_config.hpp"

#include <arpa/inet.h>

#include "config/yaml_section.hpp"
#include "service/service_config.hpp"

namespace eco::fleet_monitor {
namespace {

DashboardConfig read_http(const config::Section& http) {
  DashboardConfig d;
  d.enabled = http.boolean_or("enabled", d.enabled);
  d.bind = http.text_or("bind", d.bind);
  unsigned char address[sizeof(in6_addr)];
  if (::inet_pton(AF_INET, d.bind.c_str(), address) != 1 &&
      ::inet_pton(AF_INET6, d.bind.c_str(), address) != 1) {
    throw http.error("bind",
                     "expected an IPv4 or IPv6 address such as 127.0.0.1, got '" + d.bind + "'");
  }
  d.port = static_cast<int>(http.integer_or("port", {0, 65535}, d.port));
  d.max_streams = static_cast<std::size_t>(
      http.integer_or("max_streams", {1, 64}, static_cast<long>(d.max_streams)));
  const std::string file = http.text_or("idm_baseline", "");
  if (http.has("idm_baseline")) {
    if (file.empty()) throw http.error("idm_baseline", "expected a file path");
    d.idm_baseline = service::config_relative(http, file).lexically_normal();
    if (!std::filesystem::is_regular_file(d.idm_baseline)) {
      throw http.error("idm_baseline", "file " + d.idm_baseline.string() + " does not exist");
    }
  }
  http.reject_unknown_keys();
  return d;
}

MonitorConfig read(const config::Section& root) {
  MonitorConfig c;
  c.monitor_id = root.text_or("monitor_id", c.monitor_id);
  if (c.monitor_id.empty() || c.monitor_id.size() > 64) {
    throw root.error("monitor_id", "expected 1 to 64 characters");
  }
  c.dds = service::read_dds_options(root, "eco-emission-monitor:" + c.monitor_id);
  const std::string fleet = root.text_or("fleet_config", "../emissions/fleet.yaml");
  if (fleet.empty()) throw root.error("fleet_config", "expected a file path");
  c.fleet_config = service::config_relative(root, fleet).lexically_normal();
  c.window_s = root.number_or("window_s", {1.0, 86400.0}, c.window_s);
  c.report_period_s = root.number_or("report_period_s", {0.1, 60.0}, c.report_period_s);
  c.silence_timeout_s = root.number_or("silence_timeout_s", {0.5, 3600.0}, c.silence_timeout_s);
  c.db_path = root.text_or("db_path", c.db_path.string());
  if (c.db_path.empty()) throw root.error("db_path", "expected a file path");
  c.synchronous = root.choice_or("sqlite_synchronous", {"normal", "full"}, "normal") == "full"
                      ? Synchronous::full
                      : Synchronous::normal;
  c.http = read_http(root.section_or_empty("http"));
  root.reject_unknown_keys();
  return c;
}

}  // namespace

MonitorConfig load_monitor_config(const std::filesystem::path& file) {
  return read(config::load_file(file));
}

MonitorConfig parse_monitor_config(const std::string& text, const std::string& name) {
  return read(config::load_text(text, name));
}

}  // namespace eco::fleet_monitor
