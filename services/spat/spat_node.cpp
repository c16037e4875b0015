#include "spat_node.hpp"

#include <cmath>
#include <iostream>

#include "dds/topics.hpp"
#include "service/runtime.hpp"
#include "service/service_config.hpp"
#include "v2x/convert.hpp"

namespace eco::spat_service {

SpatConfig load_spat_config(const std::filesystem::path& file) {
  const config::Section root = config::load_file(file);
  SpatConfig c;
  c.dds = service::read_dds_options(root, "eco-spat");
  const config::Section imp = root.section_or_empty("impairments");
  c.impairments.delay_ticks = static_cast<int>(imp.integer_or("delay_ticks", {0, 1000}, 0));
  c.impairments.drop_probability = imp.number_or("drop_probability", {0, 1}, 0.0);
  c.impairments.timing_noise_s = imp.number_or("timing_noise_s", {0, 60}, 0.0);
  c.impairments.seed = static_cast<std::uint64_t>(imp.integer_or("seed", {0, 1e15}, 1));
  imp.reject_unknown_keys();
  root.reject_unknown_keys();
  return c;
}

SpatNode::SpatNode(const SpatConfig& config)
    : config_(config),
      rng_(config.impairments.seed),
      participant_(config.dds),
      states_(participant_, dds::topics::kSignalController),
      spat_(participant_, dds::topics::kSpat) {}

std::optional<spat::SpatFrame> SpatNode::process(const spat::ControllerState& state,
                                                 std::uint64_t tick, double time_s) {
  spat::SpatFrame frame = spat::encode_spat(state, tick, time_s);
  const Impairments& imp = config_.impairments;
  if (imp.timing_noise_s > 0.0) {
    for (auto& m : frame.movements) {
      for (auto& e : m.events) {
        // Box-Muller from the seeded stream: reproducible noise.
        const double u1 = 1.0 - rng_.uniform01(), u2 = rng_.uniform01();
        const double n = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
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
  spat::SpatFrame out = std::move(delayed_.front());
  delayed_.pop_front();
  // The message leaves now but describes the controller as it was.
  out.tick = tick;
  return out;
}

void SpatNode::run(const std::filesystem::path& health_file) {
  service::HealthFile health(health_file);
  while (!service::stop_requested()) {
    health.beat();
    if (!states_.wait(std::chrono::milliseconds(200))) continue;
    for (const auto& message : states_.take()) {
      spat::ControllerState state;
      if (const auto why = v2x::from_message(message, state)) {
        if (rejected_++ % 100 == 0)
          std::cerr << "eco-spat: refused a controller state: " << *why << "\n";
        continue;
      }
      if (auto frame = process(state, message.tick(), message.time_s())) {
        spat_.write(v2x::to_message(*frame));
      }
    }
  }
}

}  // namespace eco::spat_service
