#pragma once
// The signalized intersection of one approach, as SUMO plain XML: a four-leg junction whose
// west leg is the studied approach, an opposing east leg that mirrors it (so that unprotected
// left turns have traffic to yield to), and two one-lane side streets (right and straight only)
// that use the approach's red.
// The fixed-time program gives the studied through movement exactly green_s, yellow_s and red_s.
#include <string>
#include <vector>

#include "scenario/context.hpp"
#include "scenario/suite.hpp"

namespace eco::scenario {

// Names shared by every generated network.
inline constexpr const char* kJunctionId = "C";
inline constexpr const char* kApproachEdge = "W_in";

enum class Movement { right, straight, left };

struct Leg {
  std::string name;       // W (studied), E (opposing), N, S
  std::string in_edge;    // toward the junction
  std::string out_edge;   // away from it
  int through_lanes = 1;  // lanes that carry straight traffic
  LeftTurn left_turn = LeftTurn::unprotected;
  double length_m = 0.0;
  double speed_limit_m_s = 0.0;
  double inflow_veh_h = 0.0;  // per through lane
  bool arterial = false;      // W and E: served in the approach's green
  int lanes() const { return through_lanes + (left_turn == LeftTurn::protected_ ? 1 : 0); }
};

// One signal-controlled connection, in the order of the program's state string.
struct Link {
  int index = 0;
  std::string leg;
  Movement movement = Movement::straight;
  std::string from_edge;
  int from_lane = 0;
  std::string to_edge;
  int to_lane = 0;
};

struct Phase {
  double duration_s = 0.0;
  std::string state;  // one of G g y r per link
  std::string name;
};

struct Intersection {
  std::vector<Leg> legs;
  std::vector<Link> links;
  std::vector<Phase> phases;
  double cycle_s() const;
};

Intersection design_intersection(const ApproachContext& context, const SuiteConfig& suite);

// Plain XML inputs of netconvert.
std::string nodes_xml(const Intersection& intersection);
std::string edges_xml(const Intersection& intersection);
std::string connections_xml(const Intersection& intersection);
std::string traffic_lights_xml(const Intersection& intersection);

}  // namespace eco::scenario
