#pragma once
// Plausibility checks of what arrives over DDS. A sample that fails one is rejected whole (a
// state with one absurd field cannot be trusted in the others) and counted; it never reaches
// the totals or the trips.
#include <optional>
#include <string>

#include "fleet_monitor/telemetry.hpp"

namespace eco::fleet_monitor {

// Bounds beyond any road vehicle in a SUMO network: wide enough never to reject a real state,
// tight enough to catch garbage (uninitialised memory, unit mix-ups, corrupted samples).
inline constexpr double kMaxSpeed_m_s = 70.0;          // 252 km/h
inline constexpr double kMaxAbsAccel_m_s2 = 20.0;      // twice SUMO's emergency braking
inline constexpr double kMaxSumoCo2_mg_per_s = 1.0e6;  // 1 kg/s; a loaded truck emits ~0.1
inline constexpr double kMaxTime_s = 1.0e8;            // three years of simulated time
inline constexpr double kMaxCoordinate_m = 1.0e7;      // network coordinates, lane positions
inline constexpr double kMaxStep_s = 60.0;
inline constexpr std::uint64_t kMaxTick = 1'000'000'000'000ULL;

// Why the sample is not acceptable, or nothing when it is. The reasons are short and fixed
// (no values in them) so that they can key the rejection counters.
std::optional<std::string> check(const VehicleSample& state);
std::optional<std::string> check(const TickClock& clock);
std::optional<std::string> check(const EpisodeNotice& event);

}  // namespace eco::fleet_monitor
