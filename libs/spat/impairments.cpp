#include "spat/impairments.hpp"

#include <cmath>
#include <numbers>

namespace eco::spat {

Impairments read_impairments(const config::Section& s) {
  Impairments i;
  i.delay_ticks = static_cast<int>(s.integer_or("delay_ticks", {0, 1000}, 0));
  i.drop_probability = s.number_or("drop_probability", {0, 1}, 0.0);
  i.timing_noise_s = s.number_or("timing_noise_s", {0, 60}, 0.0);
  i.seed = static_cast<std::uint64_t>(s.integer_or("seed", {0, 1e15}, 1));
  s.reject_unknown_keys();
  return i;
}

ImpairedChannel::ImpairedChannel(const Impairments& impairments)
    : impairments_(impairments), rng_(impairments.seed) {}

std::optional<SpatFrame> ImpairedChannel::pass(SpatFrame frame, std::uint64_t tick) {
  const Impairments& imp = impairments_;
  if (imp.timing_noise_s > 0.0) {
    for (auto& m : frame.movements) {
      for (auto& e : m.events) {
        // Box-Muller from the seeded stream: reproducible noise.
        const double u1 = 1.0 - rng_.uniform01(), u2 = rng_.uniform01();
        const double n = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
        e.likely_end_s += imp.timing_noise_s * n;
        e.min_end_s = std::min(e.min_end_s, e.likely_end_s);
        e.max_end_s = std::max(e.max_end_s, e.likely_end_s);
        e.confidence = 0.68;
      }
    }
  }
  if (imp.drop_probability > 0.0 && rng_.bernoulli(imp.drop_probability)) return std::nullopt;
  if (imp.delay_ticks == 0) return frame;
  delayed_.push_back(std::move(frame));
  if (static_cast<int>(delayed_.size()) <= imp.delay_ticks) return std::nullopt;
  SpatFrame out = std::move(delayed_.front());
  delayed_.pop_front();
  // The message leaves now but describes the controller as it was.
  out.tick = tick;
  return out;
}

void ImpairedReceiver::broadcast(const std::map<std::string, SpatFrame>& sent, std::uint64_t tick) {
  for (const auto& [id, frame] : sent) {
    // Each intersection's channel has its own stream, so adding an intersection does not change
    // what another one's vehicles hear.
    auto channel = channels_.find(id);
    if (channel == channels_.end()) {
      Impairments own = impairments_;
      own.seed = derive_seed(impairments_.seed, "spat-channel:" + id);
      channel = channels_.emplace(id, ImpairedChannel(own)).first;
    }
    if (auto out = channel->second.pass(frame, tick)) received_[id] = std::move(*out);
  }
}

}  // namespace eco::spat
