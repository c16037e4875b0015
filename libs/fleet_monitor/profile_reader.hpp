#pragma once
// eco::dds::Reader with the QoS of profile_qos.hpp: the topic's profile, its resource limits
// repaired where Fast DDS would refuse them, so that an inconsistent profile costs a warning
// instead of the monitor.
#include <chrono>
#include <string>
#include <vector>

#include "dds/participant.hpp"
#include "fleet_monitor/profile_qos.hpp"

namespace eco::fleet_monitor {

template <typename T, typename PubSubType>
class ProfileReader {
 public:
  ProfileReader(dds::Participant& participant, const std::string& topic)
      : participant_(participant),
        reader_(participant.subscriber()->create_datareader(
            participant.topic(topic, eprosima::fastdds::dds::TypeSupport(new PubSubType())),
            reader_qos(participant, topic))) {
    if (reader_ == nullptr) throw dds::DdsError("cannot create a reader on " + topic);
  }
  ~ProfileReader() { participant_.subscriber()->delete_datareader(reader_); }
  ProfileReader(const ProfileReader&) = delete;
  ProfileReader& operator=(const ProfileReader&) = delete;

  // Every valid sample received since the last call.
  std::vector<T> take() {
    std::vector<T> out;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) out.push_back(sample);
    }
    return out;
  }
  // Blocks until a sample is unread or the timeout passes; true when one is.
  bool wait(std::chrono::nanoseconds timeout) {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const auto ns = timeout - s;
    return reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(
        static_cast<int32_t>(s.count()), static_cast<uint32_t>(ns.count())));
  }
  std::size_t matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 private:
  dds::Participant& participant_;
  eprosima::fastdds::dds::DataReader* reader_;
};

}  // namespace eco::fleet_monitor
