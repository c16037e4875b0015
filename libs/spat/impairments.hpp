#pragma once
// What a roadside unit's SPaT link can do wrong, for robustness experiments: deliver the
// controller's state some ticks late, lose messages, and add noise to the predicted end times.
// eco-spat applies it to what it publishes over DDS; the in-process evaluation applies the same
// channel to its own SPaT join, so both paths are impaired alike.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "common/rng.hpp"
#include "config/yaml_section.hpp"
#include "spat/spat_frame.hpp"

namespace eco::spat {

struct Impairments {
  int delay_ticks = 0;
  double drop_probability = 0.0;
  double timing_noise_s = 0.0;
  std::uint64_t seed = 1;
  bool active() const { return delay_ticks > 0 || drop_probability > 0.0 || timing_noise_s > 0.0; }
};

// The keys delay_ticks, drop_probability, timing_noise_s and seed of one mapping (all optional).
Impairments read_impairments(const config::Section& section);

// One sender's channel: each frame in, the frame that leaves now out (none when it is lost or
// still held back by the delay).
class ImpairedChannel {
 public:
  explicit ImpairedChannel(const Impairments& impairments);
  std::optional<SpatFrame> pass(SpatFrame frame, std::uint64_t tick);

 private:
  Impairments impairments_;
  Rng rng_;
  std::deque<SpatFrame> delayed_;
};

// A receiver of every intersection's SPaT through impaired channels: it keeps the last frame
// that got through per intersection, as a vehicle keeps the last message it heard.
class ImpairedReceiver {
 public:
  explicit ImpairedReceiver(const Impairments& impairments) : impairments_(impairments) {}
  void broadcast(const std::map<std::string, SpatFrame>& sent, std::uint64_t tick);
  const std::map<std::string, SpatFrame>& received() const { return received_; }

 private:
  Impairments impairments_;
  std::map<std::string, ImpairedChannel> channels_;
  std::map<std::string, SpatFrame> received_;
};

}  // namespace eco::spat
