#include "sumo/traffic_lights.hpp"

#include "sumo/sumo_api.hpp"

namespace eco::sumo {

void TrafficLights::load() {
  const auto& lights = api().trafficlight;
  plans_.clear();
  for (const auto& id : lights.getIDList()) {
    const std::string program = lights.getProgram(id);
    spat::SignalPlan plan;
    for (const auto& logic : lights.getAllProgramLogics(id)) {
      if (logic.programID != program) continue;
      for (const auto& phase : logic.phases) plan.phases.push_back({phase->duration, phase->state});
    }
    plans_[id] = std::move(plan);
  }
}

std::map<std::string, spat::ControllerState> TrafficLights::states() const {
  const auto& lights = api().trafficlight;
  std::map<std::string, spat::ControllerState> out;
  for (const auto& [id, plan] : plans_) {
    out[id] = {id, plan, static_cast<std::size_t>(lights.getPhase(id)), lights.getNextSwitch(id)};
  }
  return out;
}

std::map<std::string, spat::SpatFrame> TrafficLights::spat(std::uint64_t tick) const {
  const double now = api().simulation.getTime();
  std::map<std::string, spat::SpatFrame> out;
  for (const auto& [id, state] : states()) out[id] = spat::encode_spat(state, tick, now);
  return out;
}

}  // namespace eco::sumo
