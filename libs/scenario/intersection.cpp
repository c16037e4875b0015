#include "scenario/intersection.hpp"

#include <cstdio>
#include <map>

namespace eco::scenario {
namespace {

// Where each leg's movements go, and where its far end lies (unit vector from the junction).
struct Geometry {
  const char* straight;
  const char* right;
  const char* left;
  double x;
  double y;
};

const std::map<std::string, Geometry>& geometry() {
  static const std::map<std::string, Geometry> g = {
      {"W", {"E", "S", "N", -1.0, 0.0}},
      {"E", {"W", "N", "S", 1.0, 0.0}},
      {"N", {"S", "W", "E", 0.0, 1.0}},
      {"S", {"N", "E", "W", 0.0, -1.0}},
  };
  return g;
}

std::string fmt(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", x);
  return buffer;
}

const Leg& leg_named(const Intersection& x, const std::string& name) {
  for (const auto& leg : x.legs) {
    if (leg.name == name) return leg;
  }
  return x.legs.front();
}

void add_links(Intersection& x, const Leg& leg) {
  const Geometry& g = geometry().at(leg.name);
  auto add = [&](Movement m, int from_lane, const char* to_leg, int to_lane) {
    x.links.push_back(Link{static_cast<int>(x.links.size()), leg.name, m, leg.in_edge, from_lane,
                           leg_named(x, to_leg).out_edge, to_lane});
  };
  const Leg& left_leg = leg_named(x, g.left);
  add(Movement::right, 0, g.right, 0);
  for (int lane = 0; lane < leg.through_lanes; ++lane)
    add(Movement::straight, lane, g.straight, lane);
  // Left turns enter the leftmost lane of the receiving leg.
  const int left_target = left_leg.through_lanes - 1;
  if (leg.left_turn == LeftTurn::unprotected) {
    add(Movement::left, leg.through_lanes - 1, g.left, left_target);
  } else if (leg.left_turn == LeftTurn::protected_) {
    add(Movement::left, leg.through_lanes, g.left, left_target);
  }
}

// Signal state of every link in a phase: `arterial` selects the W/E or the N/S links, `lefts`
// and `others` give the state of their left turns and of their right/straight movements.
std::string state(const Intersection& x, bool arterial, char lefts, char others) {
  std::string s;
  for (const auto& link : x.links) {
    const bool served = leg_named(x, link.leg).arterial == arterial;
    s += !served ? 'r' : (link.movement == Movement::left ? lefts : others);
  }
  return s;
}

void add_phase(Intersection& x, double duration, std::string state, std::string name) {
  if (duration > 0.0) x.phases.push_back(Phase{duration, std::move(state), std::move(name)});
}

}  // namespace

double Intersection::cycle_s() const {
  double total = 0.0;
  for (const auto& p : phases) total += p.duration_s;
  return total;
}

Intersection design_intersection(const ApproachContext& c, const SuiteConfig& suite) {
  Intersection x;
  const auto arterial = [&](const char* name) {
    Leg leg;
    leg.name = name;
    leg.in_edge = std::string(name) + "_in";
    leg.out_edge = std::string(name) + "_out";
    leg.through_lanes = c.lanes;
    leg.left_turn = c.left_turn;
    leg.length_m = c.lane_length_m;
    leg.speed_limit_m_s = c.speed_limit_m_s;
    leg.inflow_veh_h = c.inflow_veh_h;
    leg.arterial = true;
    return leg;
  };
  const auto side = [&](const char* name) {
    Leg leg;
    leg.name = name;
    leg.in_edge = std::string(name) + "_in";
    leg.out_edge = std::string(name) + "_out";
    leg.through_lanes = 1;
    // No left turns from the side streets: their permissive lefts, served in a short side green
    // after the approach's protected arrow, were left inside the junction when it cleared and
    // struck by the arterial's traffic (SUMO junction collisions); they carry the approach's red
    // just as well without them.
    leg.left_turn = LeftTurn::none;
    leg.length_m = suite.side_length_m;
    leg.speed_limit_m_s = suite.side_speed_limit_m_s;
    leg.inflow_veh_h = suite.side_inflow_veh_h;
    return leg;
  };
  x.legs = {arterial("W"), side("N"), arterial("E"), side("S")};
  for (const auto& leg : x.legs) add_links(x, leg);

  // The approach's through movement sees green_s, yellow_s, then red_s: the red holds the
  // all-red clearances, the side streets' phase and, with a protected left, the left arrow
  // (which leads the through green, like a leading left in the field).
  const SignalSettings& sig = suite.signal;
  const double y = sig.yellow_s;
  const double ar = sig.all_red_s;
  const std::string all_red = state(x, true, 'r', 'r');
  double side_green = c.red_s - ar - (y + ar);
  if (c.left_turn == LeftTurn::protected_) {
    const double arrow = sig.protected_left_green_s;
    side_green -= arrow + y + ar;
    add_phase(x, arrow, state(x, true, 'G', 'r'), "approach protected left");
    add_phase(x, y, state(x, true, 'y', 'r'), "approach protected left yellow");
    add_phase(x, ar, all_red, "all red");
  }
  const char left = c.left_turn == LeftTurn::unprotected ? 'g' : 'r';
  const char left_yellow = c.left_turn == LeftTurn::unprotected ? 'y' : 'r';
  add_phase(x, c.green_s, state(x, true, left, 'G'), "approach green");
  add_phase(x, y, state(x, true, left_yellow, 'y'), "approach yellow");
  add_phase(x, ar, all_red, "all red");
  add_phase(x, side_green, state(x, false, 'g', 'G'), "side green");
  add_phase(x, y, state(x, false, 'y', 'y'), "side yellow");
  add_phase(x, ar, all_red, "all red");
  return x;
}

std::string nodes_xml(const Intersection& x) {
  std::string out = "<nodes>\n";
  out += "    <node id=\"" + std::string(kJunctionId) +
         "\" x=\"0.00\" y=\"0.00\" type=\"traffic_light\" tl=\"" + kJunctionId + "\"/>\n";
  for (const auto& leg : x.legs) {
    const Geometry& g = geometry().at(leg.name);
    out += "    <node id=\"" + leg.name + "\" x=\"" + fmt(g.x * leg.length_m) + "\" y=\"" +
           fmt(g.y * leg.length_m) + "\" type=\"priority\"/>\n";
  }
  return out + "</nodes>\n";
}

std::string edges_xml(const Intersection& x) {
  std::string out = "<edges>\n";
  for (const auto& leg : x.legs) {
    // `length` pins the simulated lane length to the context value; the drawn geometry loses a
    // few metres to the junction shape otherwise.
    const std::string common = "\" numLanes=\"" + std::to_string(leg.lanes()) + "\" speed=\"" +
                               fmt(leg.speed_limit_m_s) + "\" length=\"" + fmt(leg.length_m) +
                               "\" priority=\"" + (leg.arterial ? "2" : "1") + "\"/>\n";
    out += "    <edge id=\"" + leg.in_edge + "\" from=\"" + leg.name + "\" to=\"" + kJunctionId +
           common;
    out += "    <edge id=\"" + leg.out_edge + "\" from=\"" + kJunctionId + "\" to=\"" + leg.name +
           common;
  }
  return out + "</edges>\n";
}

std::string connections_xml(const Intersection& x) {
  std::string out = "<connections>\n";
  for (const auto& l : x.links) {
    // A permissive left-turner waits for its gap at the stop line (contPos 0: no waiting position
    // inside the junction). From SUMO's waiting position, a short step into the junction, SUMO
    // 1.15 let it start in front of an oncoming car that was about to enter: the last junction
    // collisions of plain IDM traffic in the suite.
    const bool permissive_left =
        l.movement == Movement::left && leg_named(x, l.leg).left_turn == LeftTurn::unprotected;
    out += "    <connection from=\"" + l.from_edge + "\" to=\"" + l.to_edge + "\" fromLane=\"" +
           std::to_string(l.from_lane) + "\" toLane=\"" + std::to_string(l.to_lane) + "\"" +
           (permissive_left ? " contPos=\"0\"" : "") + "/>\n";
  }
  return out + "</connections>\n";
}

std::string traffic_lights_xml(const Intersection& x) {
  std::string out = "<tlLogics>\n    <tlLogic id=\"" + std::string(kJunctionId) +
                    "\" type=\"static\" programID=\"0\" offset=\"0\">\n";
  for (const auto& p : x.phases) {
    out += "        <phase duration=\"" + fmt(p.duration_s) + "\" state=\"" + p.state +
           "\" name=\"" + p.name + "\"/>\n";
  }
  out += "    </tlLogic>\n";
  for (const auto& l : x.links) {
    out += "    <connection from=\"" + l.from_edge + "\" to=\"" + l.to_edge + "\" fromLane=\"" +
           std::to_string(l.from_lane) + "\" toLane=\"" + std::to_string(l.to_lane) + "\" tl=\"" +
           kJunctionId + "\" linkIndex=\"" + std::to_string(l.index) + "\"/>\n";
  }
  return out + "</tlLogics>\n";
}

}  // namespace eco::scenario
