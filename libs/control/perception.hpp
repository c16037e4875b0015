#pragma once
// What an AV's policy sees at one step, from its own sensors and V2X: the ego state, the vehicles
// around it, and its signal's phase and timing. The same struct feeds the in-process evaluation
// and the DDS deployment, so both compute the same actions.
#include <optional>

#include "control/idm.hpp"
#include "spat/signal_plan.hpp"
#include "spat/spat_frame.hpp"

namespace eco::control {

struct Neighbour {
  double gap_m = 0.0;  // bumper to bumper, positive ahead or behind
  double speed_m_s = 0.0;
};

struct Perception {
  double speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
  double speed_limit_m_s = 0.0;  // the lane's limit times the vehicle's speed factor
  double distance_to_stop_line_m = 0.0;
  double lane_length_m = 0.0;
  int lane_index = 0;
  // The current lane does not continue the route: a lane change is due.
  bool needs_lane_change = false;
  std::optional<Neighbour> leader;
  // The leader is past the stop line ahead: in the junction or beyond it. SUMO's leader can be a
  // foe crossing the junction, at a gap that stands for the time it still needs to clear the
  // conflict point (see safe_following.hpp).
  bool leader_beyond_stop_line = false;
  std::optional<Neighbour> follower;
  std::optional<Neighbour> left_leader, left_follower, right_leader, right_follower;
  std::optional<spat::MovementTiming> signal;  // none once past the stop line or without SPaT
  std::optional<spat::CycleContext> cycle;     // the signal's programme, as SPaT shows it
};

// Joins an intersection's SPaT to an AV's perception: its signal group's timing and cycle. The
// in-process evaluation and the deployed policy both go through here. Returns false, leaving
// the perception without a signal, when the frame lacks the group.
bool join_spat(Perception& perception, const spat::SpatFrame& frame, int signal_group,
               double now_s);

}  // namespace eco::control
