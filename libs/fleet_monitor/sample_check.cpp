#include "fleet_monitor/sample_check.hpp"

#include <cmath>

namespace eco::fleet_monitor {
namespace {

bool within(double x, double low, double high) { return std::isfinite(x) && x >= low && x <= high; }

}  // namespace

std::optional<std::string> check(const VehicleSample& s) {
  if (s.vehicle_id.empty()) return "vehicle state without vehicle_id";
  if (s.lane_id.empty()) return "vehicle state without lane_id";
  if (s.tick > kMaxTick) return "vehicle state with an absurd tick";
  if (!within(s.time_s, 0.0, kMaxTime_s)) return "vehicle state with a non-finite or absurd time_s";
  if (!std::isfinite(s.speed_m_s)) return "vehicle state with a non-finite speed";
  if (s.speed_m_s < 0.0) return "vehicle state with a negative speed";
  if (s.speed_m_s > kMaxSpeed_m_s) return "vehicle state with an absurd speed";
  if (!within(s.accel_m_s2, -kMaxAbsAccel_m_s2, kMaxAbsAccel_m_s2)) {
    return "vehicle state with a non-finite or absurd acceleration";
  }
  if (!within(s.sumo_co2_mg_per_s, 0.0, kMaxSumoCo2_mg_per_s)) {
    return "vehicle state with a non-finite, negative or absurd SUMO CO2 rate";
  }
  if (!within(s.lane_position_m, -kMaxCoordinate_m, kMaxCoordinate_m) ||
      !within(s.x_m, -kMaxCoordinate_m, kMaxCoordinate_m) ||
      !within(s.y_m, -kMaxCoordinate_m, kMaxCoordinate_m)) {
    return "vehicle state with a non-finite or absurd position";
  }
  return std::nullopt;
}

std::optional<std::string> check(const TickClock& c) {
  if (c.episode_id.empty()) return "clock without episode_id";
  if (c.tick > kMaxTick) return "clock with an absurd tick";
  if (!within(c.time_s, 0.0, kMaxTime_s)) return "clock with a non-finite or absurd time_s";
  if (!std::isfinite(c.step_s) || c.step_s <= 0.0 || c.step_s > kMaxStep_s) {
    return "clock with a step_s outside (0, 60] s";
  }
  return std::nullopt;
}

std::optional<std::string> check(const EpisodeNotice& e) {
  if (e.episode_id.empty()) return "episode event without episode_id";
  if (e.tick > kMaxTick) return "episode event with an absurd tick";
  if (!within(e.time_s, 0.0, kMaxTime_s)) return "episode event with a non-finite or absurd time_s";
  return std::nullopt;
}

}  // namespace eco::fleet_monitor
