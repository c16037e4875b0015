#include "sumo/safety_monitor.hpp"

#include <stdexcept>

#include "sumo/sumo_api.hpp"

namespace eco::sumo {
namespace {

bool red(char state) { return state == 'r' || state == 'R'; }

}  // namespace

SafetyMonitor::SafetyMonitor(double emergency_decel_m_s2)
    : emergency_decel_m_s2_(emergency_decel_m_s2) {
  if (!(emergency_decel_m_s2 > 0.0)) {
    throw std::invalid_argument("the emergency deceleration limit must be positive");
  }
}

void SafetyMonitor::load() {
  const auto& lights = api().trafficlight;
  links_.clear();
  states_.clear();
  for (const auto& tls : lights.getIDList()) {
    states_.emplace_back(tls, lights.getRedYellowGreenState(tls));
    const auto controlled = lights.getControlledLinks(tls);
    for (std::size_t i = 0; i < controlled.size(); ++i) {
      for (const auto& link : controlled[i]) {
        links_.push_back({tls, i, link.fromLane, link.viaLane, link.toLane, {}, false});
      }
    }
  }
}

bool SafetyMonitor::is_red(const std::string& tls, std::size_t index) const {
  for (const auto& [id, state] : states_) {
    if (id == tls) return index < state.size() && red(state[index]);
  }
  return false;
}

void SafetyMonitor::before_step() {
  for (Link& link : links_) {
    link.red_before = is_red(link.tls, link.index);
    link.approaching.clear();
    if (link.red_before) link.approaching = api().lane.getLastStepVehicleIDs(link.from_lane);
  }
}

void SafetyMonitor::after_step() {
  const auto& vehicle = api().vehicle;
  for (auto& [tls, state] : states_) state = api().trafficlight.getRedYellowGreenState(tls);
  for (const Link& link : links_) {
    if (!link.red_before || !is_red(link.tls, link.index)) continue;
    for (const auto& id : link.approaching) {
      std::string lane;
      try {
        lane = vehicle.getLaneID(id);
      } catch (const libsumo::TraCIException&) {
        continue;  // left the network within the step
      }
      if (lane == link.via_lane || lane == link.to_lane) ++counts_.red_light_violations;
    }
  }
  std::unordered_set<std::string> braking;
  for (const auto& id : vehicle.getIDList()) {
    if (vehicle.getAcceleration(id) >= -emergency_decel_m_s2_) continue;
    if (!braking_.contains(id)) ++counts_.emergency_brakes;
    braking.insert(id);
  }
  braking_ = std::move(braking);
}

}  // namespace eco::sumo
