#pragma once
// A DDS domain participant configured from the project's XML QoS profiles, with typed writers
// and readers whose QoS comes from the profile named after their topic.
#include <algorithm>
#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dds/checked_type.hpp"
#include "dds/delivery.hpp"
#include "dds/error.hpp"

namespace eco::dds {

struct ParticipantOptions {
  std::filesystem::path profiles;  // configs/dds/loopback.xml or udp.xml
  int domain = 0;
  std::string name;  // shown by DDS tools, e.g. "eco-simulator"
};

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of `type_name`, registering the type and creating the topic on first use.
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  // Deletes a writer of this participant's publisher, its history emptied first: Fast DDS 2.9
  // releases the samples of a writer being deleted while its periodic heartbeat may still walk
  // them, and a heartbeat caught there spins forever holding the writer's lock (seen with a
  // writer whose killed reader was still matched). An empty history leaves it nothing to walk.
  // A caller that wants its last samples delivered waits for them first
  // (Writer::wait_acknowledged).
  void delete_writer(eprosima::fastdds::dds::DataWriter* writer);

 private:
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

template <typename T, typename PubSubType>
class Writer {
 public:
  Writer(Participant& participant, const std::string& topic)
      : participant_(participant),
        writer_(participant.publisher()->create_datawriter_with_profile(
            participant.topic(topic,
                              eprosima::fastdds::dds::TypeSupport(new CheckedType<PubSubType>())),
            topic)) {
    if (writer_ == nullptr) throw DdsError("cannot create a writer on " + topic);
  }
  ~Writer() { participant_.delete_writer(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(const T& sample) { return writer_->write(const_cast<T*>(&sample)); }
  // Blocks until every matched reliable reader has acknowledged what was written (at once for a
  // best-effort writer), or `until` passes; true when they have. A process about to exit calls
  // it: its writer's repairs of lost samples end with it. A deadline, not a timeout, so that
  // waits on several writers share one budget.
  bool wait_acknowledged(std::chrono::steady_clock::time_point until) {
    const auto timeout =
        std::max(std::chrono::nanoseconds(until - std::chrono::steady_clock::now()),
                 std::chrono::nanoseconds(0));
    const auto s = std::chrono::duration_cast<std::chrono::seconds>(timeout);
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout - s);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(s.count()), static_cast<std::uint32_t>(ns.count()))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  std::size_t matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return static_cast<std::size_t>(status.current_count);
  }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

// How a reader's samples reach its thread. on_take: they wait in the DDS history until take().
// on_arrival: the receive thread takes them at once (ArrivalQueue), which halves the wake-ups of
// a thread blocked in wait(); for the readers a lockstep tick waits on.
enum class Delivery { on_take, on_arrival };

template <typename T, typename PubSubType>
class Reader {
 public:
  Reader(Participant& participant, const std::string& topic, Delivery delivery = Delivery::on_take)
      : Reader(participant, topic,
               delivery == Delivery::on_arrival ? std::make_unique<ArrivalQueue<T>>() : nullptr) {}
  // Every sample goes to `handle` on DDS's receive thread (SampleHandler); take() and wait()
  // see none.
  Reader(Participant& participant, const std::string& topic, std::function<void(const T&)> handle)
      : Reader(participant, topic, std::make_unique<SampleHandler<T>>(std::move(handle))) {}
  ~Reader() { participant_.subscriber()->delete_datareader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Every valid sample received since the last call.
  std::vector<T> take() {
    if (arrivals_) return arrivals_->take();
    std::vector<T> out;
    if (listener_) return out;  // a handler has them
    take_each<T>(reader_, [&](const T& sample) { out.push_back(sample); });
    return out;
  }
  // Blocks until a sample is unread or the timeout passes; true when one is. A reader that
  // delivers on_arrival polls for the first `spin` of it (ArrivalQueue::wait).
  bool wait(std::chrono::nanoseconds timeout,
            std::chrono::nanoseconds spin = std::chrono::nanoseconds::zero()) {
    if (arrivals_) return arrivals_->wait(timeout, spin);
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
  Reader(Participant& participant, const std::string& topic,
         std::unique_ptr<eprosima::fastdds::dds::DataReaderListener> listener)
      : participant_(participant),
        listener_(std::move(listener)),
        arrivals_(dynamic_cast<ArrivalQueue<T>*>(listener_.get())),
        reader_(participant.subscriber()->create_datareader_with_profile(
            participant.topic(topic,
                              eprosima::fastdds::dds::TypeSupport(new CheckedType<PubSubType>())),
            topic, listener_.get(),
            listener_ ? eprosima::fastdds::dds::StatusMask::data_available()
                      : eprosima::fastdds::dds::StatusMask::none())) {
    if (reader_ == nullptr) throw DdsError("cannot create a reader on " + topic);
    if (arrivals_) {
      arrivals_->set_capacity(
          static_cast<std::size_t>(std::max(reader_->get_qos().resource_limits().max_samples, 1)));
    }
  }

  Participant& participant_;
  // Outlives reader_, whose listener it is.
  std::unique_ptr<eprosima::fastdds::dds::DataReaderListener> listener_;
  ArrivalQueue<T>* arrivals_;  // listener_, when it is a queue
  eprosima::fastdds::dds::DataReader* reader_;
};

}  // namespace eco::dds
