#include "report/safety.hpp"

#include <map>

#include "common/csv.hpp"
#include "report/format.hpp"

namespace eco::report {

std::vector<SafetyRow> safety_rows(const std::string& suite,
                                   const std::vector<LabelledResults>& files) {
  std::vector<SafetyRow> out;
  for (const auto& [label, file] : files) {
    std::map<double, SafetyRow> by_penetration;
    for (const auto& r : file->rows) {
      SafetyRow& s = by_penetration[r.penetration];
      s.suite = suite;
      s.method = label;
      s.penetration = r.penetration;
      ++s.episodes;
      s.collisions += r.collisions;
      if (r.collisions > 0) ++s.episodes_with_collisions;
      s.emergency_brakes += r.emergency_brakes;
      s.av_emergency_brakes += r.av_emergency_brakes;
      s.red_light_violations += r.red_light_violations;
      s.limited_commands += r.limited_commands;
    }
    for (auto& [p, s] : by_penetration) out.push_back(std::move(s));
  }
  return out;
}

std::string safety_csv(const std::vector<SafetyRow>& rows) {
  std::string out =
      "suite,method,penetration,episodes,collisions,episodes_with_collisions,emergency_brakes,"
      "av_emergency_brakes,red_light_violations,limited_commands\n";
  for (const auto& s : rows) {
    out += csv::join_row(
               {s.suite, s.method, csv::format_number(s.penetration), std::to_string(s.episodes),
                std::to_string(s.collisions), std::to_string(s.episodes_with_collisions),
                std::to_string(s.emergency_brakes), std::to_string(s.av_emergency_brakes),
                std::to_string(s.red_light_violations), std::to_string(s.limited_commands)}) +
           "\n";
  }
  return out;
}

std::string safety_markdown(const std::vector<SafetyRow>& rows) {
  std::string out = markdown_header({"method", "penetration", "episodes", "collisions (vehicles)",
                                     "episodes with a collision", "emergency brakes",
                                     "of them by AVs", "red-light violations", "commands limited"});
  for (const auto& s : rows) {
    out +=
        markdown_row({s.method, general(100.0 * s.penetration) + " %", std::to_string(s.episodes),
                      std::to_string(s.collisions), std::to_string(s.episodes_with_collisions),
                      std::to_string(s.emergency_brakes), std::to_string(s.av_emergency_brakes),
                      std::to_string(s.red_light_violations), std::to_string(s.limited_commands)});
  }
  return out;
}

}  // namespace eco::report
