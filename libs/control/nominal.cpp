#include "control/nominal.hpp"

#include <algorithm>
#include <cmath>

namespace eco::control {
namespace {
// How many cycles ahead a reachable green is looked for: a vehicle slower than that is as good
// as queued.
constexpr int kMaxCyclesAhead = 3;
}  // namespace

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
  // Every mode ends in one acceleration within the limits and the speed it leads to.
  const auto act = [&](NominalMode mode, double accel) {
    NominalAction out;
    out.mode = mode;
    out.accel_m_s2 = limit_acceleration(accel, v, params);
    out.target_speed_m_s = std::max(0.0, v + out.accel_m_s2 * params.step_s);
    return out;
  };
  const auto drive_idm = [&] {
    double a = idm_follow;
    if (p.signal && p.signal->colour != spat::LinkColour::green) {
      a = std::min(a,
                   idm_step_acceleration(params.idm, v, p.speed_limit_m_s,
                                         Obstacle{p.distance_to_stop_line_m, 0.0}, params.step_s));
    }
    return act(NominalMode::idm, a);
  };
  // Lane changes stay with the driver model: it adapts the speed to find a gap.
  if (!p.signal || v < params.min_speed_m_s || p.needs_lane_change) return drive_idm();

  const double d = std::max(p.distance_to_stop_line_m, 0.0);
  const double time_to_intersection = d / v;
  double time_to_green = p.signal->time_to_green_s;
  double green_end = time_to_green + p.signal->green_duration_s;
  if (params.reachable_green && p.cycle && p.cycle->cycle_s > p.cycle->green_s) {
    // A green out of reach: the next one starts a cycle's non-green after it ends.
    for (int later = 0; later < kMaxCyclesAhead && time_to_intersection > green_end; ++later) {
      time_to_green = green_end + (p.cycle->cycle_s - p.cycle->green_s);
      green_end = time_to_green + p.cycle->green_s;
    }
  }
  if (time_to_intersection > green_end) return drive_idm();  // this green is out of reach
  // Arrives in green as it drives (lines 5-6).
  if (time_to_intersection >= time_to_green) return act(NominalMode::keep_speed, idm_follow);
  // Would arrive before the green (lines 7-9): glide, unless the glide ends too slow.
  const double arrival_speed = 2.0 * d / time_to_green - v;
  if (arrival_speed < params.min_arrival_speed_m_s) return drive_idm();
  const double glide = 2.0 * (d - v * time_to_green) / (time_to_green * time_to_green);
  return act(NominalMode::glide, std::min(glide, idm_follow));
}

bool nominal_commands(const NominalAction& action, const Perception& p,
                      const NominalParams& params) {
  if (action.mode != NominalMode::idm) return true;
  // A vehicle just ahead on a neighbouring lane may have to merge in front: SUMO's driver model
  // makes room for it (a commanded AV does not), so it keeps the AV then.
  const auto clear = [&](const std::optional<Neighbour>& n) {
    return !n || n->gap_m > params.merge_watch_m;
  };
  return params.commands_moving_idm && p.signal && !p.needs_lane_change &&
         p.speed_m_s >= params.min_speed_m_s && clear(p.left_leader) && clear(p.right_leader);
}

}  // namespace eco::control
