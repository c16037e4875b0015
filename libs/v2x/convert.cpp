#include "v2x/convert.hpp"

#include <cmath>

namespace eco::v2x {
namespace {

constexpr std::size_t kMaxEvents = 16;

bool finite(double x) { return std::isfinite(x); }

constexpr double kMaxTimeS = 1e9;
constexpr double kMinPhaseS = 1e-3;
constexpr double kMaxPhaseS = 86400.0;

eco_msgs::v2x::Neighbour neighbour(const std::optional<control::Neighbour>& n) {
  eco_msgs::v2x::Neighbour m;
  m.present(n.has_value());
  m.gap_m(n ? n->gap_m : 0.0);
  m.speed_m_s(n ? n->speed_m_s : 0.0);
  return m;
}

Rejection neighbour(const eco_msgs::v2x::Neighbour& m, std::optional<control::Neighbour>& n,
                    const char* which) {
  n.reset();
  if (!m.present()) return std::nullopt;
  if (!finite(m.gap_m()) || !finite(m.speed_m_s()) || m.speed_m_s() < 0.0) {
    return std::string(which) + " is not finite or has a negative speed";
  }
  n = control::Neighbour{m.gap_m(), m.speed_m_s()};
  return std::nullopt;
}

}  // namespace

eco_msgs::v2x::Spat to_message(const spat::SpatFrame& frame) {
  eco_msgs::v2x::Spat m;
  m.intersection_id(frame.intersection_id);
  m.revision(1);
  m.tick(frame.tick);
  m.timestamp_s(frame.timestamp_s);
  for (const auto& s : frame.movements) {
    eco_msgs::v2x::MovementState ms;
    ms.signal_group(static_cast<uint16_t>(s.signal_group));
    const std::size_t n = std::min(s.events.size(), kMaxEvents);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& e = s.events[i];
      eco_msgs::v2x::MovementEvent me;
      me.event_state(static_cast<eco_msgs::v2x::MovementPhase>(static_cast<int>(e.phase)));
      me.timing().min_end_s(e.min_end_s);
      me.timing().max_end_s(e.max_end_s);
      me.timing().likely_s(e.likely_end_s);
      me.timing().confidence(e.confidence);
      ms.events().push_back(me);
    }
    m.movements().push_back(ms);
  }
  return m;
}

Rejection from_message(const eco_msgs::v2x::Spat& m, spat::SpatFrame& frame) {
  if (m.intersection_id().empty()) return "SPaT without an intersection id";
  if (!finite(m.timestamp_s())) return "SPaT timestamp is not finite";
  frame = {m.intersection_id(), m.tick(), m.timestamp_s(), {}};
  for (const auto& ms : m.movements()) {
    spat::MovementState s;
    s.signal_group = ms.signal_group();
    if (ms.events().empty()) return "SPaT signal group without events";
    double previous = -INFINITY;
    for (const auto& me : ms.events()) {
      const int phase = static_cast<int>(me.event_state());
      const auto& t = me.timing();
      if (phase < 0 || phase > 9) return "SPaT event state outside J2735's 0..9";
      if (!finite(t.likely_s()) || !finite(t.min_end_s()) || !finite(t.max_end_s()) ||
          t.likely_s() < previous) {
        return "SPaT event times are not finite and increasing";
      }
      previous = t.likely_s();
      s.events.push_back({static_cast<spat::MovementPhase>(phase), t.min_end_s(), t.max_end_s(),
                          t.likely_s(), t.confidence()});
    }
    frame.movements.push_back(std::move(s));
  }
  return std::nullopt;
}

eco_msgs::sim::SignalController to_message(const spat::ControllerState& s, std::uint64_t tick,
                                           double time_s) {
  eco_msgs::sim::SignalController m;
  m.intersection_id(s.intersection_id);
  m.tick(tick);
  m.time_s(time_s);
  m.program_id("0");
  m.phase_index(static_cast<uint32_t>(s.phase));
  m.next_switch_s(s.next_switch_s);
  for (const auto& p : s.plan.phases) {
    m.phase_durations_s().push_back(p.duration_s);
    m.phase_states().push_back(p.state);
  }
  return m;
}

