#include "control/nominal.hpp"

#include <algorithm>
#include <cmath>

namespace eco::control {

double limit_acceleration(double a, double v, const NominalParams& params) {
  if (!std::isfinite(a)) return -params.max_decel_m_s2;
  a = std::clamp(a, -params.max_decel_m_s2, params.max_accel_m_s2);
  return std::max(a, -v / params.step_s);  // no reversing
}

NominalAction nominal_action(const Perception& p, const NominalParams& params) {
  const double v = p.speed_m_s;
  const double idm_follow = idm_step_acceleration(
      params.idm, v, p.speed_limit_m_s,
      p.leader ? std::optional<Obstacle>(Obstacle{p.leader->gap_m, p.leader->speed_m_s})
               : std::nullopt,
      params.step_s);
  NominalAction out;
  const auto drive_idm = [&] {
    out.mode = NominalMode::idm;
    double a = idm_follow;
    if (p.signal && p.signal->colour != spat::LinkColour::green) {
      a = std::min(a,
                   idm_step_acceleration(params.idm, v, p.speed_limit_m_s,
                                         Obstacle{p.distance_to_stop_line_m, 0.0}, params.step_s));
    }
    out.accel_m_s2 = limit_acceleration(a, v, params);
    out.target_speed_m_s = std::max(0.0, v + out.accel_m_s2 * params.step_s);
    return out;
  };
  // Lane changes stay with the driver model: it adapts the speed to find a gap.
  if (!p.signal || v < params.min_speed_m_s || p.needs_lane_change) return drive_idm();

  const double d = std::max(p.distance_to_stop_line_m, 0.0);
  const double time_to_intersection = d / v;
  const double time_to_green = p.signal->time_to_green_s;
  const double green_end = time_to_green + p.signal->green_duration_s;
  if (time_to_intersection > green_end) return drive_idm();  // this green is out of reach
  // Arriving in green: never faster than d / T_G (not before the green starts), otherwise as
  // IDM drives. Already slower than that, it keeps arriving in green (lines 5-6); faster, it
  // glides down to d / T_G (lines 7-9).
  const double arrival_cap =
      time_to_green > 0.0 ? std::min(d / time_to_green, p.speed_limit_m_s) : p.speed_limit_m_s;
  out.mode = time_to_intersection >= time_to_green ? NominalMode::keep_speed : NominalMode::glide;
  out.target_speed_m_s = arrival_cap;
  const double toward_cap = (arrival_cap - v) / params.step_s;
  out.accel_m_s2 = limit_acceleration(std::min(toward_cap, idm_follow), v, params);
  return out;
}

}  // namespace eco::control
