#include "rl/observation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace eco::rl {
namespace {

// Scales: speeds by 15 m/s (the suite's top limit), distances by 250 m, times by 60 s; every
// feature is clipped so that an infinite time or an empty road stays a finite input.
constexpr double kSpeed = 15.0;
constexpr double kDistance = 250.0;
constexpr double kTime = 60.0;
constexpr double kAccel = 3.0;
constexpr double kClip = 2.0;

float scaled(double value, double scale) {
  if (std::isnan(value)) return 0.0F;
  return static_cast<float>(std::clamp(value / scale, -kClip, kClip));
}

float flag(bool b) { return b ? 1.0F : 0.0F; }

}  // namespace

void encode_observation(const control::Perception& p, const control::NominalAction& nominal,
                        std::span<float> out) {
  if (out.size() != static_cast<std::size_t>(kObservationSize)) {
    throw std::invalid_argument("observation buffer of " + std::to_string(out.size()) +
                                " floats, expected " + std::to_string(kObservationSize));
  }
  std::size_t i = 0;
  const auto put = [&](float v) { out[i++] = v; };
  put(scaled(p.speed_m_s, kSpeed));
  put(scaled(p.distance_to_stop_line_m, kDistance));
  put(scaled(p.accel_m_s2, kAccel));
  put(flag(p.needs_lane_change));
  put(scaled(p.lane_index, 2.0));
  for (const auto* n : {&p.leader, &p.follower, &p.left_leader, &p.left_follower, &p.right_leader,
                        &p.right_follower}) {
    // An absent neighbour reads as one far away at the ego's own speed.
    put(flag(n->has_value()));
    put(n->has_value() ? scaled((*n)->gap_m, kDistance) : static_cast<float>(kClip));
    put(scaled(n->has_value() ? (*n)->speed_m_s : p.speed_m_s, kSpeed));
  }
  const auto colour = p.signal ? std::optional(p.signal->colour) : std::nullopt;
  put(flag(colour == spat::LinkColour::green));
  put(flag(colour == spat::LinkColour::yellow));
  put(flag(colour == spat::LinkColour::red));
  put(flag(!colour));
  put(p.signal ? scaled(p.signal->time_to_change_s, kTime) : 0.0F);
  put(p.signal ? scaled(p.signal->time_to_green_s, kTime) : 0.0F);
  put(p.signal ? scaled(p.signal->green_duration_s, kTime) : 0.0F);
  put(scaled(p.lane_length_m, kDistance));
  put(scaled(p.speed_limit_m_s, kSpeed));
  put(p.cycle ? scaled(p.cycle->green_s, kTime) : 0.0F);
  put(p.cycle ? scaled(p.cycle->red_s, kTime) : 0.0F);
  put(p.cycle ? scaled(p.cycle->green_stages, 4.0) : 0.0F);
  put(scaled(nominal.accel_m_s2, kAccel));
  put(flag(nominal.mode == control::NominalMode::glide));
  put(flag(nominal.mode == control::NominalMode::idm));
}

}  // namespace eco::rl
