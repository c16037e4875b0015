#include "spat_node.hpp"

#include <iostream>
#include <thread>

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
      spat_(participant_, dds::topics::kSpat),
      states_(participant_, dds::topics::kSignalController,
              [this](const eco_msgs::sim::SignalController& m) { broadcast(m); }) {}

// On DDS's receive thread: the SPaT of a tick goes out the moment its signal states arrive, the
// hop on the control loop's path that matters most (the policies wait for it).
void SpatNode::broadcast(const eco_msgs::sim::SignalController& message) {
  std::lock_guard lock(mutex_);
  const auto last = last_answer_.find(message.intersection_id());
  if (last != last_answer_.end() && last->second.state == message) {
    // The simulator sent its tick again (eco-simulator's resend_ms): the same SPaT once more,
    // without a second pass through the impairments, whose random draws stay those of a run
    // without the repeat.
    if (last->second.spat) spat_.write(*last->second.spat);
    return;
  }
  spat::ControllerState state;
  if (const auto why = v2x::from_message(message, state)) {
    if (rejected_++ % 100 == 0)
      std::cerr << "eco-spat: refused a controller state: " << *why << "\n";
    return;
  }
  Answer& answer = last_answer_[message.intersection_id()] = Answer{message, std::nullopt};
  if (auto frame = channel_.pass(spat::encode_spat(state, message.tick(), message.time_s()),
                                 message.tick())) {
    answer.spat = v2x::to_message(*frame);
    spat_.write(*answer.spat);
  }
}

void SpatNode::run(const std::filesystem::path& health_file) {
  service::HealthFile health(health_file);
  while (!service::stop_requested()) {
    health.beat();
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

}  // namespace eco::spat_service
