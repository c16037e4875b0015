#pragma once
// The AVs' own safety layer, below every controller: whatever a policy commands, the next speed
// stays at or below the safe speed behind the leader, the speed from which the AV still stops
// behind it after a reaction time if the leader brakes as hard as it can (Krauss' safe speed,
// the kinematic bound of SUMO's default car-following model), and the speed from which it still
// stops at a red stop line (SUMO's own red-light check would otherwise stop it dead on the line).
// It replaces SUMO's own safe-speed check for commanded AVs: that check is the vehicle type's
// car-following model, here the human drivers' IDM, so it would hold every AV at a human's
// comfortable headway and clip any learned action that follows closer than IDM would. Braking
// harder than the comfortable limit, up to `max_decel_m_s2`, is allowed only to keep this bound (a
// vehicle cutting in).
#include "control/perception.hpp"

namespace eco::control {

struct SafeFollowing {
  double reaction_s = 1.0;      // the time before braking starts (SUMO's default tau)
  double decel_m_s2 = 4.5;      // the braking both vehicles are assumed capable of
  double max_decel_m_s2 = 9.0;  // emergency braking, only to keep the safe speed
  double min_gap_m = 2.5;       // the gap left when both have stopped
};

// The highest speed at which the AV may drive during the next step behind its leader, and before
// a stop line it has to stop at (red until after it would arrive, or a yellow it can still stop
// for braking at `decel_m_s2`); +inf with neither.
double safe_speed(const Perception& p, const SafeFollowing& safety);

// `accel_m_s2` raised to -decel_m_s2 if it brakes harder (control noise can), then lowered so
// that the next speed keeps the safe speed, never below -max_decel_m_s2 nor below a stop.
// `step_s`: the control step.
double keep_safe_speed(double accel_m_s2, const Perception& p, const SafeFollowing& safety,
                       double step_s);

}  // namespace eco::control
