#pragma once
// The edge between the generated DDS types and the monitor's plain values.
#include <optional>
#include <string>

#include "fleet_monitor/fleet_monitor.hpp"
#include "fleet_monitor/service_health.hpp"
#include "idl/fleet.h"
#include "idl/sim.h"
#include "idl/v2x.h"

namespace eco::fleet_monitor {

VehicleSample from_dds(const eco_msgs::v2x::VehicleState& state);
TickClock from_dds(const eco_msgs::sim::Clock& clock);
LockstepCounts lockstep_of(const eco_msgs::sim::Clock& clock);
// Nothing for an event kind outside the enumeration (a corrupt or newer sample).
std::optional<EpisodeNotice> from_dds(const eco_msgs::sim::EpisodeEvent& event);

eco_msgs::fleet::EmissionReport to_report(const MonitorSnapshot& snapshot,
                                          const std::string& monitor_id, bool final_report,
                                          bool simulator_matched);
eco_msgs::fleet::TripRecord to_trip_record(const Trip& trip, const std::string& scenario_id);

}  // namespace eco::fleet_monitor
