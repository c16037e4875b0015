#include "sumo/policy_controller.hpp"

#include "sumo/sumo_api.hpp"

namespace eco::sumo {

control::Perception perceive_with_spat(const std::string& id,
                                       const std::map<std::string, spat::SpatFrame>& spat,
                                       double now_s) {
  LocalPerception local = perceive(id);
  const auto frame = spat.find(local.intersection_id);
  if (frame != spat.end()) {
    control::join_spat(local.perception, frame->second, local.signal_group, now_s);
  }
  return local.perception;
}

PolicyController::PolicyController(control::Policy& policy, std::string av_type, double step_s,
                                   control::SafeFollowing safety,
                                   std::optional<control::ControlNoise> noise,
                                   std::optional<spat::ImpairedReceiver> spat_link)
    : policy_(policy),
      fleet_(std::move(av_type), step_s, safety),
      spat_link_(std::move(spat_link)) {
  if (noise) fleet_.set_control_noise(std::move(*noise));
}

void PolicyController::before_step(double /*time_s*/) {
  if (!lights_loaded_) {
    lights_.load();
    lights_loaded_ = true;
  }
  const auto ids = fleet_.controllable();
  // Through an impaired link every step's SPaT is sent, AVs or not, so that a delay of k ticks
  // is k steps of simulated time and a lost frame leaves the previous one in the AVs' hands.
  if (spat_link_) spat_link_->broadcast(lights_.spat(step_), step_);
  ++step_;
  if (ids.empty()) return;
  const auto spat = spat_link_ ? spat_link_->received() : lights_.spat(tick_++);
  const double now = api().simulation.getTime();
  for (const auto& id : ids) {
    // A command would have no consequence: nothing to decide.
    if (fleet_.ignores_commands(id)) {
      fleet_.apply(id, {}, std::nullopt);
      continue;
    }
    const control::Perception p = perceive_with_spat(id, spat, now);
    fleet_.apply(id, p, policy_.acceleration(p));
    ++commands_;
  }
}

}  // namespace eco::sumo
