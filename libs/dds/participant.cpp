#include "dds/participant.hpp"

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <memory>
#include <mutex>

#include "dds/enclave_check.hpp"
#include "dds/security.hpp"

namespace eco::dds {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {
// The factory keeps loaded profiles process-wide: load each file once.
std::mutex g_profiles_mutex;
std::map<std::string, bool> g_loaded_profiles;

// Fast DDS logs to stdout from a thread of its own, where its lines cut into a service's output
// (a report line split in two by a security error): its diagnostics go to stderr instead.
void send_fast_dds_log_to_stderr() {
  static std::once_flag once;
  std::call_once(once, [] {
    using eprosima::fastdds::dds::Log;
    auto consumer = std::make_unique<eprosima::fastdds::dds::StdoutErrConsumer>();
    consumer->stderr_threshold(Log::Kind::Info);
    Log::ClearConsumers();
    Log::RegisterConsumer(std::move(consumer));
  });
}
}  // namespace

Participant::Participant(const ParticipantOptions& options) {
  send_fast_dds_log_to_stderr();
  auto* factory = DomainParticipantFactory::get_instance();
  {
    std::lock_guard lock(g_profiles_mutex);
    const std::string file = options.profiles.string();
    if (!g_loaded_profiles[file]) {
      if (!std::filesystem::exists(options.profiles)) {
        throw DdsError("DDS profile file " + file + " does not exist");
      }
      if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
        throw DdsError("DDS profile file " + file + " could not be loaded (malformed XML?)");
      }
      g_loaded_profiles[file] = true;
    }
  }
  eprosima::fastdds::dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("eco_participant", qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(options.profiles.string() + " has no participant profile 'eco_participant'");
  }
  qos.name(options.name);
  // Secure mode is one setting for the whole deployment: the keystore in the environment, each
  // participant's enclave chosen by its name.
  const auto keystore = keystore_from_environment();
  std::string enclave;
  if (keystore) {
    enclave = enclave_of(options.name);
    const EnclaveFiles files = enclave_files(*keystore, enclave);
    check_enclave(files);
    for (auto& [name, value] : security_properties(files)) {
      qos.properties().properties().emplace_back(name, value);
    }
  }
  participant_ = factory->create_participant(options.domain, qos);
  if (participant_ == nullptr) {
    if (keystore) {
      throw DdsError("cannot create a secure DDS participant for enclave '" + enclave +
                     "' of keystore " + keystore->string() +
                     " (Fast DDS refused its security files; its log above says why)");
    }
    throw DdsError("cannot create a DDS participant");
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    throw DdsError("cannot create a DDS publisher or subscriber");
  }
}

Participant::~Participant() {
  // Entities go in reverse order of creation; writers and readers are gone already.
  for (auto& [name, topic] : topics_) participant_->delete_topic(topic);
  participant_->delete_publisher(publisher_);
  participant_->delete_subscriber(subscriber_);
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

void Participant::delete_writer(eprosima::fastdds::dds::DataWriter* writer) {
  std::size_t removed = 0;
  writer->clear_history(&removed);
  publisher_->delete_datawriter(writer);
}

eprosima::fastdds::dds::Topic* Participant::topic(const std::string& name,
                                                  eprosima::fastdds::dds::TypeSupport type) {
  const auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) type.register_type(participant_);
  auto* topic =
      participant_->create_topic(name, type_name, eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic " + name);
  topics_[name] = topic;
  return topic;
}

}  // namespace eco::dds
