#pragma once
// Turning a suite file into SUMO scenarios on disk: per approach a folder with the plain XML,
// the netconvert-built network, and per penetration the routes and a .sumocfg; then catalog.csv.
//
// Layout: OUT/catalog.csv, OUT/suite.yaml (the suite as read, for regenerating demand of other
// seeds), OUT/a0001/{approach.nod.xml, .edg.xml, .con.xml, .tll.xml, net.net.xml, stamp},
// OUT/a0001/p20/{routes.rou.xml, scenario.sumocfg}.
#include <filesystem>
#include <vector>

#include "scenario/catalog.hpp"
#include "scenario/suite.hpp"

namespace eco::scenario {

struct GenerateOptions {
  std::filesystem::path out_dir;
  int limit = 0;  // 0: every approach of the suite
  int jobs = 1;
  bool progress = true;
};

struct GenerateReport {
  int approaches_built = 0;
  int approaches_up_to_date = 0;
  std::vector<ScenarioEntry> scenarios;
};

// Builds every approach (skipping those whose stamp matches), then writes the catalog. An error
// in any approach stops the run with a message naming it; finished approaches stay valid and the
// previous catalog is left untouched.
GenerateReport generate_suite(const SuiteConfig& suite, const GenerateOptions& options);

// The fixed SUMO options of every episode: also written into each scenario's .sumocfg so that a
// plain `sumo -c` run simulates exactly what the evaluator does.
std::vector<std::string> episode_sumo_options(double step_length_s);

}  // namespace eco::scenario
