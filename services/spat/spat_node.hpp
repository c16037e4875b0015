#pragma once
// The roadside unit: turns each signal controller's state and timing plan into SPaT, with
// optional delay, loss and timing noise for robustness experiments.
#include <cstdint>
#include <filesystem>
#include <optional>

#include "dds/participant.hpp"
#include "idl/simPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
#include "spat/impairments.hpp"
#include "spat/spat_frame.hpp"

namespace eco::spat_service {

struct SpatConfig {
  dds::ParticipantOptions dds;
  spat::Impairments impairments;
};

SpatConfig load_spat_config(const std::filesystem::path& file);

class SpatNode {
 public:
  explicit SpatNode(const SpatConfig& config);
  // Serves until stop is requested.
  void run(const std::filesystem::path& health_file);

  // One controller state in, the SPaT frame to broadcast out (none when dropped or delayed).
  std::optional<spat::SpatFrame> process(const spat::ControllerState& state, std::uint64_t tick,
                                         double time_s);

 private:
  SpatConfig config_;
  spat::ImpairedChannel channel_;
  dds::Participant participant_;
  dds::Reader<eco_msgs::sim::SignalController, eco_msgs::sim::SignalControllerPubSubType> states_;
  dds::Writer<eco_msgs::v2x::Spat, eco_msgs::v2x::SpatPubSubType> spat_;
  long rejected_ = 0;
};

}  // namespace eco::spat_service
