#include "control/safe_following.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eco::control {

namespace {

// Krauss: the speed from which the AV, braking at `b` after `reaction_s`, stops `gap_m` ahead
// of where an obstacle moving at `obstacle_m_s` and braking as hard stops.
double krauss(double gap_m, double obstacle_m_s, double b, double reaction_s) {
  const double bt = b * reaction_s;
  return -bt + std::sqrt(bt * bt + obstacle_m_s * obstacle_m_s + 2.0 * b * std::max(0.0, gap_m));
}

// The highest speed for the next step (of `step_s`) from which the AV, braking at `b` after it,
// does not pass a stop line `d_m` ahead while its signal stays red, `red_for_s` more: it stops on
// the line, or it is still moving, short of the line, when the green comes. SUMO switches its
// signals at the start of a step, before the vehicles move: a green due in 0 s is green for the
// next move, one due in 0.5 s for the move after.
double stop_line_speed(double d_m, double red_for_s, double b, double step_s) {
  const double red_moves = std::ceil(red_for_s / step_s - 1e-6);
  if (red_moves < 1.0) return std::numeric_limits<double>::infinity();
  const double braking_s = (red_moves - 1.0) * step_s;
  const double stops = krauss(d_m, 0.0, b, step_s);
  if (stops <= b * braking_s) return stops;
  // Covers v·step + v·T − b·T²/2 until the green, braking all of T.
  return (d_m + 0.5 * b * braking_s * braking_s) / (step_s + braking_s);
}

// The signal's bound on the next speed braking at `b`, +inf where there is none: past the line, on
// green, and on a yellow the AV can no longer keep to that bound braking comfortably (SUMO's own
// rule for its drivers: it clears the junction during the yellow). Asked at every step, so a
// vehicle that did not brake in time is not held to a stop it cannot make.
double signal_speed(const Perception& p, const SafeFollowing& safety, double b, double step_s) {
  constexpr double kNone = std::numeric_limits<double>::infinity();
  if (!p.signal || p.distance_to_stop_line_m <= 0.0) return kNone;
  const double d = p.distance_to_stop_line_m, red_for = p.signal->time_to_green_s;
  switch (p.signal->colour) {
    case spat::LinkColour::green:
      return kNone;
    case spat::LinkColour::yellow: {
      const double comfortable = stop_line_speed(d, red_for, safety.decel_m_s2, step_s);
      if (comfortable < p.speed_m_s - safety.decel_m_s2 * step_s) return kNone;
      break;
    }
    case spat::LinkColour::red:
      break;
  }
  return stop_line_speed(d, red_for, b, step_s);
}

// The highest speed for the next step from which the AV still stops behind its leader, braking at
// `b` after `reaction_s` and the leader braking as hard, and keeps off a red stop line. A leader
// past the stop line binds no harder than a car standing on the line would: SUMO reports a foe
// crossing or entering the junction as a leader at a gap that stands for the time the foe still
// needs to clear the conflict point, which can put it metres before the line, where no vehicle
// past the line can be.
double bound_speed(const Perception& p, const SafeFollowing& safety, double b, double reaction_s,
                   double step_s) {
  double bound = signal_speed(p, safety, b, step_s);
  if (p.leader) {
    double follow = krauss(p.leader->gap_m - safety.min_gap_m, std::max(0.0, p.leader->speed_m_s),
                           b, reaction_s);
    if (p.leader_beyond_stop_line && p.distance_to_stop_line_m > 0.0) {
      follow = std::max(follow, krauss(p.distance_to_stop_line_m, 0.0, b, reaction_s));
    }
    bound = std::min(bound, follow);
  }
  return bound;
}

}  // namespace

double safe_speed(const Perception& p, const SafeFollowing& safety, double step_s) {
  return bound_speed(p, safety, safety.decel_m_s2, safety.reaction_s, step_s);
}

double emergency_speed(const Perception& p, const SafeFollowing& safety, double step_s) {
  return bound_speed(p, safety, safety.max_decel_m_s2, step_s, step_s);
}

double keep_safe_speed(double accel_m_s2, const Perception& p, const SafeFollowing& safety,
                       double step_s) {
  const double v = p.speed_m_s;
  const auto to_reach = [&](double speed) { return (speed - v) / step_s; };
  // Toward the safe speed, and whatever is commanded (control noise included), braking at most
  // comfortably; harder only where the emergency bound asks.
  double a =
      std::max(std::min(accel_m_s2, to_reach(safe_speed(p, safety, step_s))), -safety.decel_m_s2);
  a = std::min(a, to_reach(emergency_speed(p, safety, step_s)));
  a = std::max(a, -safety.max_decel_m_s2);
  return std::max(a, -v / step_s);  // no reversing
}

}  // namespace eco::control
