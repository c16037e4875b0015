#include "spat/spat_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace eco::spat {

MovementPhase movement_phase(char s) {
  switch (s) {
    case 'G':
      return MovementPhase::protected_movement_allowed;
    case 'g':
      return MovementPhase::permissive_movement_allowed;
    case 'y':
      return MovementPhase::permissive_clearance;
    case 'Y':
      return MovementPhase::protected_clearance;
    case 'u':
      return MovementPhase::pre_movement;
    case 's':
      return MovementPhase::stop_then_proceed;
    case 'o':
    case 'O':
      return MovementPhase::dark;
    default:
      return MovementPhase::stop_and_remain;
  }
}

LinkColour colour_of(MovementPhase phase) {
  switch (phase) {
    case MovementPhase::protected_movement_allowed:
    case MovementPhase::permissive_movement_allowed:
      return LinkColour::green;
    case MovementPhase::permissive_clearance:
    case MovementPhase::protected_clearance:
    case MovementPhase::pre_movement:
      return LinkColour::yellow;
    default:
      return LinkColour::red;
  }
}

SpatFrame encode_spat(const ControllerState& c, std::uint64_t tick, double now_s) {
  const auto& phases = c.plan.phases;
  if (phases.empty() || c.phase >= phases.size()) {
    throw std::out_of_range(c.intersection_id + ": controller state outside its plan");
  }
  SpatFrame frame{c.intersection_id, tick, now_s, {}};
  const std::size_t links = phases.front().state.size();
  const double horizon = c.plan.cycle_s();
  for (std::size_t link = 0; link < links; ++link) {
    MovementState m;
    m.signal_group = static_cast<int>(link);
    // Events until a full cycle beyond the current phase is covered; equal consecutive states
    // merge into one event.
    double end = c.next_switch_s;
    std::size_t k = c.phase;
    MovementPhase current = movement_phase(phases[k].state.at(link));
    for (;;) {
      const std::size_t next = (k + 1) % phases.size();
      const MovementPhase upcoming = movement_phase(phases[next].state.at(link));
      if (upcoming != current) {
        m.events.push_back({current, end, end, end, 1.0});
        current = upcoming;
        if (end - c.next_switch_s >= horizon) break;
      }
      end += phases[next].duration_s;
      k = next;
      if (end - c.next_switch_s > 2.0 * horizon) {  // never changes: one open-ended event
        m.events.push_back({current, end, end, end, 1.0});
        break;
      }
    }
    frame.movements.push_back(std::move(m));
  }
  return frame;
}

namespace {

const MovementState& movement_of(const SpatFrame& frame, int signal_group) {
  const MovementState* m = nullptr;
  for (const auto& candidate : frame.movements) {
    if (candidate.signal_group == signal_group) m = &candidate;
  }
  if (m == nullptr || m->events.empty()) {
    throw std::out_of_range(frame.intersection_id + ": no signal group " +
                            std::to_string(signal_group) + " in SPaT");
  }
  return *m;
}

// Times at which the group's green starts, as far as the frame shows them (the current event's
// start is unknown, so a green in progress does not count).
std::vector<double> green_starts(const MovementState& m) {
  std::vector<double> starts;
  for (std::size_t k = 1; k < m.events.size(); ++k) {
    if (colour_of(m.events[k].phase) == LinkColour::green &&
        colour_of(m.events[k - 1].phase) != LinkColour::green) {
      starts.push_back(m.events[k - 1].likely_end_s);
    }
  }
  return starts;
}

}  // namespace

std::optional<CycleContext> decode_cycle(const SpatFrame& frame, int signal_group) {
  const auto& ev = movement_of(frame, signal_group).events;
  // The cycle: the first event index m whose events repeat the frame's from the start, phases
  // and durations alike; its span from the current event's end is one cycle, and events 1..m
  // are exactly one cycle of the group's colours.
  const auto duration = [&](std::size_t k) { return ev[k].likely_end_s - ev[k - 1].likely_end_s; };
  constexpr double kSame = 0.05;  // s: equal times, allowing for rounding in transit
  std::size_t m = 0;
  for (std::size_t cand = 2; cand < ev.size() && m == 0; ++cand) {
    bool repeats = ev[cand].phase == ev[0].phase;
    for (std::size_t k = cand + 1; repeats && k < ev.size(); ++k) {
      repeats =
          ev[k].phase == ev[k - cand].phase && std::abs(duration(k) - duration(k - cand)) <= kSame;
    }
    if (repeats) m = cand;
  }
  if (m == 0) return std::nullopt;
  CycleContext c;
  c.cycle_s = ev[m].likely_end_s - ev[0].likely_end_s;
  for (std::size_t k = 1; k <= m; ++k) {
    const LinkColour colour = colour_of(ev[k].phase);
    if (colour == LinkColour::green) c.green_s += duration(k);
    if (colour == LinkColour::red) c.red_s += duration(k);
  }
  // Stages: green starts of every group folded into one cycle; every group's frame covers a
  // cycle beyond the current phase, so each start shows at least once.
  std::vector<double> offsets;
  const double origin = ev[0].likely_end_s;
  for (const auto& other : frame.movements) {
    for (const double t : green_starts(other)) {
      offsets.push_back(std::fmod(std::fmod(t - origin, c.cycle_s) + c.cycle_s, c.cycle_s));
    }
  }
  std::sort(offsets.begin(), offsets.end());
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    if (i == 0 || offsets[i] - offsets[i - 1] > kSame) ++c.green_stages;
  }
  if (c.green_stages > 1 && c.cycle_s - offsets.back() + offsets.front() <= kSame) {
    --c.green_stages;  // one start seen on both sides of the fold
  }
  return c;
}

MovementTiming decode_timing(const SpatFrame& frame, int signal_group, double now_s) {
  const MovementState* m = &movement_of(frame, signal_group);
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto& ev = m->events;
  MovementTiming t;
  t.colour = colour_of(ev[0].phase);
  t.time_to_change_s = ev.size() > 1 ? ev[0].likely_end_s - now_s : inf;
  std::size_t k = 0;
  if (t.colour != LinkColour::green) {
    while (k < ev.size() && colour_of(ev[k].phase) != LinkColour::green) ++k;
    if (k == ev.size()) {
      t.time_to_green_s = t.green_duration_s = inf;
      return t;
    }
    t.time_to_green_s = ev[k - 1].likely_end_s - now_s;
  }
  const double green_start = k == 0 ? now_s : ev[k - 1].likely_end_s;
  std::size_t g = k;
  while (g + 1 < ev.size() && colour_of(ev[g + 1].phase) == LinkColour::green) ++g;
  // The last event of a frame is open-ended only when the group never changes.
  t.green_duration_s = ev.size() == 1 ? inf : ev[g].likely_end_s - green_start;
  return t;
}

}  // namespace eco::spat
