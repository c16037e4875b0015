#pragma once
// eco::dds::Writer with a flush: the monitor's last report and trips, written just before it
// deletes its writers at shutdown, must reach the subscribers first (delete_datawriter does not
// wait for acknowledgements). QoS, as everywhere, from the profile named after the topic
// (repaired where inconsistent, see profile_qos.hpp); eco::dds::Reader is its reading side.
#include <chrono>
#include <string>

#include "dds/participant.hpp"
#include "fleet_monitor/profile_qos.hpp"

namespace eco::fleet_monitor {

template <typename T, typename PubSubType>
class AckedWriter {
 public:
  AckedWriter(dds::Participant& participant, const std::string& topic)
      : participant_(participant),
        writer_(participant.publisher()->create_datawriter(
            participant.topic(
                topic, eprosima::fastdds::dds::TypeSupport(new dds::CheckedType<PubSubType>())),
            writer_qos(participant, topic))) {
    if (writer_ == nullptr) throw dds::DdsError("cannot create a writer on " + topic);
  }
  ~AckedWriter() { participant_.delete_writer(writer_); }
  AckedWriter(const AckedWriter&) = delete;
  AckedWriter& operator=(const AckedWriter&) = delete;

  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  // Waits until every reliable reader acknowledged what was written; false on timeout.
  bool flush(std::chrono::milliseconds timeout) {
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - s);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<int32_t>(s.count()), static_cast<uint32_t>(ns.count()))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  std::size_t matched() const { return static_cast<std::size_t>(status().current_count); }
  // Readers matched since the writer was created, gone ones included: grows with each new
  // subscriber even while a dead one is still counted as matched (until its lease expires).
  std::size_t ever_matched() const { return static_cast<std::size_t>(status().total_count); }

 private:
  eprosima::fastdds::dds::PublicationMatchedStatus status() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status;
  }

  dds::Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

}  // namespace eco::fleet_monitor
