#include "control/safe_following.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eco::control {

double safe_speed(const Perception& p, const SafeFollowing& safety) {
  if (!p.leader) return std::numeric_limits<double>::infinity();
  const double gap = std::max(0.0, p.leader->gap_m - safety.min_gap_m);
  const double b = safety.decel_m_s2;
  const double bt = b * safety.reaction_s;
  const double leader = std::max(0.0, p.leader->speed_m_s);
  return -bt + std::sqrt(bt * bt + leader * leader + 2.0 * b * gap);
}

double keep_safe_speed(double accel_m_s2, const Perception& p, const SafeFollowing& safety,
                       double step_s) {
  const double v = p.speed_m_s;
  const double bound = (safe_speed(p, safety) - v) / step_s;
  const double a = std::max(std::min(accel_m_s2, bound), -safety.max_decel_m_s2);
  return std::max(a, -v / step_s);  // no reversing
}

}  // namespace eco::control
