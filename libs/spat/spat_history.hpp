#pragma once
// The recent SPaT frames a vehicle's controller holds, per intersection and by tick, for the
// perception frame of the same tick to be joined with (eco-policy).
//
// Ticks restart with every episode, so the highest ticks held are not the newest frames: the
// frames of an episode's first ticks may arrive while the last episode's are still held, and
// evicting by tick would throw those out first. Frames are evicted in the order they arrived.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>

#include "spat/spat_frame.hpp"

namespace eco::spat {

class SpatHistory {
 public:
  explicit SpatHistory(std::size_t frames_per_intersection);

  // A frame for a tick already held replaces it (a repeated broadcast).
  void add(SpatFrame frame);
  // The intersection's frame of exactly this tick, or null.
  const SpatFrame* at(const std::string& intersection, std::uint64_t tick) const;
  // Its frame of the highest tick held, or null.
  const SpatFrame* newest(const std::string& intersection) const;
  // A new episode's first tick: frames of later ticks belong to the last episode.
  void drop_after(std::uint64_t tick);

 private:
  struct Held {
    std::map<std::uint64_t, SpatFrame> by_tick;
    std::deque<std::uint64_t> arrivals;  // the ticks of by_tick, oldest arrival first
  };
  std::size_t capacity_;
  std::map<std::string, Held> held_;
};

}  // namespace eco::spat
