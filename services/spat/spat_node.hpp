#pragma once
// The roadside unit: turns each signal controller's state and timing plan into SPaT, with
// optional delay, loss and timing noise for robustness experiments.
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <string>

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

 private:
  // One controller state in, its SPaT frame out (none when the impairments drop or delay it).
  void broadcast(const eco_msgs::sim::SignalController& message);

  SpatConfig config_;
  std::mutex mutex_;  // over channel_ and rejected_, should DDS deliver from two threads
  spat::ImpairedChannel channel_;
  long rejected_ = 0;
  // Per intersection, the last signal state and the SPaT it gave (none: dropped or delayed).
  struct Answer {
    eco_msgs::sim::SignalController state;
    std::optional<eco_msgs::v2x::Spat> spat;
  };
  std::map<std::string, Answer> last_answer_;
  dds::Participant participant_;
  dds::Writer<eco_msgs::v2x::Spat, eco_msgs::v2x::SpatPubSubType> spat_;
  // Last: its handler uses every member above, and it goes first when the node does.
  dds::Reader<eco_msgs::sim::SignalController, eco_msgs::sim::SignalControllerPubSubType> states_;
};

}  // namespace eco::spat_service
