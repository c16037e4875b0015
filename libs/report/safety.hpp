#pragma once
// Safety over a suite: what SUMO counted in every episode of every method (collisions,
// emergency braking, red-light violations) and how many commands the AVs' safety layer limited,
// summed per method and penetration. Counts, not changes: the goal is zero, not "less than IDM".
#include <string>
#include <vector>

#include "report/results_file.hpp"

namespace eco::report {

struct SafetyRow {
  std::string suite;
  std::string method;  // label as printed
  double penetration = 0.0;
  std::size_t episodes = 0;
  long collisions = 0;  // vehicles involved, as SUMO counts them
  std::size_t episodes_with_collisions = 0;
  long emergency_brakes = 0;     // every vehicle
  long av_emergency_brakes = 0;  // of them, by AVs
  long red_light_violations = 0;
  long limited_commands = 0;
};

struct LabelledResults {
  std::string label;
  const ResultsFile* file;
};

// One row per file and penetration, in the order given, penetrations ascending.
std::vector<SafetyRow> safety_rows(const std::string& suite,
                                   const std::vector<LabelledResults>& files);

std::string safety_csv(const std::vector<SafetyRow>& rows);
std::string safety_markdown(const std::vector<SafetyRow>& rows);  // without the suite column

}  // namespace eco::report
