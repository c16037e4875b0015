#pragma once
// The context space of the eco-driving cMDP: the features that describe one intersection approach.
#include <string>
#include <string_view>

namespace eco::scenario {

enum class LeftTurn {
  none,         // no left-turn movement from the approach
  protected_,   // a dedicated left lane with its own protected (green arrow) phase
  unprotected,  // left turns share the leftmost lane and yield to opposing traffic
};

std::string_view to_string(LeftTurn left_turn);
LeftTurn parse_left_turn(std::string_view text);  // throws std::invalid_argument

// One realisation of the context features: the studied approach of a signalized intersection.
struct ApproachContext {
  int index = 0;               // position in the suite's deterministic sequence
  std::string id;              // "a0001": stable name of the approach
  double lane_length_m = 0.0;  // length of the studied approach up to the stop line
  double inflow_veh_h = 0.0;   // Poisson demand per through lane of the approach
  double speed_limit_m_s = 0.0;
  int lanes = 1;         // through lanes (a protected left adds one dedicated lane)
  double green_s = 0.0;  // green of the approach's through movement
  double red_s = 0.0;    // red of the approach's through movement (yellow excluded)
  LeftTurn left_turn = LeftTurn::none;
};

// Signal phases the approach's own movements get: 2 with a protected left phase, else 1.
int approach_phase_count(const ApproachContext& context);

}  // namespace eco::scenario
