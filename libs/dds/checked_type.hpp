#pragma once
// A generated DDS type whose deserialisation refuses every malformed payload. fastddsgen's code
// turns only a too-short payload into a refusal; any other malformed field (a boolean byte
// that is neither 0 nor 1, a bad string) throws out of Fast DDS's take and would end the
// service on one forged packet. With this, such a sample is dropped like a short one.
#include <fastcdr/exceptions/Exception.h>

#include <exception>

namespace eco::dds {

template <typename PubSubType>
class CheckedType : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    } catch (const std::exception&) {
      return false;
    }
  }
};

}  // namespace eco::dds
