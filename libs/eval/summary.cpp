#include "eval/summary.hpp"

#include <cmath>
#include <cstdio>
#include <map>

namespace eco::eval {

std::string summary_table(const std::vector<EvalRow>& rows) {
  struct Sums {
    int episodes = 0;
    int with_trips = 0;
    double co2 = 0, sumo_co2 = 0, speed = 0, travel = 0, stopped = 0, throughput = 0;
    long collisions = 0, emergency_brakes = 0, av_emergency_brakes = 0, red_light_violations = 0,
         limited = 0;
  };
  std::map<std::pair<std::string, double>, Sums> groups;
  for (const auto& r : rows) {
    Sums& s = groups[{r.method, r.scenario.penetration}];
    const auto& m = r.episode.metrics;
    ++s.episodes;
    s.throughput += static_cast<double>(m.throughput_veh);
    s.collisions += r.episode.collisions;
    s.emergency_brakes += r.episode.emergency_brakes;
    s.av_emergency_brakes += r.episode.av_emergency_brakes;
    s.red_light_violations += r.episode.red_light_violations;
    s.limited += r.episode.limited_commands;
    if (m.vehicles_counted == 0) continue;
    ++s.with_trips;
    s.co2 += m.co2_g_per_veh;
    s.sumo_co2 += m.sumo_co2_g_per_veh;
    s.speed += m.mean_speed_m_s;
    s.travel += m.travel_time_s;
    s.stopped += m.stopped_time_s;
  }
  std::string out =
      "method  penetration  episodes  co2_g/veh  sumo_co2_g/veh  speed_m/s  travel_s  "
      "stopped_s  throughput_veh  collisions  emergency_brakes  av_emergency_brakes  "
      "red_light_violations  limited_commands\n";
  char line[320];
  for (const auto& [key, s] : groups) {
    const double n = s.with_trips > 0 ? s.with_trips : NAN;
    std::snprintf(line, sizeof line,
                  "%-7s %11.2f %9d %10.2f %15.2f %10.2f %9.1f %10.1f %15.1f %11ld %17ld %20ld "
                  "%21ld %17ld\n",
                  key.first.c_str(), key.second, s.episodes, s.co2 / n, s.sumo_co2 / n, s.speed / n,
                  s.travel / n, s.stopped / n, s.throughput / s.episodes, s.collisions,
                  s.emergency_brakes, s.av_emergency_brakes, s.red_light_violations, s.limited);
    out += line;
  }
  return out;
}

}  // namespace eco::eval
