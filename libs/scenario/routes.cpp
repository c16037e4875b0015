#include "scenario/routes.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#include "common/rng.hpp"

namespace eco::scenario {
namespace {

struct Departure {
  double time_s;
  std::string id;
  std::string route;
  int lane;
  bool av;
  double speed_factor;
};

const char* movement_name(Movement m) {
  switch (m) {
    case Movement::right:
      return "right";
    case Movement::straight:
      return "straight";
    case Movement::left:
      return "left";
  }
  return "straight";
}

std::string route_id(const std::string& leg, Movement m) { return leg + "_" + movement_name(m); }

std::string vtype(const char* id, const DriverModel& d, const char* color) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "    <vType id=\"%s\" vClass=\"passenger\" carFollowModel=\"IDM\" accel=\"%.3f\" "
                "decel=\"%.3f\" emergencyDecel=\"%.3f\" tau=\"%.3f\" minGap=\"%.3f\" "
                "delta=\"%.3f\" stepping=\"%.3f\" length=\"%.3f\" sigma=\"0\" speedDev=\"0\" "
                "color=\"%s\"/>\n",
                id, d.accel_m_s2, d.decel_m_s2, d.emergency_decel_m_s2, d.tau_s, d.min_gap_m,
                d.delta, d.stepping_s, d.length_m, color);
  return buffer;
}

// Turning shares of a leg; without a left-turn movement its share goes straight.
Movement draw_movement(Rng& rng, const TurnShares& shares, bool has_left) {
  const double u = rng.uniform01();
  if (u < shares.right) return Movement::right;
  if (has_left && u >= 1.0 - shares.left) return Movement::left;
  return Movement::straight;
}

}  // namespace

std::string routes_xml(const ApproachContext& context, const Intersection& intersection,
                       const SuiteConfig& suite, double penetration, int episode_seed) {
  const std::uint64_t demand_seed =
      derive_seed(derive_seed(suite.seed, "demand", static_cast<std::uint64_t>(context.index)),
                  "episode-seed", static_cast<std::uint64_t>(episode_seed));
  const double dev = suite.human.speed_factor_dev;

  std::vector<Departure> departures;
  for (const auto& leg : intersection.legs) {
    const bool has_left = leg.left_turn != LeftTurn::none;
    const bool studied = leg.in_edge == kApproachEdge;
    for (int lane = 0; lane < leg.through_lanes; ++lane) {
      const std::string stream = leg.name + std::to_string(lane);
      Rng arrivals(derive_seed(demand_seed, "arrivals-" + stream));
      Rng turns(derive_seed(demand_seed, "turns-" + stream));
      Rng speeds(derive_seed(demand_seed, "speed-factor-" + stream));
      Rng automation(derive_seed(demand_seed, "av-" + stream));
      const double rate_per_s = leg.inflow_veh_h / 3600.0;
      if (rate_per_s <= 0.0) continue;
      int n = 0;
      for (double t = arrivals.exponential(rate_per_s); t < suite.demand_duration_s;
           t += arrivals.exponential(rate_per_s)) {
        const Movement m = draw_movement(turns, suite.turns, has_left);
        // Speed factor drawn for every vehicle so the stream stays aligned across penetrations.
        double factor = 1.0;
        for (int k = 0; k < 12; ++k) {  // normal by the sum of 12 uniforms, cut to ±2 dev
          factor += (speeds.uniform01() - 0.5) * dev;
        }
        factor = std::clamp(factor, 1.0 - 2.0 * dev, 1.0 + 2.0 * dev);
        const bool av = studied && automation.uniform01() < penetration;
        departures.push_back({t, stream + "." + std::to_string(n++), route_id(leg.name, m), lane,
                              av, av ? 1.0 : factor});
      }
    }
  }
  std::sort(departures.begin(), departures.end(), [](const Departure& a, const Departure& b) {
    return a.time_s != b.time_s ? a.time_s < b.time_s : a.id < b.id;
  });

  std::string out = "<routes>\n";
  out += vtype(kHumanType, suite.human, "yellow");
  out += vtype(kAvType, suite.av, "red");
  for (const auto& link : intersection.links) {
    const std::string id = route_id(link.leg, link.movement);
    if (out.find("\"" + id + "\"") != std::string::npos) continue;
    out += "    <route id=\"" + id + "\" edges=\"" + link.from_edge + " " + link.to_edge + "\"/>\n";
  }
  char line[384];
  for (const auto& d : departures) {
    std::snprintf(
        line, sizeof line,
        "    <vehicle id=\"%s\" type=\"%s\" route=\"%s\" depart=\"%.2f\" departLane=\"%d\" "
        "departPos=\"base\" departSpeed=\"max\" speedFactor=\"%.4f\"/>\n",
        d.id.c_str(), d.av ? kAvType : kHumanType, d.route.c_str(), d.time_s, d.lane,
        d.speed_factor);
    out += line;
  }
  return out + "</routes>\n";
}

}  // namespace eco::scenario
