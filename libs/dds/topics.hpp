#pragma once
// Every DDS topic of the deployment. Each topic's QoS is the data_writer / data_reader profile
// of the same name in configs/dds/*.xml, so it is written down once, there.
namespace eco::dds::topics {

inline constexpr const char* kSpat = "eco/v2x/spat";
inline constexpr const char* kMap = "eco/v2x/map";
inline constexpr const char* kVehicleState = "eco/v2x/vehicle_state";
inline constexpr const char* kPerception = "eco/v2x/perception";
inline constexpr const char* kCommand = "eco/control/command";
inline constexpr const char* kClock = "eco/sim/clock";
inline constexpr const char* kSignalController = "eco/sim/signal_controller";
inline constexpr const char* kEpisode = "eco/sim/episode";
inline constexpr const char* kEmissionReport = "eco/fleet/emission_report";
inline constexpr const char* kTrip = "eco/fleet/trip";
inline constexpr const char* kPolicyWeights = "eco/train/weights";
inline constexpr const char* kRolloutTask = "eco/train/task";
inline constexpr const char* kRolloutChunk = "eco/train/rollout";
inline constexpr const char* kWorkerStatus = "eco/train/worker_status";

}  // namespace eco::dds::topics
