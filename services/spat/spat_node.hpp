#pragma once
// The roadside unit: turns each signal controller's state and timing plan into SPaT, with
// optional delay, loss and timing noise for robustness experiments.
#include <cstdint>
#include <deque>
#include <filesystem>
#include <optional>

#include "common/rng.hpp"
#include "dds/participant.hpp"
#include "idl/simPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
#include "spat/spat_frame.hpp"

namespace eco::spat_service {

struct Impairments {
  int delay_ticks = 0;
  double drop_probability = 0.0;
  double timing_noise_s = 0.0;
  std::uint64_t seed = 1;
};

struct SpatConfig {
  dds::ParticipantOptions dds;
  Impairments impairments;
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
  Rng rng_;
  std::deque<spat::SpatFrame> delayed_;
  dds::Participant participant_;
  dds::Reader<eco_msgs::sim::SignalController, eco_msgs::sim::SignalControllerPubSubType> states_;
  dds::Writer<eco_msgs::v2x::Spat, eco_msgs::v2x::SpatPubSubType> spat_;
  long rejected_ = 0;
};

}  // namespace eco::spat_service
