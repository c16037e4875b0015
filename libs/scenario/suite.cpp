#include "scenario/suite.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "config/yaml_section.hpp"

namespace eco::scenario {
namespace {

using config::Range;
using config::Section;

// Reads {min: .., max: ..} where both ends lie in `allowed` and min <= max.
Interval read_interval(const Section& parent, std::string_view key, Range allowed,
                       Interval fallback, bool whole) {
  if (!parent.has(key)) {
    parent.section_or_empty(key);
    return fallback;
  }
  const Section s = parent.section(key);
  Interval out;
  out.min = whole ? s.integer("min", allowed) : s.number("min", allowed);
  out.max = whole ? s.integer("max", allowed) : s.number("max", allowed);
  s.reject_unknown_keys();
  if (out.min > out.max) throw parent.error(key, "min must not exceed max");
  return out;
}

std::vector<LeftTurn> read_left_turns(const Section& context) {
  if (!context.has("left_turn")) {
    context.section_or_empty("left_turn");
    return ContextRanges{}.left_turns;
  }
  std::vector<LeftTurn> out;
  for (const auto& name : context.text_list("left_turn")) {
    try {
      out.push_back(parse_left_turn(name));
    } catch (const std::invalid_argument&) {
      throw context.error(
          "left_turn",
          "'" + name + "' is not allowed; expected items of none|protected|unprotected");
    }
  }
  if (out.empty()) throw context.error("left_turn", "needs at least one treatment");
  return out;
}

// A driver model's keys over the defaults in `d`. The AVs' desired speed is the limit, so only
// the humans' section takes a speed factor spread.
DriverModel read_driver(const Section& section, DriverModel d, bool with_speed_spread) {
  d.accel_m_s2 = section.number_or("accel_m_s2", {0.1, 10}, d.accel_m_s2);
  d.decel_m_s2 = section.number_or("decel_m_s2", {0.1, 15}, d.decel_m_s2);
  d.emergency_decel_m_s2 =
      section.number_or("emergency_decel_m_s2", {d.decel_m_s2, 20}, d.emergency_decel_m_s2);
  d.tau_s = section.number_or("tau_s", {0.1, 5}, d.tau_s);
  d.min_gap_m = section.number_or("min_gap_m", {0, 20}, d.min_gap_m);
  d.delta = section.number_or("delta", {1, 10}, d.delta);
  d.length_m = section.number_or("length_m", {1, 30}, d.length_m);
  if (with_speed_spread) {
    d.speed_factor_dev = section.number_or("speed_factor_dev", {0, 0.5}, d.speed_factor_dev);
  }
  d.stepping_s = section.number_or("stepping_s", {0.01, 1}, d.stepping_s);
  section.reject_unknown_keys();
  // An inherited emergency deceleration may lie below a deceleration given here.
  if (d.emergency_decel_m_s2 < d.decel_m_s2) {
    throw section.error("emergency_decel_m_s2",
                        "must be at least decel_m_s2 (" + std::to_string(d.decel_m_s2) + ")");
  }
  return d;
}

std::vector<double> read_penetrations(const Section& root) {
  if (!root.has("penetrations")) {
    root.section_or_empty("penetrations");
    return SuiteConfig{}.penetrations;
  }
  const auto values = root.number_list("penetrations", {0.0, 1.0});
  std::set<long> seen;
  for (double p : values) {
    const double percent = p * 100.0;
    if (std::abs(percent - std::round(percent)) > 1e-9) {
      throw root.error("penetrations", "each share must be a whole percentage (0.01 steps)");
    }
    if (!seen.insert(std::lround(percent)).second) {
      throw root.error("penetrations", "each share may appear once");
    }
  }
  return values;
}

}  // namespace

SuiteConfig load_suite(const std::filesystem::path& file) {
  const Section root = config::load_file(file);
  SuiteConfig suite;
  suite.source = file;
  suite.name = root.text("name");
  suite.seed = static_cast<std::uint64_t>(root.integer("seed", {0, 9007199254740992.0}));
  suite.approaches = static_cast<int>(root.integer("approaches", {1, 100000}));
  suite.test_fraction = root.number_or("test_fraction", {0.0, 0.9}, suite.test_fraction);
  suite.penetrations = read_penetrations(root);
  suite.demand_duration_s =
      root.number_or("demand_duration_s", {10.0, 86400.0}, suite.demand_duration_s);

  const Section context = root.section("context");
  ContextRanges& c = suite.context;
  c.lane_length_m = read_interval(context, "lane_length_m", {20, 2000}, c.lane_length_m, false);
  c.inflow_veh_h = read_interval(context, "inflow_veh_h", {1, 2400}, c.inflow_veh_h, false);
  c.speed_limit_m_s = read_interval(context, "speed_limit_m_s", {1, 40}, c.speed_limit_m_s, false);
  c.lanes = read_interval(context, "lanes", {1, 4}, c.lanes, true);
  c.green_s = read_interval(context, "green_s", {5, 180}, c.green_s, true);
  c.red_s = read_interval(context, "red_s", {5, 180}, c.red_s, true);
  c.left_turns = read_left_turns(context);
  context.reject_unknown_keys();

  const Section demand = root.section_or_empty("demand");
  const Section turns = demand.section_or_empty("turn_shares");
  suite.turns.left = turns.number_or("left", {0, 1}, suite.turns.left);
  suite.turns.straight = turns.number_or("straight", {0, 1}, suite.turns.straight);
  suite.turns.right = turns.number_or("right", {0, 1}, suite.turns.right);
  turns.reject_unknown_keys();
  if (std::abs(suite.turns.left + suite.turns.straight + suite.turns.right - 1.0) > 1e-9) {
    throw demand.error("turn_shares", "left + straight + right must add up to 1");
  }
  suite.side_inflow_veh_h =
      demand.number_or("side_inflow_veh_h", {0, 2400}, suite.side_inflow_veh_h);
  demand.reject_unknown_keys();

  const Section network = root.section_or_empty("network");
  suite.side_length_m = network.number_or("side_length_m", {20, 2000}, suite.side_length_m);
  suite.side_speed_limit_m_s =
      network.number_or("side_speed_limit_m_s", {1, 40}, suite.side_speed_limit_m_s);
  network.reject_unknown_keys();

  const Section signal = root.section_or_empty("signal");
  SignalSettings& sig = suite.signal;
  sig.yellow_s = signal.integer_or("yellow_s", {0, 10}, static_cast<long>(sig.yellow_s));
  sig.all_red_s = signal.integer_or("all_red_s", {0, 10}, static_cast<long>(sig.all_red_s));
  sig.protected_left_green_s = signal.integer_or("protected_left_green_s", {3, 60},
                                                 static_cast<long>(sig.protected_left_green_s));
  sig.min_side_green_s =
      signal.integer_or("min_side_green_s", {1, 60}, static_cast<long>(sig.min_side_green_s));
  signal.reject_unknown_keys();
  // The side streets get what is left of the approach's red; it must stay a usable phase.
  const bool has_protected = std::find(c.left_turns.begin(), c.left_turns.end(),
                                       LeftTurn::protected_) != c.left_turns.end();
  const double clearance = sig.yellow_s + sig.all_red_s;
  const double reserved = sig.all_red_s + sig.min_side_green_s + clearance +
                          (has_protected ? sig.protected_left_green_s + clearance : 0.0);
  if (c.red_s.min < reserved) {
    throw context.error("red_s", "min must be at least " + std::to_string(std::lround(reserved)) +
                                     " s so that the side streets keep min_side_green_s");
  }

  suite.human = read_driver(root.section_or_empty("human_driver"), suite.human, true);
  suite.av = root.has("av_driver") ? read_driver(root.section("av_driver"), suite.human, false)
                                   : suite.human;

  root.reject_unknown_keys();
  return suite;
}

}  // namespace eco::scenario
