#include "sumo/permissive_stop_bound.hpp"

#include <algorithm>
#include <set>

#include "sumo/sumo_api.hpp"

namespace eco::sumo {
namespace {
// Where SUMO's driver model stops before a permissive line: POSITION_EPS short of it (the lane's
// stop offset is 0 in this project's networks, and there are no pedestrian crossings).
constexpr double kWaitOffset_m = 0.1;
// SUMO's state letter of a permissive green.
constexpr char kPermissiveGreen = 'g';
}  // namespace

void PermissiveStopBound::release() {
  for (const auto& id : capped_) {
    try {
      api().vehicle.setSpeed(id, -1.0);
    } catch (const libsumo::TraCIException&) {
      // Left the network within the step.
    }
  }
  capped_.clear();
}

void PermissiveStopBound::load_signals() {
  for (const auto& tls : api().trafficlight.getIDList()) {
    auto& lanes = incoming_[tls];
    for (const auto& signal : api().trafficlight.getControlledLinks(tls)) {
      auto& from = lanes.emplace_back();
      for (const auto& link : signal) from.push_back(link.fromLane);
    }
  }
  loaded_ = true;
}

void PermissiveStopBound::apply() {
  const auto& vehicle = api().vehicle;
  if (!loaded_) load_signals();
  std::set<std::string> permissive;
  for (const auto& [tls, lanes] : incoming_) {
    const std::string state = api().trafficlight.getRedYellowGreenState(tls);
    for (std::size_t i = 0; i < lanes.size() && i < state.size(); ++i) {
      if (state[i] == kPermissiveGreen) permissive.insert(lanes[i].begin(), lanes[i].end());
    }
  }
  for (const auto& lane : permissive) {
    const auto ids = api().lane.getLastStepVehicleIDs(lane);
    if (ids.empty()) continue;
    const std::string& first = ids.back();  // SUMO lists a lane's vehicles back to front
    const auto next = vehicle.getNextTLS(first);
    if (next.empty() || next.front().state != kPermissiveGreen) continue;
    const double gap = std::max(0.0, next.front().dist - kWaitOffset_m);
    const double wait = vehicle.getStopSpeed(first, vehicle.getSpeed(first), gap);
    if (wait * step_s_ <= gap) continue;
    // With SUMO's checks on, the commanded speed only lowers what the driver model chose.
    vehicle.setSpeed(first, gap / step_s_);
    capped_.push_back(first);
  }
}

}  // namespace eco::sumo
