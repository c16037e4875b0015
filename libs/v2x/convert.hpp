#pragma once
// Between the libraries' plain structs and the DDS messages of idl/. Copies are exact (doubles
// travel as doubles), so the deployment computes what the in-process evaluation computes; every
// message read from the network is validated here, and a bad one is refused with the reason.
#include <optional>
#include <string>
#include <vector>

#include "control/perception.hpp"
#include "idl/control.h"
#include "idl/sim.h"
#include "idl/v2x.h"
#include "spat/spat_frame.hpp"
#include "sumo/av_fleet.hpp"

namespace eco::v2x {

// Why a received message was refused; empty when it is fine.
using Rejection = std::optional<std::string>;

eco_msgs::v2x::Spat to_message(const spat::SpatFrame& frame);
Rejection from_message(const eco_msgs::v2x::Spat& message, spat::SpatFrame& frame);

eco_msgs::sim::SignalController to_message(const spat::ControllerState& state, std::uint64_t tick,
                                           double time_s);
Rejection from_message(const eco_msgs::sim::SignalController& message,
                       spat::ControllerState& state);

// One tick's perceptions of every AV, as one frame.
struct TickId {
  std::string simulation_id;
  std::string episode_id;
  std::uint64_t tick = 0;
  double time_s = 0.0;
};
eco_msgs::v2x::PerceptionFrame to_message(const std::vector<sumo::LocalPerception>& avs,
                                          const TickId& tick);
// One AV's perception out of a received frame.
Rejection from_message(const eco_msgs::v2x::Perception& message, sumo::LocalPerception& perception);

// A command is valid for `tick` when it is for that tick, finite and inside the limits.
Rejection check_command(const eco_msgs::control::ActuationCommand& command, std::uint64_t tick,
                        double max_accel_m_s2, double max_decel_m_s2);

}  // namespace eco::v2x
