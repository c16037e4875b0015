#pragma once
// SPaT as a roadside unit broadcasts it (SAE J2735 in spirit): per signal group the current
// movement event and the next ones with their end times, encoded from the controller's plan and
// state, and decoded by a vehicle into the timing its controller needs. The in-process
// evaluation goes through the same encode and decode as the DDS deployment, so both see
// bit-identical timings.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "spat/signal_plan.hpp"

namespace eco::spat {

// J2735 MovementPhaseState values.
enum class MovementPhase : int {
  unavailable = 0,
  dark = 1,
  stop_then_proceed = 2,
  stop_and_remain = 3,
  pre_movement = 4,
  permissive_movement_allowed = 5,
  protected_movement_allowed = 6,
  permissive_clearance = 7,
  protected_clearance = 8,
  caution_conflicting_traffic = 9,
};

MovementPhase movement_phase(char sumo_state);
LinkColour colour_of(MovementPhase phase);

struct MovementEvent {
  MovementPhase phase = MovementPhase::unavailable;
  double min_end_s = 0.0;  // absolute simulation time
  double max_end_s = 0.0;
  double likely_end_s = 0.0;
  double confidence = 1.0;
};

struct MovementState {
  int signal_group = 0;               // the controller's link index
  std::vector<MovementEvent> events;  // current first, then the rest of at least one cycle
};

struct SpatFrame {
  std::string intersection_id;
  std::uint64_t tick = 0;
  double timestamp_s = 0.0;
  std::vector<MovementState> movements;
};

// Where a fixed-time controller stands.
struct ControllerState {
  std::string intersection_id;
  SignalPlan plan;
  std::size_t phase = 0;
  double next_switch_s = 0.0;  // absolute time the current phase ends
};

SpatFrame encode_spat(const ControllerState& controller, std::uint64_t tick, double now_s);

// The timing of one signal group as of `now_s`; throws std::out_of_range for a group the frame
// lacks. A group that never turns green within the frame gets infinite times.
MovementTiming decode_timing(const SpatFrame& frame, int signal_group, double now_s);

// The cycle of one signal group as the frame describes it: what a learned policy is told about
// its signal's programme (the paper's context: green time, red time, phase count).
struct CycleContext {
  double cycle_s = 0.0;
  double green_s = 0.0;  // green per cycle
  double red_s = 0.0;    // red per cycle, clearance (yellow) excluded
  // Distinct green starts per cycle over every signal group of the intersection: its number of
  // stages, 2 for a plain two-phase crossing, more with protected turns.
  int green_stages = 0;
};

// None when the frame does not show the group through a whole cycle (a group that never
// changes, or a frame cut short); throws std::out_of_range for a group the frame lacks.
std::optional<CycleContext> decode_cycle(const SpatFrame& frame, int signal_group);

}  // namespace eco::spat
