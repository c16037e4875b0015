#include "fleet_monitor/tick_assembler.hpp"

#include <iterator>

namespace eco::fleet_monitor {

std::optional<std::string> TickAssembler::add_state(VehicleSample state, WallTime now) {
  auto [it, created] = pending_.try_emplace(state.tick);
  PendingTick& p = it->second;
  if (created) p.first_arrival = now;
  if (!p.vehicles.insert(state.vehicle_id).second) return "duplicate vehicle state in a tick";
  p.states.push_back(std::move(state));
  return std::nullopt;
}

void TickAssembler::add_unmeasured(std::string vehicle_id, std::uint64_t tick, WallTime now) {
  auto [it, created] = pending_.try_emplace(tick);
  if (created) it->second.first_arrival = now;
  it->second.unmeasured.insert(std::move(vehicle_id));
}

void TickAssembler::add_clock(TickClock clock, WallTime now) {
  auto at = clocks_.end();
  while (at != clocks_.begin()) {
    const TickClock& before = std::prev(at)->clock;
    if (before.episode_id != clock.episode_id || before.tick < clock.tick) break;
    --at;
  }
  clocks_.insert(at, {std::move(clock), now});
}

std::optional<TickAssembler::Ready> TickAssembler::next(WallTime now,
                                                        std::chrono::milliseconds grace,
                                                        std::chrono::milliseconds repair_wait,
                                                        bool force) {
  if (clocks_.empty()) return std::nullopt;
  const QueuedClock& front = clocks_.front();
  if (!force && front.clock.vehicle_states > 0) {
    if (arrived(front.clock.tick) < front.clock.vehicle_states &&
        now - front.received < repair_wait) {
      return std::nullopt;
    }
  } else if (!force) {
    const bool later_data =
        clocks_.size() > 1 || pending_.upper_bound(front.clock.tick) != pending_.end();
    if (!later_data && now - front.received < grace) return std::nullopt;
  }
  const bool skips =
      last_ && last_->episode_id == front.clock.episode_id && front.clock.tick > last_->tick + 1;
  if (!force && skips && now - front.received < repair_wait) return std::nullopt;

  Ready ready;
  ready.clock = front.clock;
  last_ = front.clock;
  clocks_.pop_front();
  for (auto it = pending_.begin(); it != pending_.end() && it->first <= ready.clock.tick;) {
    PendingTick& p = it->second;
    const bool this_tick = it->first == ready.clock.tick;
    auto& target = this_tick ? ready.states : ready.stale;
    for (auto& s : p.states) target.push_back(std::move(s));
    if (this_tick) {
      for (const auto& id : p.unmeasured) {
        if (!p.vehicles.contains(id)) ready.unmeasured.push_back(id);
      }
    }
    it = pending_.erase(it);
  }
  return ready;
}

std::vector<VehicleSample> TickAssembler::expire(WallTime now, std::chrono::milliseconds max_age) {
  std::vector<VehicleSample> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now - it->second.first_arrival >= max_age) {
      for (auto& s : it->second.states) out.push_back(std::move(s));
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  return out;
}

std::vector<VehicleSample> TickAssembler::drop_through(std::uint64_t tick) {
  std::vector<VehicleSample> out;
  for (auto it = pending_.begin(); it != pending_.end() && it->first <= tick;) {
    for (auto& s : it->second.states) out.push_back(std::move(s));
    it = pending_.erase(it);
  }
  return out;
}

std::size_t TickAssembler::arrived(std::uint64_t tick) const {
  const auto it = pending_.find(tick);
  if (it == pending_.end()) return 0;
  std::size_t n = it->second.vehicles.size();
  for (const auto& id : it->second.unmeasured) n += it->second.vehicles.contains(id) ? 0 : 1;
  return n;
}

bool TickAssembler::has_clock_of(const std::string& episode_id) const {
  for (const auto& c : clocks_) {
    if (c.clock.episode_id == episode_id) return true;
  }
  return false;
}

std::size_t TickAssembler::pending_states() const {
  std::size_t n = 0;
  for (const auto& [tick, p] : pending_) n += p.states.size();
  return n;
}

}  // namespace eco::fleet_monitor
