#pragma once
// The catalog of a generated suite: one row per scenario (approach × penetration) with its
// context, split and files. Paths are stored relative to the catalog so a suite can be moved.
#include <filesystem>
#include <string>
#include <vector>

#include "scenario/context.hpp"

namespace eco::scenario {

struct ScenarioEntry {
  std::string scenario_id;  // "a0001-p20"
  ApproachContext context;
  double penetration = 0.0;
  std::string split;  // "train" or "test"
  int phase_count = 1;
  double yellow_s = 0.0;
  double cycle_s = 0.0;
  double demand_duration_s = 0.0;
  std::string approach_edge;
  std::string tls_id;
  std::filesystem::path net_file;    // absolute once read
  std::filesystem::path route_file;  // demand of episode seed 0
  std::filesystem::path sumocfg_file;
};

std::string scenario_id(const std::string& approach_id, double penetration);
// "p20" for 0.2: the penetration as a whole percentage.
std::string penetration_tag(double penetration);

// The catalog's columns and one entry as its row, paths relative to `base`: also what
// `eco-eval --filter` matches against.
const std::vector<std::string>& catalog_columns();
std::vector<std::string> catalog_row(const ScenarioEntry& entry, const std::filesystem::path& base);

void write_catalog(const std::filesystem::path& file, const std::vector<ScenarioEntry>& entries);
// Reads and validates a catalog; paths become absolute. Throws std::runtime_error naming the file
// and row of a bad value.
std::vector<ScenarioEntry> read_catalog(const std::filesystem::path& file);

}  // namespace eco::scenario
