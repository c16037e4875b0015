#include "sumo/traffic_lights.hpp"

#include <libsumo/libsumo.h>

namespace eco::sumo {

void TrafficLights::load() {
  using libsumo::TrafficLight;
  plans_.clear();
  for (const auto& id : TrafficLight::getIDList()) {
    const std::string program = TrafficLight::getProgram(id);
    spat::SignalPlan plan;
    for (const auto& logic : TrafficLight::getAllProgramLogics(id)) {
      if (logic.programID != program) continue;
      for (const auto& phase : logic.phases) plan.phases.push_back({phase->duration, phase->state});
    }
    plans_[id] = std::move(plan);
  }
}

std::map<std::string, spat::ControllerState> TrafficLights::states() const {
  using libsumo::TrafficLight;
  std::map<std::string, spat::ControllerState> out;
  for (const auto& [id, plan] : plans_) {
    out[id] = {id, plan, static_cast<std::size_t>(TrafficLight::getPhase(id)),
               TrafficLight::getNextSwitch(id)};
  }
  return out;
}

std::map<std::string, spat::SpatFrame> TrafficLights::spat(std::uint64_t tick) const {
  const double now = libsumo::Simulation::getTime();
  std::map<std::string, spat::SpatFrame> out;
  for (const auto& [id, state] : states()) out[id] = spat::encode_spat(state, tick, now);
  return out;
}

}  // namespace eco::sumo
