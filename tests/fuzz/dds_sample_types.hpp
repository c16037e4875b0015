#pragma once
// The sample types the deployment's services take off the network, in the order of the fuzz
// input's first byte, the emission monitor's record kinds, and the CDR serialisation both the
// fuzzers and their seed maker use.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "dds/checked_type.hpp"
#include "idl/controlPubSubTypes.h"
#include "idl/simPubSubTypes.h"
#include "idl/trainingPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"

namespace eco::fuzz {

enum class SampleKind : std::uint8_t {
  kSpat,
  kSignalController,
  kPerceptionFrame,
  kCommandBatch,
  kPolicyWeights,
  kRolloutTask,
  kRolloutChunk,
  kCount
};

// The records of fuzz_monitor_samples' input, by its kind byte.
enum class MonitorRecord : std::uint8_t { kEpisodeEvent, kClock, kVehicleState, kWallStep, kCount };

template <typename PubSubType, typename T>
std::string serialize(const T& sample) {
  PubSubType type;
  T copy = sample;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) return {};
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

// False when the bytes are not a sample of the type (Fast DDS drops such a sample): the type
// support the services register (dds/checked_type.hpp), so that what escapes here escapes there.
template <typename PubSubType, typename T>
bool deserialize(const std::uint8_t* data, std::size_t size, T& sample) {
  eco::dds::CheckedType<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  return type.deserialize(&payload, &sample);
}

}  // namespace eco::fuzz
