#include "scenario/catalog.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/csv.hpp"
#include "common/files.hpp"

namespace eco::scenario {
namespace {

std::string whole_or_decimal(double x) { return csv::format_number(x); }

}  // namespace

const std::vector<std::string>& catalog_columns() {
  static const std::vector<std::string> c = {
      "scenario_id",   "approach_id", "lane_length_m", "inflow_veh_h", "speed_limit_m_s",
      "lanes",         "green_s",     "red_s",         "left_turn",    "penetration",
      "split",         "phase_count", "yellow_s",      "cycle_s",      "demand_duration_s",
      "approach_edge", "tls_id",      "net_file",      "route_file",   "sumocfg_file"};
  return c;
}

std::string penetration_tag(double penetration) {
  return "p" + std::to_string(std::lround(penetration * 100.0));
}

std::string scenario_id(const std::string& approach_id, double penetration) {
  return approach_id + "-" + penetration_tag(penetration);
}

std::vector<std::string> catalog_row(const ScenarioEntry& e, const std::filesystem::path& base) {
  const ApproachContext& c = e.context;
  return {e.scenario_id,
          c.id,
          whole_or_decimal(c.lane_length_m),
          whole_or_decimal(c.inflow_veh_h),
          whole_or_decimal(c.speed_limit_m_s),
          std::to_string(c.lanes),
          whole_or_decimal(c.green_s),
          whole_or_decimal(c.red_s),
          std::string(to_string(c.left_turn)),
          whole_or_decimal(e.penetration),
          e.split,
          std::to_string(e.phase_count),
          whole_or_decimal(e.yellow_s),
          whole_or_decimal(e.cycle_s),
          whole_or_decimal(e.demand_duration_s),
          e.approach_edge,
          e.tls_id,
          std::filesystem::relative(e.net_file, base).string(),
          std::filesystem::relative(e.route_file, base).string(),
          std::filesystem::relative(e.sumocfg_file, base).string()};
}

void write_catalog(const std::filesystem::path& file, const std::vector<ScenarioEntry>& entries) {
  const auto base = file.parent_path();
  std::string out = csv::join_row(catalog_columns()) + "\n";
  for (const auto& e : entries) out += csv::join_row(catalog_row(e, base)) + "\n";
  write_file_atomically(file, out);
}

std::vector<ScenarioEntry> read_catalog(const std::filesystem::path& file) {
  const csv::Table t = csv::read_file(file);
  for (const auto& name : catalog_columns()) t.column(name);  // every column must be there
  const auto base = std::filesystem::absolute(file).parent_path();
  std::vector<ScenarioEntry> out;
  out.reserve(t.size());
  for (std::size_t r = 0; r < t.size(); ++r) {
    const auto bad = [&](const std::string& what) {
      return std::runtime_error(file.string() + ":" + std::to_string(r + 2) + ": " + what);
    };
    ScenarioEntry e;
    e.scenario_id = t.cell(r, "scenario_id");
    ApproachContext& c = e.context;
    c.id = t.cell(r, "approach_id");
    if (c.id.size() < 2 || c.id[0] != 'a') throw bad("approach_id '" + c.id + "' is malformed");
    try {
      c.index = std::stoi(c.id.substr(1)) - 1;
      c.left_turn = parse_left_turn(t.cell(r, "left_turn"));
    } catch (const std::exception& ex) {
      throw bad(ex.what());
    }
    c.lane_length_m = t.number(r, "lane_length_m");
    c.inflow_veh_h = t.number(r, "inflow_veh_h");
    c.speed_limit_m_s = t.number(r, "speed_limit_m_s");
    c.lanes = static_cast<int>(t.number(r, "lanes"));
    c.green_s = t.number(r, "green_s");
    c.red_s = t.number(r, "red_s");
    e.penetration = t.number(r, "penetration");
    if (e.penetration < 0.0 || e.penetration > 1.0) throw bad("penetration outside [0, 1]");
    e.split = t.cell(r, "split");
    if (e.split != "train" && e.split != "test") throw bad("split must be train or test");
    e.phase_count = static_cast<int>(t.number(r, "phase_count"));
    e.yellow_s = t.number(r, "yellow_s");
    e.cycle_s = t.number(r, "cycle_s");
    e.demand_duration_s = t.number(r, "demand_duration_s");
    e.approach_edge = t.cell(r, "approach_edge");
    e.tls_id = t.cell(r, "tls_id");
    e.net_file = base / t.cell(r, "net_file");
    e.route_file = base / t.cell(r, "route_file");
    e.sumocfg_file = base / t.cell(r, "sumocfg_file");
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace eco::scenario
