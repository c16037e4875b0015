// The generated DDS types: a sample survives CDR serialisation unchanged, and the key is the
// vehicle so that a keyed topic holds one instance per vehicle.
#include <gtest/gtest.h>

#include "idl/fleet.h"
#include "idl/fleetPubSubTypes.h"

namespace {

TEST(Idl, TripRecordRoundTripsThroughCdr) {
  eco_msgs::fleet::TripRecord trip;
  trip.vehicle_id("W0.17");
  trip.scenario_id("a0001-p20");
  trip.kind(eco_msgs::fleet::AV);
  trip.depart_s(30.0);
  trip.arrival_s(61.5);
  trip.co2_g(52.25);
  trip.stops(2);

  eco_msgs::fleet::TripRecordPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  ASSERT_TRUE(type.serialize(&trip, &payload));
  eco_msgs::fleet::TripRecord back;
  ASSERT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back, trip);
  EXPECT_TRUE(type.m_isGetKeyDefined);
}

}  // namespace