Rejection from_message(const eco_msgs::sim::SignalController& m, spat::ControllerState& s) {
  if (m.intersection_id().empty()) return "signal controller without an id";
  if (m.phase_durations_s().empty() || m.phase_durations_s().size() != m.phase_states().size()) {
    return "signal plan with no phases or mismatched durations and states";
  }
  if (m.phase_index() >= m.phase_states().size()) return "current phase outside the plan";
  if (!finite(m.next_switch_s()) || !finite(m.time_s())) return "signal times are not finite";
  // Bounds of any real controller. SPaT is computed by stepping through the plan from the next
  // switch: a switch ages away, or phases too short to move the clock at that magnitude, would
  // never end that walk.
  if (m.time_s() < 0.0 || m.time_s() > kMaxTimeS) return "signal time outside [0, 1e9] s";
  if (m.next_switch_s() < m.time_s() - 1.0 || m.next_switch_s() > m.time_s() + kMaxPhaseS) {
    return "next switch not within a day of the signal time";
  }
  s = {m.intersection_id(), {}, m.phase_index(), m.next_switch_s()};
  const std::size_t links = m.phase_states().front().size();
  for (std::size_t i = 0; i < m.phase_states().size(); ++i) {
    const double d = m.phase_durations_s()[i];
    if (!finite(d) || d < kMinPhaseS || d > kMaxPhaseS) {
      return "signal phase duration outside [0.001 s, 1 day]";
    }
    if (m.phase_states()[i].size() != links) return "signal phases of different link counts";
    s.plan.phases.push_back({d, m.phase_states()[i]});
  }
  return std::nullopt;
}

eco_msgs::v2x::PerceptionFrame to_message(const std::vector<sumo::LocalPerception>& avs,
                                          const TickId& tick) {
  eco_msgs::v2x::PerceptionFrame frame;
  frame.simulation_id(tick.simulation_id);
  frame.episode_id(tick.episode_id);
  frame.tick(tick.tick);
  frame.time_s(tick.time_s);
  frame.perceptions().reserve(avs.size());
  for (const auto& l : avs) {
    const control::Perception& p = l.perception;
    eco_msgs::v2x::Perception& m = frame.perceptions().emplace_back();
    m.vehicle_id(l.vehicle_id);
    m.speed_m_s(p.speed_m_s);
    m.accel_m_s2(p.accel_m_s2);
    m.speed_limit_m_s(p.speed_limit_m_s);
    m.distance_to_stop_line_m(p.distance_to_stop_line_m);
    m.lane_length_m(p.lane_length_m);
    m.lane_index(p.lane_index);
    m.needs_lane_change(p.needs_lane_change);
    m.intersection_id(l.intersection_id);
    m.signal_group(l.signal_group);
    m.leader(neighbour(p.leader));
    m.leader_beyond_stop_line(p.leader_beyond_stop_line);
    m.follower(neighbour(p.follower));
    m.left_leader(neighbour(p.left_leader));
    m.left_follower(neighbour(p.left_follower));
    m.right_leader(neighbour(p.right_leader));
    m.right_follower(neighbour(p.right_follower));
  }
  return frame;
}

Rejection from_message(const eco_msgs::v2x::Perception& m, sumo::LocalPerception& l) {
  if (m.vehicle_id().empty()) return "perception without a vehicle id";
  for (double x : {m.speed_m_s(), m.accel_m_s2(), m.speed_limit_m_s(), m.distance_to_stop_line_m(),
                   m.lane_length_m()}) {
    if (!finite(x)) return "perception of " + m.vehicle_id() + " has a non-finite value";
  }
  if (m.speed_m_s() < 0.0 || m.speed_limit_m_s() <= 0.0) {
    return "perception of " + m.vehicle_id() + " has a negative speed or no speed limit";
  }
  l = {};
  l.vehicle_id = m.vehicle_id();
  l.intersection_id = m.intersection_id();
  l.signal_group = m.signal_group();
  control::Perception& p = l.perception;
  p.speed_m_s = m.speed_m_s();
  p.accel_m_s2 = m.accel_m_s2();
  p.speed_limit_m_s = m.speed_limit_m_s();
  p.distance_to_stop_line_m = m.distance_to_stop_line_m();
  p.lane_length_m = m.lane_length_m();
  p.lane_index = m.lane_index();
  p.needs_lane_change = m.needs_lane_change();
  p.leader_beyond_stop_line = m.leader_beyond_stop_line();
  for (auto r :
       {neighbour(m.leader(), p.leader, "leader"), neighbour(m.follower(), p.follower, "follower"),
        neighbour(m.left_leader(), p.left_leader, "left leader"),
        neighbour(m.left_follower(), p.left_follower, "left follower"),
        neighbour(m.right_leader(), p.right_leader, "right leader"),
        neighbour(m.right_follower(), p.right_follower, "right follower")}) {
    if (r) return "perception of " + m.vehicle_id() + ": " + *r;
  }
  return std::nullopt;
}

Rejection check_command(const eco_msgs::control::ActuationCommand& c, std::uint64_t tick,
                        double max_accel, double max_decel) {
  if (c.tick() != tick) {
    return "command for tick " + std::to_string(c.tick()) + " at tick " + std::to_string(tick);
  }
  if (c.defer()) return std::nullopt;
  if (!finite(c.accel_m_s2())) return "command acceleration is not finite";
  if (c.accel_m_s2() > max_accel + 1e-9 || c.accel_m_s2() < -max_decel - 1e-9) {
    return "command acceleration " + std::to_string(c.accel_m_s2()) + " outside [-" +
           std::to_string(max_decel) + ", " + std::to_string(max_accel) + "]";
  }
  return std::nullopt;
}

}  // namespace eco::v2x
