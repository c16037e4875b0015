#pragma once
// What the monitor reads from the deployment, as plain values: vehicle states, the simulator's
// clock and episode events. The DDS types convert to these at the edge (dds_convert), so that
// everything between the readers and the writers can be tested without DDS.
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace eco::fleet_monitor {

// Wall time: timeouts (silence, grace periods, report period) are measured on it, never on the
// simulation's clock, which may run at any speed or stop.
using WallClock = std::chrono::steady_clock;
using WallTime = WallClock::time_point;

enum class VehicleKind { human, av };
std::string_view to_string(VehicleKind kind);

// One BSM-like state of a vehicle: where it is during the step that starts at time_s.
struct VehicleSample {
  std::string vehicle_id;
  std::uint64_t tick = 0;
  double time_s = 0.0;
  std::string vehicle_type;  // SUMO vType id: selects the NeuralMOVES class
  bool is_av = false;
  std::string lane_id;
  double lane_position_m = 0.0;
  double speed_m_s = 0.0;
  double accel_m_s2 = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double sumo_co2_mg_per_s = 0.0;
};

// Closes a tick: every state of the tick was published before it.
struct TickClock {
  std::string simulation_id;
  std::string episode_id;
  std::uint64_t tick = 0;
  double time_s = 0.0;
  double step_s = 0.0;
  std::uint32_t vehicle_states = 0;  // written for the tick; 0: not said
};

enum class EpisodeEventKind { started, finished, aborted };

struct EpisodeNotice {
  std::string episode_id;
  EpisodeEventKind kind = EpisodeEventKind::started;
  std::string scenario_id;
  long seed = 0;
  std::uint64_t tick = 0;
  double time_s = 0.0;
};

// The simulated step a tick covers: [time_s, time_s + step_s).
struct Tick {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  double step_s = 0.0;
};

// One vehicle during one tick, with its evaluated emission rates: the unit every total and trip
// is integrated from (rate × step_s).
struct VehicleStep {
  std::string vehicle_id;
  std::string vehicle_type;
  VehicleKind kind = VehicleKind::human;
  std::string approach;  // approach_of(lane_id)
  double speed_m_s = 0.0;
  double co2_g_per_s = 0.0;       // NeuralMOVES
  double sumo_co2_g_per_s = 0.0;  // SUMO's HBEFA3
};

}  // namespace eco::fleet_monitor
