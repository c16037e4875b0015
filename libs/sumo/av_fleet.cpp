#include "sumo/av_fleet.hpp"

#include <algorithm>
#include <cmath>

#include "sumo/sumo_api.hpp"

namespace eco::sumo {

LocalPerception perceive(const std::string& id) {
  const auto& vehicle = api().vehicle;
  LocalPerception out;
  out.vehicle_id = id;
  control::Perception& p = out.perception;
  p.speed_m_s = vehicle.getSpeed(id);
  p.accel_m_s2 = vehicle.getAcceleration(id);
  p.speed_limit_m_s = vehicle.getAllowedSpeed(id);
  p.lane_index = vehicle.getLaneIndex(id);
  const std::string lane = vehicle.getLaneID(id);
  p.lane_length_m = api().lane.getLength(lane);
  for (const auto& best : vehicle.getBestLanes(id)) {
    if (best.laneID == lane) p.needs_lane_change = best.bestLaneOffset != 0;
  }
  // TraCI measures the leader distance from the ego's front plus its minGap: add it back for
  // the bumper-to-bumper gap the controllers reason with.
  const auto leader = vehicle.getLeader(id, 250.0);
  if (!leader.first.empty()) {
    p.leader =
        control::Neighbour{leader.second + vehicle.getMinGap(id), vehicle.getSpeed(leader.first)};
  }
  // Followers' distances are measured from their front plus their minGap.
  const auto follower = vehicle.getFollower(id, 250.0);
  if (!follower.first.empty() && follower.second >= 0.0) {
    p.follower = control::Neighbour{follower.second + vehicle.getMinGap(follower.first),
                                    vehicle.getSpeed(follower.first)};
  }
  // Adjacent lanes: getNeighbors' mode bit 0 picks left (1) or right (0), bit 1 leaders (2) or
  // followers (0); the closest one of each counts.
  const auto nearest = [&](int mode, bool leaders) -> std::optional<control::Neighbour> {
    std::optional<control::Neighbour> best;
    for (const auto& [other, gap] : vehicle.getNeighbors(id, mode)) {
      const double bumper = gap + vehicle.getMinGap(leaders ? id : other);
      if (!best || bumper < best->gap_m) best = control::Neighbour{bumper, vehicle.getSpeed(other)};
    }
    return best;
  };
  p.left_leader = nearest(0b11, true);
  p.left_follower = nearest(0b01, false);
  p.right_leader = nearest(0b10, true);
  p.right_follower = nearest(0b00, false);
  const auto next = vehicle.getNextTLS(id);
  if (!next.empty()) {
    p.distance_to_stop_line_m = next.front().dist;
    // Where the AV's lane ends at the stop line (SUMO's signalised lanes do), a leader on any
    // other lane is past the line.
    constexpr double kTolerance_m = 0.1;
    p.leader_beyond_stop_line =
        p.leader && vehicle.getLaneID(leader.first) != lane &&
        next.front().dist <= p.lane_length_m - vehicle.getLanePosition(id) + kTolerance_m;
    out.intersection_id = next.front().id;
    out.signal_group = next.front().tlIndex;
  }
  return out;
}

namespace {
// SUMO speed modes: bit 0 safe speed, 1 max acceleration, 2 max deceleration, 3 right of way,
// 4 no passing a red light.
constexpr int kDriverModelSpeedMode = 31;
// Without the safe speed (the safety layer keeps it) and without the comfort deceleration bound
// (the layer may brake harder to keep it).
constexpr int kCommandedSpeedMode = 26;

void mark(std::set<std::string>& set, const std::string& id, bool member) {
  if (member) {
    set.insert(id);
  } else {
    set.erase(id);
  }
}
}  // namespace

AvFleet::AvFleet(std::string av_type, double step_s, control::SafeFollowing safety)
    : av_type_(std::move(av_type)), step_s_(step_s), safety_(safety) {}

std::vector<std::string> AvFleet::controllable() {
  const auto& vehicle = api().vehicle;
  if (!took_over_) {
    // Wherever SUMO's driver model drives an AV (queued, out of reach of the green, yielding),
    // it brakes no harder than the AV plans to: SUMO's IDM otherwise stops at up to its
    // emergency deceleration at a yellow onset, which a controlled AV never needs to.
    api().vehicletype.setEmergencyDecel(av_type_, safety_.decel_m_s2);
    took_over_ = true;
  }
  std::vector<std::string> out;
  for (const auto& id : vehicle.getIDList()) {
    if (released_.contains(id) || vehicle.getTypeID(id) != av_type_) continue;
    const auto next = vehicle.getNextTLS(id);
    if (next.empty()) {
      vehicle.setSpeed(id, -1.0);
      set_speed_mode(id, kDriverModelSpeedMode);
      speed_mode_.erase(id);
      yielding_.erase(id);
      gap_seeking_.erase(id);
      released_.insert(id);
      continue;
    }
    // A permissive green ('g': yield to oncoming traffic) is SUMO's gap acceptance to keep, and
    // a junction that a foe is crossing its safe speed: it takes the foe for a leader at the
    // conflict point, which the AV's own layer, watching its lane only, does not see.
    const auto& signal = next.front();
    const bool permissive = signal.state == 'g';
    mark(gap_seeking_, id, permissive);
    mark(yielding_, id,
         !permissive && signal.dist <= junction_watch_m(vehicle.getSpeed(id)) &&
             foe_in_junction(signal.id, signal.tlIndex));
    out.push_back(id);
  }
  return out;
}

void AvFleet::apply(const std::string& id, const control::Perception& perception,
                    std::optional<double> accel) {
  const auto& vehicle = api().vehicle;
  if (!accel || gap_seeking_.contains(id)) {
    vehicle.setSpeed(id, -1.0);
    set_speed_mode(id, kDriverModelSpeedMode);
    return;
  }
  if (noise_) accel = noise_->perturb(id, *accel);
  accel = control::keep_safe_speed(*accel, perception, safety_, step_s_);
  set_speed_mode(id, yielding_.contains(id) ? kDriverModelSpeedMode : kCommandedSpeedMode);
  const double speed = std::max(0.0, perception.speed_m_s + *accel * step_s_);
  vehicle.setSpeed(id, speed);
  commanded_.emplace_back(id, speed);
}

double AvFleet::junction_watch_m(double speed_m_s) const {
  // Far enough to stop comfortably for a foe inside the junction after a reaction time; further
  // out, SUMO's safe speed (the human drivers' IDM) would clip the AV's car following for nothing.
  return speed_m_s * safety_.reaction_s + speed_m_s * speed_m_s / (2.0 * safety_.decel_m_s2) +
         safety_.min_gap_m;
}

bool AvFleet::foe_in_junction(const std::string& tls_id, int link_index) {
  auto [it, added] = junction_foes_.try_emplace({tls_id, link_index});
  if (added) {
    // The network does not change during an episode: the foes of a link's internal lanes once.
    const auto links = api().trafficlight.getControlledLinks(tls_id);
    if (link_index >= 0 && link_index < static_cast<int>(links.size())) {
      for (const auto& link : links[static_cast<std::size_t>(link_index)]) {
        if (link.viaLane.empty()) continue;
        for (auto& foe : api().lane.getInternalFoes(link.viaLane)) it->second.push_back(foe);
      }
    }
  }
  return std::any_of(it->second.begin(), it->second.end(), [](const std::string& lane) {
    return api().lane.getLastStepVehicleNumber(lane) > 0;
  });
}

void AvFleet::set_speed_mode(const std::string& id, int mode) {
  const auto [it, added] = speed_mode_.try_emplace(id, kDriverModelSpeedMode);
  if (it->second == mode) return;
  api().vehicle.setSpeedMode(id, mode);
  it->second = mode;
}

void AvFleet::settle() {
  // Below this a difference is SUMO's rounding, not an intervention.
  constexpr double kTolerance_m_s = 0.01;
  for (const auto& [id, speed] : commanded_) {
    try {
      if (std::abs(api().vehicle.getSpeed(id) - speed) > kTolerance_m_s) ++limited_;
    } catch (const libsumo::TraCIException&) {
      // Left the network within the step.
    }
  }
  commanded_.clear();
}

}  // namespace eco::sumo
