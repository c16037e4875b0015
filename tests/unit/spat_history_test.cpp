// The SPaT a vehicle holds: by tick, evicted in the order frames arrived, across episodes whose
// ticks restart.
#include "spat/spat_history.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace {

using eco::spat::SpatFrame;
using eco::spat::SpatHistory;

SpatFrame frame(const std::string& intersection, std::uint64_t tick, double timestamp_s = 0.0) {
  SpatFrame f;
  f.intersection_id = intersection;
  f.tick = tick;
  f.timestamp_s = timestamp_s;
  return f;
}

TEST(SpatHistory, FindsFramesByIntersectionAndTick) {
  SpatHistory h(4);
  EXPECT_EQ(h.at("C", 0), nullptr);
  EXPECT_EQ(h.newest("C"), nullptr);
  h.add(frame("C", 7));
  h.add(frame("C", 8));
  h.add(frame("D", 3));
  ASSERT_NE(h.at("C", 7), nullptr);
  EXPECT_EQ(h.at("C", 7)->tick, 7u);
  EXPECT_EQ(h.at("C", 3), nullptr);
  EXPECT_EQ(h.newest("C")->tick, 8u);
  EXPECT_EQ(h.newest("D")->tick, 3u);
}

TEST(SpatHistory, ARepeatedTickReplacesItsFrameWithoutEvictingAnother) {
  SpatHistory h(2);
  h.add(frame("C", 1, 0.5));
  h.add(frame("C", 2));
  h.add(frame("C", 1, 9.0));
  ASSERT_NE(h.at("C", 1), nullptr);
  EXPECT_EQ(h.at("C", 1)->timestamp_s, 9.0);
  EXPECT_NE(h.at("C", 2), nullptr);
}

TEST(SpatHistory, KeepsTheNewestArrivalsWhenANewEpisodeRestartsTheTicks) {
  SpatHistory h(3);
  for (std::uint64_t t = 2047; t <= 2049; ++t) h.add(frame("C", t));
  // The next episode's first frame comes before its first perception frame: it is the one to
  // keep, though its tick is the lowest.
  h.add(frame("C", 0));
  ASSERT_NE(h.at("C", 0), nullptr);
  EXPECT_EQ(h.at("C", 2047), nullptr);
  h.drop_after(0);  // the new episode's first perception frame, tick 0
  EXPECT_EQ(h.at("C", 2049), nullptr);
  EXPECT_EQ(h.newest("C")->tick, 0u);
  for (std::uint64_t t = 1; t <= 3; ++t) h.add(frame("C", t));
  EXPECT_EQ(h.at("C", 0), nullptr);  // evicted in arrival order again
  EXPECT_NE(h.at("C", 1), nullptr);
  EXPECT_EQ(h.newest("C")->tick, 3u);
}

}  // namespace
