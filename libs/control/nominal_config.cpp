#include "control/nominal_config.hpp"

#include <charconv>
#include <map>
#include <sstream>
#include <string_view>

namespace eco::control {
namespace {

// How the nominal controller drives in IDM mode: config keys that describe_nominal writes and
// observed_nominal strips, as an MTL policy neither observes nor depends on them.
constexpr std::string_view kIdmModeKey = "idm_mode";
constexpr std::string_view kMergeWatchKey = "merge_watch_m";

void line(std::string& out, std::string_view key, double value) {
  char text[40];
  // The shortest text that reads back as exactly this double: 0.6, not 0.59999999999999998.
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  out += std::string(key) + "=" + std::string(text, end) + "\n";
}

std::map<std::string, std::string> parse(const std::string& description) {
  std::map<std::string, std::string> values;
  std::istringstream in(description);
  for (std::string l; std::getline(in, l);) {
    const auto eq = l.find('=');
    if (eq != std::string::npos) values[l.substr(0, eq)] = l.substr(eq + 1);
  }
  return values;
}

}  // namespace

NominalParams read_nominal_params(const config::Section& nominal, double step_s) {
  NominalParams n;
  n.step_s = step_s;
  n.max_accel_m_s2 = nominal.number_or("max_accel_m_s2", {0.1, 10}, n.max_accel_m_s2);
  n.max_decel_m_s2 = nominal.number_or("max_decel_m_s2", {0.1, 15}, n.max_decel_m_s2);
  n.min_speed_m_s = nominal.number_or("min_speed_m_s", {0, 5}, n.min_speed_m_s);
  n.min_arrival_speed_m_s =
      nominal.number_or("min_arrival_speed_m_s", {0, 30}, n.min_arrival_speed_m_s);
  n.reachable_green =
      nominal.choice_or("target_green", {"next", "reachable"}, "next") == "reachable";
  n.commands_moving_idm = nominal.choice_or(kIdmModeKey, {"driver_model", "commanded_while_moving"},
                                            "driver_model") == "commanded_while_moving";
  n.merge_watch_m = nominal.number_or(kMergeWatchKey, {0, 1000}, n.merge_watch_m);
  const config::Section idm = nominal.section_or_empty("idm");
  n.idm.max_accel_m_s2 = idm.number_or("accel_m_s2", {0.1, 10}, n.idm.max_accel_m_s2);
  n.idm.comfort_decel_m_s2 = idm.number_or("decel_m_s2", {0.1, 15}, n.idm.comfort_decel_m_s2);
  n.idm.time_headway_s = idm.number_or("tau_s", {0.1, 5}, n.idm.time_headway_s);
  n.idm.min_gap_m = idm.number_or("min_gap_m", {0, 20}, n.idm.min_gap_m);
  n.idm.delta = idm.number_or("delta", {1, 10}, n.idm.delta);
  n.idm.substeps = static_cast<int>(idm.integer_or("substeps", {1, 100}, n.idm.substeps));
  idm.reject_unknown_keys();
  nominal.reject_unknown_keys();
  return n;
}

std::string describe_nominal(const NominalParams& n) {
  std::string out;
  line(out, "step_s", n.step_s);
  line(out, "max_accel_m_s2", n.max_accel_m_s2);
  line(out, "max_decel_m_s2", n.max_decel_m_s2);
  line(out, "min_speed_m_s", n.min_speed_m_s);
  line(out, "min_arrival_speed_m_s", n.min_arrival_speed_m_s);
  out += std::string("target_green=") + (n.reachable_green ? "reachable" : "next") + "\n";
  // Written only when it is not the default, so that policies trained before the key existed
  // still match the nominal controller they were trained on.
  if (n.commands_moving_idm) {
    out += std::string(kIdmModeKey) + "=commanded_while_moving\n";
    line(out, kMergeWatchKey, n.merge_watch_m);
  }
  line(out, "idm.accel_m_s2", n.idm.max_accel_m_s2);
  line(out, "idm.decel_m_s2", n.idm.comfort_decel_m_s2);
  line(out, "idm.tau_s", n.idm.time_headway_s);
  line(out, "idm.min_gap_m", n.idm.min_gap_m);
  line(out, "idm.delta", n.idm.delta);
  line(out, "idm.substeps", n.idm.substeps);
  line(out, "safe_following.reaction_s", n.safe_following.reaction_s);
  line(out, "safe_following.decel_m_s2", n.safe_following.decel_m_s2);
  line(out, "safe_following.max_decel_m_s2", n.safe_following.max_decel_m_s2);
  line(out, "safe_following.min_gap_m", n.safe_following.min_gap_m);
  return out;
}

std::string observed_nominal(const std::string& description) {
  std::string out;
  std::istringstream in(description);
  for (std::string l; std::getline(in, l);) {
    const std::string_view key = std::string_view(l).substr(0, l.find('='));
    if (key == kIdmModeKey || key == kMergeWatchKey) continue;
    out += l + "\n";
  }
  return out;
}

std::string nominal_differences(const std::string& trained, const std::string& here) {
  const auto a = parse(trained);
  const auto b = parse(here);
  std::map<std::string, std::pair<std::string, std::string>> keys;
  for (const auto& [k, v] : a) keys[k].first = v;
  for (const auto& [k, v] : b) keys[k].second = v;
  std::string out;
  for (const auto& [k, v] : keys) {
    if (v.first == v.second) continue;
    if (!out.empty()) out += "; ";
    out += k + ": " + (v.first.empty() ? "(none)" : v.first) + ", here " +
           (v.second.empty() ? "(none)" : v.second);
  }
  return out;
}

}  // namespace eco::control
