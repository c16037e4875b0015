#include "sumo/safety_monitor.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <utility>

#include "sumo/sumo_api.hpp"

namespace eco::sumo {
namespace {

bool red(char state) { return state == 'r' || state == 'R'; }

// SUMO's speed arithmetic keeps tolerances of 0.001 m/s (NUMERICAL_EPS): a vehicle braking at
// exactly its limit reports up to about 4.50002 m/s² for 4.5.
constexpr double kDecelRounding_m_s2 = 0.01;

}  // namespace

SafetyMonitor::SafetyMonitor(double emergency_decel_m_s2, std::string av_type)
    : emergency_decel_m_s2_(emergency_decel_m_s2), av_type_(std::move(av_type)) {
  if (!(emergency_decel_m_s2 > 0.0)) {
    throw std::invalid_argument("the emergency deceleration limit must be positive");
  }
}

void SafetyMonitor::load() {
  const auto& lights = api().trafficlight;
  lanes_.clear();
  signals_.clear();
  for (const auto& tls : lights.getIDList()) {
    const std::size_t signal = signals_.size();
    signals_.push_back({tls, lights.getRedYellowGreenState(tls)});
    const auto controlled = lights.getControlledLinks(tls);
    for (std::size_t i = 0; i < controlled.size(); ++i) {
      for (const auto& link : controlled[i]) {
        auto lane = std::find_if(lanes_.begin(), lanes_.end(),
                                 [&](const IncomingLane& l) { return l.id == link.fromLane; });
        if (lane == lanes_.end()) {
          lanes_.push_back(IncomingLane{link.fromLane, {}, {}});
          lane = std::prev(lanes_.end());
        }
        lane->links.push_back(Link{signal, i, link.viaLane, link.toLane});
      }
    }
  }
}

bool SafetyMonitor::is_red(const Link& link) const {
  const std::string& state = signals_[link.signal].state;
  return link.index < state.size() && red(state[link.index]);
}

void SafetyMonitor::before_step() {
  for (IncomingLane& lane : lanes_) {
    bool any_red = false;
    for (Link& link : lane.links) {
      link.red_before = is_red(link);
      any_red = any_red || link.red_before;
    }
    lane.vehicles.clear();
    if (any_red) lane.vehicles = api().lane.getLastStepVehicleIDs(lane.id);
  }
}

void SafetyMonitor::after_step() {
  const auto& vehicle = api().vehicle;
  for (Signal& signal : signals_)
    signal.state = api().trafficlight.getRedYellowGreenState(signal.tls);
  for (const IncomingLane& lane : lanes_) {
    for (const auto& id : lane.vehicles) {
      std::string now_on;
      try {
        now_on = vehicle.getLaneID(id);
      } catch (const libsumo::TraCIException&) {
        continue;  // left the network within the step
      }
      if (now_on == lane.id) continue;  // the common case: still waiting
      for (const Link& link : lane.links) {
        if (!link.red_before || !is_red(link)) continue;
        if (now_on == link.via_lane || now_on == link.to_lane) ++counts_.red_light_violations;
      }
    }
  }
  braking_now_.clear();
  for (const auto& id : vehicle.getIDList()) {
    if (vehicle.getAcceleration(id) >= -(emergency_decel_m_s2_ + kDecelRounding_m_s2)) continue;
    if (!braking_.contains(id)) {
      ++counts_.emergency_brakes;
      if (!av_type_.empty() && vehicle.getTypeID(id) == av_type_) ++counts_.av_emergency_brakes;
    }
    braking_now_.insert(id);
  }
  std::swap(braking_, braking_now_);
}

}  // namespace eco::sumo
