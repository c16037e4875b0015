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

// The AV has to stop at its stop line: the signal stays red until after the AV would reach the
// line at its speed, or it is yellow and the AV can still stop there braking comfortably (SUMO's
// own rule for its drivers; a vehicle that cannot clears the junction during the yellow).
bool must_stop_at_line(const Perception& p, const SafeFollowing& safety) {
  if (!p.signal || p.distance_to_stop_line_m <= 0.0) return false;
  const double v = p.speed_m_s, d = p.distance_to_stop_line_m;
  switch (p.signal->colour) {
    case spat::LinkColour::green:
      return false;
    case spat::LinkColour::yellow:
      return v * v <= 2.0 * safety.decel_m_s2 * d;
    case spat::LinkColour::red:
      return v * p.signal->time_to_green_s >= d;
  }
  return true;
}

}  // namespace

double safe_speed(const Perception& p, const SafeFollowing& safety) {
  double bound = std::numeric_limits<double>::infinity();
  if (p.leader) {
    bound = krauss(p.leader->gap_m - safety.min_gap_m, std::max(0.0, p.leader->speed_m_s),
                   safety.decel_m_s2, safety.reaction_s);
  }
  // The stop line does not brake unexpectedly: no reaction time, and no gap to keep.
  if (must_stop_at_line(p, safety)) {
    bound = std::min(bound, krauss(p.distance_to_stop_line_m, 0.0, safety.decel_m_s2, 0.0));
  }
  return bound;
}

double keep_safe_speed(double accel_m_s2, const Perception& p, const SafeFollowing& safety,
                       double step_s) {
  const double v = p.speed_m_s;
  const double bound = (safe_speed(p, safety) - v) / step_s;
  // A command (control noise included) brakes at most comfortably; only the bound brakes harder.
  const double commanded = std::max(accel_m_s2, -safety.decel_m_s2);
  const double a = std::max(std::min(commanded, bound), -safety.max_decel_m_s2);
  return std::max(a, -v / step_s);  // no reversing
}

}  // namespace eco::control
