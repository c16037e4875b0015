#pragma once
// A topic's writer or reader QoS from its XML profile (as eco::dds::Writer and Reader take it),
// with inconsistent resource limits repaired: Fast DDS refuses to create an entity whose
// max_samples is below max_instances × max_samples_per_instance, and several profiles of
// configs/dds are (20000 instances × 16 or 64 samples against max_samples 200000). max_samples
// is raised to the product, with one warning per topic, so the profile's depth and instance
// count hold.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

#include "dds/participant.hpp"

namespace eco::fleet_monitor {

// True when the limits had to be changed.
bool make_allocation_consistent(eprosima::fastdds::dds::ResourceLimitsQosPolicy& limits);

eprosima::fastdds::dds::DataWriterQos writer_qos(dds::Participant& participant,
                                                 const std::string& topic);
eprosima::fastdds::dds::DataReaderQos reader_qos(dds::Participant& participant,
                                                 const std::string& topic);

}  // namespace eco::fleet_monitor
