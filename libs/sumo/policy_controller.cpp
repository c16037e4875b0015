#include "sumo/policy_controller.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>

namespace eco::sumo {

spat::SignalPlan signal_plan(const std::string& tls_id) {
  using libsumo::TrafficLight;
  const std::string program = TrafficLight::getProgram(tls_id);
  spat::SignalPlan plan;
  for (const auto& logic : TrafficLight::getAllProgramLogics(tls_id)) {
    if (logic.programID != program) continue;
    for (const auto& phase : logic.phases) plan.phases.push_back({phase->duration, phase->state});
  }
  return plan;
}

control::Perception perceive(const std::string& id,
                             const std::map<std::string, spat::SignalPlan>& plans) {
  using libsumo::Vehicle;
  control::Perception p;
  p.speed_m_s = Vehicle::getSpeed(id);
  p.accel_m_s2 = Vehicle::getAcceleration(id);
  p.speed_limit_m_s = Vehicle::getAllowedSpeed(id);
  p.lane_index = Vehicle::getLaneIndex(id);
  const std::string lane = Vehicle::getLaneID(id);
  p.lane_length_m = libsumo::Lane::getLength(lane);
  for (const auto& best : Vehicle::getBestLanes(id)) {
    if (best.laneID == lane) p.needs_lane_change = best.bestLaneOffset != 0;
  }
  // TraCI measures the leader distance from the ego's front plus its minGap: add it back for
  // the bumper-to-bumper gap the controllers reason with.
  const auto leader = Vehicle::getLeader(id, 250.0);
  if (!leader.first.empty()) {
    p.leader =
        control::Neighbour{leader.second + Vehicle::getMinGap(id), Vehicle::getSpeed(leader.first)};
  }
  const auto next = Vehicle::getNextTLS(id);
  if (!next.empty()) {
    const auto& tls = next.front();
    p.distance_to_stop_line_m = tls.dist;
    const auto plan = plans.find(tls.id);
    if (plan != plans.end()) {
      const double remaining =
          libsumo::TrafficLight::getNextSwitch(tls.id) - libsumo::Simulation::getTime();
      p.signal = spat::movement_timing(
          plan->second, static_cast<std::size_t>(libsumo::TrafficLight::getPhase(tls.id)),
          remaining, static_cast<std::size_t>(tls.tlIndex));
    }
  }
  return p;
}

PolicyController::PolicyController(control::Policy& policy, std::string av_type, double step_s)
    : policy_(policy), av_type_(std::move(av_type)), step_s_(step_s) {}

void PolicyController::before_step(double /*time_s*/) {
  using libsumo::Vehicle;
  if (plans_.empty()) {
    for (const auto& tls : libsumo::TrafficLight::getIDList()) plans_[tls] = signal_plan(tls);
  }
  for (const auto& id : Vehicle::getIDList()) {
    if (released_.contains(id) || Vehicle::getTypeID(id) != av_type_) continue;
    if (Vehicle::getNextTLS(id).empty()) {
      Vehicle::setSpeed(id, -1.0);  // past its stop line: back to SUMO's IDM
      released_.insert(id);
      continue;
    }
    const control::Perception p = perceive(id, plans_);
    const std::optional<double> a = policy_.acceleration(p);
    if (!a) {
      Vehicle::setSpeed(id, -1.0);  // this step SUMO's own model drives
      continue;
    }
    Vehicle::setSpeed(id, std::max(0.0, p.speed_m_s + *a * step_s_));
    ++commands_;
  }
}

}  // namespace eco::sumo
