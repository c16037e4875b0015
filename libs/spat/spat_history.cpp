#include "spat/spat_history.hpp"

#include <algorithm>
#include <utility>

namespace eco::spat {

SpatHistory::SpatHistory(std::size_t frames_per_intersection)
    : capacity_(std::max<std::size_t>(frames_per_intersection, 1)) {}

void SpatHistory::add(SpatFrame frame) {
  Held& h = held_[frame.intersection_id];
  const std::uint64_t tick = frame.tick;
  if (!h.by_tick.insert_or_assign(tick, std::move(frame)).second) return;  // replaced
  h.arrivals.push_back(tick);
  while (h.by_tick.size() > capacity_) {
    h.by_tick.erase(h.arrivals.front());
    h.arrivals.pop_front();
  }
}

const SpatFrame* SpatHistory::at(const std::string& intersection, std::uint64_t tick) const {
  const auto h = held_.find(intersection);
  if (h == held_.end()) return nullptr;
  const auto f = h->second.by_tick.find(tick);
  return f == h->second.by_tick.end() ? nullptr : &f->second;
}

const SpatFrame* SpatHistory::newest(const std::string& intersection) const {
  const auto h = held_.find(intersection);
  if (h == held_.end() || h->second.by_tick.empty()) return nullptr;
  return &h->second.by_tick.rbegin()->second;
}

void SpatHistory::drop_after(std::uint64_t tick) {
  for (auto& [id, h] : held_) {
    std::erase_if(h.by_tick, [&](const auto& f) { return f.first > tick; });
    std::erase_if(h.arrivals, [&](std::uint64_t t) { return t > tick; });
  }
}

}  // namespace eco::spat
