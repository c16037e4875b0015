#pragma once
// The AVs' own safety layer, below every controller. Whatever a policy commands, the AV keeps to
// its safe speed behind the leader, the speed from which it still stops behind it after a
// reaction time if the leader brakes as hard as it (Krauss' safe speed, the kinematic bound of
// SUMO's default car-following model), and to the speed from which it still stops at a red stop
// line (SUMO's own red-light check would otherwise stop it dead on the line); a leader past the
// stop line (a foe crossing the junction, too) binds it no harder than a car standing on the
// line. Where it is above that speed (a vehicle cut in, a leader braked harder than comfortable) it
// brakes toward it at the comfortable deceleration, no harder, as long as the emergency bound
// holds: the same bounds with emergency braking on both sides and a reaction of one control step,
// below which a collision could no longer be ruled out. Only that bound brakes harder, up to
// `max_decel_m_s2`.
// It replaces SUMO's own safe-speed check for commanded AVs: that check is the vehicle type's
// car-following model, here the human drivers' IDM, so it would hold every AV at a human's
// comfortable headway and clip any learned action that follows closer than IDM would.
#include "control/perception.hpp"

namespace eco::control {

struct SafeFollowing {
  double reaction_s = 1.0;      // the time before braking starts (SUMO's default tau)
  double decel_m_s2 = 4.5;      // the braking both vehicles are assumed capable of
  double max_decel_m_s2 = 9.0;  // emergency braking, only to keep the emergency bound
  double min_gap_m = 2.5;       // the gap left when both have stopped
};

// The highest speed at which the AV may drive during the next step (of `step_s`) behind its
// leader, and before a stop line that it must not pass before the green (red, or a yellow it can
// still stop for braking at `decel_m_s2`); +inf with neither.
double safe_speed(const Perception& p, const SafeFollowing& safety, double step_s);

// The same bounds with `max_decel_m_s2` for both vehicles and a reaction of `step_s`.
double emergency_speed(const Perception& p, const SafeFollowing& safety, double step_s);

// `accel_m_s2` lowered toward the safe speed and raised to -decel_m_s2 where it brakes harder
// (control noise can), then lowered to keep the emergency bound, never below -max_decel_m_s2 nor
// below a stop. `step_s`: the control step.
double keep_safe_speed(double accel_m_s2, const Perception& p, const SafeFollowing& safety,
                       double step_s);

}  // namespace eco::control
