// The V2X messages of the lockstep: a perception frame carries every AV's perception exactly (the
// deployment must compute what the in-process evaluation computes), and what arrives from the
// network is refused, with the reason, when it is not fit to act on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "idl/controlPubSubTypes.h"
#include "idl/v2xPubSubTypes.h"
#include "v2x/convert.hpp"

namespace {

eco::sumo::LocalPerception av(const std::string& id, double speed) {
  eco::sumo::LocalPerception l;
  l.vehicle_id = id;
  l.intersection_id = "C";
  l.signal_group = 3;
  l.perception.speed_m_s = speed;
  l.perception.accel_m_s2 = -0.25;
  l.perception.speed_limit_m_s = 13.89;
  l.perception.distance_to_stop_line_m = 123.456789012345;
  l.perception.lane_length_m = 300.0;
  l.perception.lane_index = 1;
  l.perception.leader = eco::control::Neighbour{17.5, 6.25};
  l.perception.right_follower = eco::control::Neighbour{4.0, 9.0};
  return l;
}

eco_msgs::v2x::PerceptionFrame through_cdr(const eco_msgs::v2x::PerceptionFrame& frame) {
  eco_msgs::v2x::PerceptionFramePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      type.getSerializedSizeProvider(const_cast<eco_msgs::v2x::PerceptionFrame*>(&frame))());
  EXPECT_TRUE(type.serialize(const_cast<eco_msgs::v2x::PerceptionFrame*>(&frame), &payload));
  eco_msgs::v2x::PerceptionFrame back;
  EXPECT_TRUE(type.deserialize(&payload, &back));
  return back;
}

TEST(V2xConvert, APerceptionFrameCarriesEveryAvExactly) {
  const std::vector<eco::sumo::LocalPerception> avs{av("W0.1", 8.125), av("W0.2", 0.0)};
  const auto frame = through_cdr(eco::v2x::to_message(avs, {"sim", "e7", 42, 21.0}));
  EXPECT_EQ(frame.simulation_id(), "sim");
  EXPECT_EQ(frame.episode_id(), "e7");
  EXPECT_EQ(frame.tick(), 42u);
  EXPECT_EQ(frame.time_s(), 21.0);
  ASSERT_EQ(frame.perceptions().size(), 2u);
  for (std::size_t i = 0; i < avs.size(); ++i) {
    eco::sumo::LocalPerception got;
    ASSERT_FALSE(eco::v2x::from_message(frame.perceptions()[i], got).has_value());
    EXPECT_EQ(got.vehicle_id, avs[i].vehicle_id);
    EXPECT_EQ(got.intersection_id, "C");
    EXPECT_EQ(got.signal_group, 3);
    EXPECT_EQ(got.perception.speed_m_s, avs[i].perception.speed_m_s);
    EXPECT_EQ(got.perception.distance_to_stop_line_m, 123.456789012345);
    EXPECT_EQ(got.perception.lane_index, 1);
    ASSERT_TRUE(got.perception.leader.has_value());
    EXPECT_EQ(got.perception.leader->gap_m, 17.5);
    EXPECT_EQ(got.perception.leader->speed_m_s, 6.25);
    EXPECT_FALSE(got.perception.follower.has_value());
    ASSERT_TRUE(got.perception.right_follower.has_value());
    EXPECT_EQ(got.perception.right_follower->gap_m, 4.0);
  }
}

TEST(V2xConvert, APerceptionUnfitToActOnIsRefusedWithItsVehicle) {
  const auto refusal = [](eco::sumo::LocalPerception l) {
    const auto frame = eco::v2x::to_message({l}, {"sim", "e", 1, 0.5});
    eco::sumo::LocalPerception got;
    return eco::v2x::from_message(frame.perceptions()[0], got);
  };
  EXPECT_FALSE(refusal(av("W1", 5.0)).has_value());
  const auto nan = refusal(av("W1", std::numeric_limits<double>::quiet_NaN()));
  ASSERT_TRUE(nan.has_value());
  EXPECT_NE(nan->find("W1"), std::string::npos);
  EXPECT_NE(nan->find("non-finite"), std::string::npos);
  EXPECT_TRUE(refusal(av("W1", -1.0)).has_value());
  EXPECT_TRUE(refusal(av("", 5.0)).has_value());
  auto no_limit = av("W1", 5.0);
  no_limit.perception.speed_limit_m_s = 0.0;
  EXPECT_TRUE(refusal(no_limit).has_value());
  auto bad_leader = av("W1", 5.0);
  bad_leader.perception.leader->gap_m = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(refusal(bad_leader).has_value());
}

TEST(V2xConvert, ACommandIsValidOnlyForItsTickFiniteAndWithinTheLimits) {
  eco_msgs::control::ActuationCommand c;
  c.vehicle_id("W1");
  c.tick(7);
  c.accel_m_s2(1.5);
  EXPECT_FALSE(eco::v2x::check_command(c, 7, 2.6, 4.5).has_value());
  EXPECT_TRUE(eco::v2x::check_command(c, 8, 2.6, 4.5).has_value());  // stale tick
  c.accel_m_s2(3.0);
  EXPECT_TRUE(eco::v2x::check_command(c, 7, 2.6, 4.5).has_value());
  c.accel_m_s2(-4.6);
  EXPECT_TRUE(eco::v2x::check_command(c, 7, 2.6, 4.5).has_value());
  c.accel_m_s2(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(eco::v2x::check_command(c, 7, 2.6, 4.5).has_value());
  c.defer(true);  // left to the driver model: its acceleration is not used
  EXPECT_FALSE(eco::v2x::check_command(c, 7, 2.6, 4.5).has_value());
}

TEST(V2xConvert, ASignalControllerOutsideAnyRealPlanIsRefused) {
  const eco::spat::ControllerState real{
      "C", {{{27, "GGgrrr"}, {3, "yyyrrr"}, {25, "rrrGGg"}, {3, "rrryyy"}}}, 0, 127.0};
  const auto refusal = [](const eco_msgs::sim::SignalController& m) {
    eco::spat::ControllerState state;
    return eco::v2x::from_message(m, state);
  };
  const auto message = eco::v2x::to_message(real, 200, 100.0);
  EXPECT_FALSE(refusal(message).has_value());
  auto far = message;  // a switch beyond any phase: SPaT would never be computed
  far.next_switch_s(1e20);
  EXPECT_TRUE(refusal(far).has_value());
  auto instant = message;  // phases too short to move the clock
  instant.phase_durations_s()[1] = 1e-12;
  EXPECT_TRUE(refusal(instant).has_value());
  auto ragged = message;
  ragged.phase_states()[2] = "rr";
  EXPECT_TRUE(refusal(ragged).has_value());
  auto beyond = message;
  beyond.phase_index(4);
  EXPECT_TRUE(refusal(beyond).has_value());
}

}  // namespace
