#include "control/idm.hpp"

#include <algorithm>
#include <cmath>

namespace eco::control {

double idm_acceleration(const IdmParams& p, double v, double v0,
                        const std::optional<Obstacle>& ahead) {
  const double free_road = 1.0 - std::pow(std::max(v, 0.0) / std::max(v0, 0.1), p.delta);
  double interaction = 0.0;
  if (ahead) {
    const double dv = v - ahead->speed_m_s;
    const double desired_gap =
        p.min_gap_m +
        std::max(0.0, v * p.time_headway_s +
                          v * dv / (2.0 * std::sqrt(p.max_accel_m_s2 * p.comfort_decel_m_s2)));
    const double gap = std::max(ahead->gap_m, 0.01);  // touching: brake as hard as IDM asks
    interaction = (desired_gap / gap) * (desired_gap / gap);
  }
  return p.max_accel_m_s2 * (free_road - interaction);
}

double idm_step_acceleration(const IdmParams& p, double speed, double v0,
                             const std::optional<Obstacle>& ahead, double step_s) {
  const int n = std::max(1, p.substeps);
  const double h = step_s / n;
  double v = speed;
  std::optional<Obstacle> obstacle = ahead;
  for (int i = 0; i < n; ++i) {
    v = std::max(0.0, v + h * idm_acceleration(p, v, v0, obstacle));
    if (obstacle) obstacle->gap_m -= std::max(0.0, (v - obstacle->speed_m_s) * h);
  }
  return (v - speed) / step_s;
}

}  // namespace eco::control
