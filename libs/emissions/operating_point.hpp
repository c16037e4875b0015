#pragma once
// What the emission rate depends on besides the vehicle class: the weather of the run and the
// vehicle's motion, with the training envelope of NeuralMOVES that motion is clamped to.
#include <algorithm>

namespace eco::emissions {

// Weather of a run; one value for every vehicle, as in the paper's scenarios.
struct Ambient {
  double temperature_c = 20.0;
  double relative_humidity_pct = 50.0;
};

// Ranges accepted for ambient conditions in configuration and on the command line.
inline constexpr double kMinTemperatureC = -40.0;
inline constexpr double kMaxTemperatureC = 50.0;
inline constexpr double kMinHumidityPct = 0.0;
inline constexpr double kMaxHumidityPct = 100.0;

// The training envelope of NeuralMOVES. Outside it the network extrapolates freely (a tanh
// network goes flat or turns in ways MOVES never did), so the rates clamp speed, acceleration and
// grade to these bounds before evaluating; a vehicle braking at 7 m/s^2 is charged like one
// braking at 5 m/s^2.
inline constexpr double kMinSpeedMPerS = 0.0;
inline constexpr double kMaxSpeedMPerS = 35.0;
inline constexpr double kMinAccelMPerS2 = -5.0;
inline constexpr double kMaxAccelMPerS2 = 5.0;
inline constexpr double kMinGradePct = -25.0;
inline constexpr double kMaxGradePct = 25.0;

template <typename T>
T clamp_speed(T speed_m_per_s) {
  return std::clamp(speed_m_per_s, T(kMinSpeedMPerS), T(kMaxSpeedMPerS));
}
template <typename T>
T clamp_accel(T accel_m_per_s2) {
  return std::clamp(accel_m_per_s2, T(kMinAccelMPerS2), T(kMaxAccelMPerS2));
}
template <typename T>
T clamp_grade(T grade_pct) {
  return std::clamp(grade_pct, T(kMinGradePct), T(kMaxGradePct));
}

}  // namespace eco::emissions
