#include "spat_node.hpp"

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
  c.impairments = spat::read_impairments(root.section_or_empty("impairments"));
  root.reject_unknown_keys();
  return c;
}

SpatNode::SpatNode(const SpatConfig& config)
    : config_(config),
      channel_(config.impairments),
      participant_(config.dds),
      states_(participant_, dds::topics::kSignalController),
      spat_(participant_, dds::topics::kSpat) {}

std::optional<spat::SpatFrame> SpatNode::process(const spat::ControllerState& state,
                                                 std::uint64_t tick, double time_s) {
  return channel_.pass(spat::encode_spat(state, tick, time_s), tick);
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
