#include "sumo/policy_controller.hpp"

#include <libsumo/libsumo.h>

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

PolicyController::PolicyController(control::Policy& policy, std::string av_type, double step_s)
    : policy_(policy), fleet_(std::move(av_type), step_s) {}

void PolicyController::before_step(double /*time_s*/) {
  if (!lights_loaded_) {
    lights_.load();
    lights_loaded_ = true;
  }
  const auto ids = fleet_.controllable();
  if (ids.empty()) return;
  const auto spat = lights_.spat(tick_++);
  const double now = libsumo::Simulation::getTime();
  for (const auto& id : ids) {
    const control::Perception p = perceive_with_spat(id, spat, now);
    fleet_.apply(id, p.speed_m_s, policy_.acceleration(p));
    ++commands_;
  }
}

}  // namespace eco::sumo
