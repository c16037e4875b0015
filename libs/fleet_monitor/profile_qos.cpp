#include "fleet_monitor/profile_qos.hpp"

#include <iostream>

namespace eco::fleet_monitor {
namespace {

using eprosima::fastrtps::types::ReturnCode_t;

void warn(const std::string& topic, const eprosima::fastdds::dds::ResourceLimitsQosPolicy& l) {
  std::cerr << "eco-emission-monitor: warning: the QoS profile of " << topic
            << " has max_samples below max_instances x max_samples_per_instance; using "
               "max_samples "
            << l.max_samples << "\n";
}

}  // namespace

bool make_allocation_consistent(eprosima::fastdds::dds::ResourceLimitsQosPolicy& l) {
  // Non-positive values mean "unlimited" and cannot be inconsistent.
  if (l.max_samples <= 0 || l.max_instances <= 0 || l.max_samples_per_instance <= 0) return false;
  const long long needed = static_cast<long long>(l.max_instances) * l.max_samples_per_instance;
  if (needed <= l.max_samples) return false;
  l.max_samples = needed > INT32_MAX ? INT32_MAX : static_cast<int32_t>(needed);
  return true;
}

eprosima::fastdds::dds::DataWriterQos writer_qos(dds::Participant& participant,
                                                 const std::string& topic) {
  eprosima::fastdds::dds::DataWriterQos qos;
  if (participant.publisher()->get_datawriter_qos_from_profile(topic, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw dds::DdsError("no data_writer profile '" + topic + "' in the DDS profiles");
  }
  if (make_allocation_consistent(qos.resource_limits())) warn(topic, qos.resource_limits());
  return qos;
}

eprosima::fastdds::dds::DataReaderQos reader_qos(dds::Participant& participant,
                                                 const std::string& topic) {
  eprosima::fastdds::dds::DataReaderQos qos;
  if (participant.subscriber()->get_datareader_qos_from_profile(topic, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw dds::DdsError("no data_reader profile '" + topic + "' in the DDS profiles");
  }
  if (make_allocation_consistent(qos.resource_limits())) warn(topic, qos.resource_limits());
  return qos;
}

}  // namespace eco::fleet_monitor
