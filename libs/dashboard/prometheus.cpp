#include "dashboard/prometheus.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace eco::dashboard {
namespace fm = fleet_monitor;
namespace {

std::string number(double x) {
  if (std::isnan(x)) return "NaN";
  if (std::isinf(x)) return x > 0 ? "+Inf" : "-Inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

class Exposition {
 public:
  // Each metric's HELP and TYPE once, then its samples.
  void family(const char* name, const char* type, const char* help) {
    out_ << "# HELP " << name << " " << help << "\n# TYPE " << name << " " << type << "\n";
  }
  void sample(const char* name, const std::string& labels, double value) {
    out_ << name;
    if (!labels.empty()) out_ << "{" << labels << "}";
    out_ << " " << number(value) << "\n";
  }
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

std::string label(const char* key, const std::string& value) {
  return std::string(key) + "=\"" + escape_label(value) + "\"";
}

}  // namespace

std::string escape_label(const std::string& value) {
  std::string out;
  for (char c : value) {
    if (c == '\\') {
      out += "\\\\";
    } else if (c == '"') {
      out += "\\\"";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += c;
    }
  }
  return out;
}

std::string metrics_text(const fm::FramePtr& frame, const StreamStats& streams) {
  Exposition m;
  m.family("eco_dashboard_streams", "gauge", "Live dashboard streams open now");
  m.sample("eco_dashboard_streams", "", static_cast<double>(streams.open));
  m.family("eco_dashboard_streams_dropped_total", "counter",
           "Live streams dropped because their client fell behind");
  m.sample("eco_dashboard_streams_dropped_total", "", static_cast<double>(streams.dropped));
  m.family("eco_monitor_reports_total", "counter", "Reports the monitor made since it started");
  m.sample("eco_monitor_reports_total", "", frame ? static_cast<double>(frame->sequence) : 0.0);
  if (!frame) return m.text();

  m.family("eco_service_up", "gauge",
           "1 while a writer of the service's topic is matched (the monitor itself: always)");
  for (const auto& s : frame->services) m.sample("eco_service_up", label("service", s.name), s.up);
  m.family("eco_service_last_seen_seconds", "gauge",
           "Wall seconds since the service's last sample (absent before the first)");
  for (const auto& s : frame->services) {
    if (s.last_seen_s) {
      m.sample("eco_service_last_seen_seconds", label("service", s.name), *s.last_seen_s);
    }
  }
  const fm::MonitorSnapshot& snap = frame->snapshot;
  m.family("eco_monitor_samples_rejected_total", "counter",
           "Vehicle states and clocks refused since the monitor started");
  m.sample("eco_monitor_samples_rejected_total", "", static_cast<double>(snap.samples_rejected));
  if (snap.episode_id.empty()) return m.text();

  const fm::LockstepStatus& l = frame->lockstep;
  m.family("eco_episode_info", "gauge", "The episode reported on, with its scenario and policy");
  m.sample("eco_episode_info",
           label("episode_id", snap.episode_id) + "," + label("scenario_id", snap.scenario_id) +
               "," + label("policy", l.policy) + "," +
               label("policy_version", l.policy.empty() ? "" : std::to_string(l.policy_version)),
           1.0);
  m.family("eco_episode_open", "gauge", "1 while the episode runs, 0 once it ended");
  m.sample("eco_episode_open", "", snap.episode_open);
  m.family("eco_episode_simulated_seconds", "gauge", "Simulated time of the last tick");
  m.sample("eco_episode_simulated_seconds", "", snap.time_s);

  struct Gauge {
    const char* name;
    const char* help;
    double (*get)(const fm::ClassPoint&);
  };
  static const Gauge gauges[] = {
      {"eco_fleet_co2_grams", "Cumulative NeuralMOVES CO2 of the episode",
       [](const fm::ClassPoint& c) { return c.co2_g; }},
      {"eco_fleet_co2_rate_grams_per_second", "NeuralMOVES CO2 rate at the last tick",
       [](const fm::ClassPoint& c) { return c.co2_rate_g_per_s; }},
      {"eco_fleet_mean_speed_meters_per_second", "Mean speed of the vehicles in the network",
       [](const fm::ClassPoint& c) { return c.mean_speed_m_s; }},
      {"eco_fleet_vehicles_in_network", "Vehicles in the network at the last tick",
       [](const fm::ClassPoint& c) { return static_cast<double>(c.vehicles_in_network); }},
      {"eco_fleet_vehicles_finished", "Vehicles that left the network in the episode",
       [](const fm::ClassPoint& c) { return static_cast<double>(c.vehicles_finished); }},
  };
  for (const Gauge& g : gauges) {
    m.family(g.name, "gauge", g.help);
    for (const auto& [name, c] : frame->point.classes)
      m.sample(g.name, label("class", name), g.get(c));
  }
  m.family("eco_lockstep_commands_applied", "gauge", "AV-ticks with a valid command, episode");
  m.sample("eco_lockstep_commands_applied", "", static_cast<double>(l.counts.applied));
  m.family("eco_lockstep_commands_missed", "gauge",
           "AV-ticks that fell back (command late, missing or invalid), episode");
  m.sample("eco_lockstep_commands_missed", "", static_cast<double>(l.counts.missed));
  m.family("eco_lockstep_commands_stale_spat", "gauge",
           "Applied commands decided without the tick's SPaT, episode");
  m.sample("eco_lockstep_commands_stale_spat", "", static_cast<double>(l.counts.stale_spat));
  m.family("eco_lockstep_missed_per_tick", "gauge", "Fallbacks per tick between the last clocks");
  m.sample("eco_lockstep_missed_per_tick", "", l.missed_per_tick);
  return m.text();
}

}  // namespace eco::dashboard
