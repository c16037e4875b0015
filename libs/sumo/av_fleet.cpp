#include "sumo/av_fleet.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>

namespace eco::sumo {

LocalPerception perceive(const std::string& id) {
  using libsumo::Vehicle;
  LocalPerception out;
  out.vehicle_id = id;
  control::Perception& p = out.perception;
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
  // Followers' distances are measured from their front plus their minGap.
  const auto follower = Vehicle::getFollower(id, 250.0);
  if (!follower.first.empty() && follower.second >= 0.0) {
    p.follower = control::Neighbour{follower.second + Vehicle::getMinGap(follower.first),
                                    Vehicle::getSpeed(follower.first)};
  }
  // Adjacent lanes: getNeighbors' mode bit 0 picks left (1) or right (0), bit 1 leaders (2) or
  // followers (0); the closest one of each counts.
  const auto nearest = [&](int mode, bool leaders) -> std::optional<control::Neighbour> {
    std::optional<control::Neighbour> best;
    for (const auto& [other, gap] : Vehicle::getNeighbors(id, mode)) {
      const double bumper = gap + Vehicle::getMinGap(leaders ? id : other);
      if (!best || bumper < best->gap_m)
        best = control::Neighbour{bumper, Vehicle::getSpeed(other)};
    }
    return best;
  };
  p.left_leader = nearest(0b11, true);
  p.left_follower = nearest(0b01, false);
  p.right_leader = nearest(0b10, true);
  p.right_follower = nearest(0b00, false);
  const auto next = Vehicle::getNextTLS(id);
  if (!next.empty()) {
    p.distance_to_stop_line_m = next.front().dist;
    out.intersection_id = next.front().id;
    out.signal_group = next.front().tlIndex;
  }
  return out;
}

AvFleet::AvFleet(std::string av_type, double step_s)
    : av_type_(std::move(av_type)), step_s_(step_s) {}

std::vector<std::string> AvFleet::controllable() {
  using libsumo::Vehicle;
  std::vector<std::string> out;
  for (const auto& id : Vehicle::getIDList()) {
    if (released_.contains(id) || Vehicle::getTypeID(id) != av_type_) continue;
    if (Vehicle::getNextTLS(id).empty()) {
      Vehicle::setSpeed(id, -1.0);
      released_.insert(id);
      continue;
    }
    out.push_back(id);
  }
  return out;
}

void AvFleet::apply(const std::string& id, double speed_m_s, std::optional<double> accel) {
  if (accel && noise_) accel = noise_->perturb(id, *accel);
  if (!accel) {
    libsumo::Vehicle::setSpeed(id, -1.0);
    return;
  }
  const double speed = std::max(0.0, speed_m_s + *accel * step_s_);
  libsumo::Vehicle::setSpeed(id, speed);
  commanded_.emplace_back(id, speed);
}

void AvFleet::settle() {
  // Below this a difference is SUMO's rounding, not an intervention.
  constexpr double kTolerance_m_s = 0.01;
  for (const auto& [id, speed] : commanded_) {
    try {
      if (std::abs(libsumo::Vehicle::getSpeed(id) - speed) > kTolerance_m_s) ++limited_;
    } catch (const libsumo::TraCIException&) {
      // Left the network within the step.
    }
  }
  commanded_.clear();
}

}  // namespace eco::sumo
