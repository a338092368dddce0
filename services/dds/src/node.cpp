#include "wmr/dds/node.hpp"

#include <stdexcept>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

namespace wmr::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::runtime_error Error(const std::string& what) {
  return std::runtime_error("wmr::dds::Node: " + what);
}

}  // namespace

bool WaitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

Node::Node(const ParticipantFactory& factory)
    : profiles_file_(factory.profiles().file.string()), participant_(factory.Create()) {
  // From here on the destructor does not run if we throw: clean up by hand.
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT, nullptr,
                                              fdds::StatusMask::none());
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT, nullptr,
                                                fdds::StatusMask::none());
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw Error("could not create the publisher or the subscriber");
  }
}

Node::~Node() {
  // Endpoints, then publisher/subscriber, then topics (delete_contained_entities does it in that
  // order), then the participant; the listeners (members) go last, after nothing can call them.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Node::GetOrCreateTopic(const std::string& name,
                                    const std::function<fdds::TypeSupport()>& make_type) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  fdds::TypeSupport type = make_type();
  const std::string type_name = type.get_type_name();
  // register_type returns OK also when the same type is already registered.
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw Error("could not register type '" + type_name + "'");
  }
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw Error("could not create topic '" + name + "'");
  topics_.emplace(name, topic);
  return topic;
}

std::pair<fdds::DataWriter*, const EndpointStatus*> Node::MakeWriter(fdds::Topic* topic,
                                                                     const std::string& profile,
                                                                     EndpointCallback on_event) {
  fdds::DataWriterQos probe;
  if (publisher_->get_datawriter_qos_from_profile(profile, probe) != ReturnCode_t::RETCODE_OK) {
    throw Error("no data_writer profile '" + profile + "' in '" + profiles_file_ +
                "' (config/dds/loopback.xml has the project's profiles)");
  }
  auto status = std::make_unique<EndpointStatus>(topic->get_name(), std::move(on_event));
  auto listener = std::make_unique<WriterListener>(*status);
  fdds::DataWriter* writer = publisher_->create_datawriter_with_profile(
      topic, profile, listener.get(), fdds::StatusMask::all());
  if (writer == nullptr) {
    throw Error("could not create a writer of '" + topic->get_name() + "' with profile '" +
                profile + "'");
  }
  const EndpointStatus* s = status.get();
  statuses_.push_back(std::move(status));
  writer_listeners_.push_back(std::move(listener));
  return {writer, s};
}

std::pair<fdds::DataReader*, const EndpointStatus*> Node::MakeReader(
    fdds::Topic* topic, const std::string& profile, EndpointCallback on_event,
    std::function<void()> on_data) {
  fdds::DataReaderQos probe;
  if (subscriber_->get_datareader_qos_from_profile(profile, probe) != ReturnCode_t::RETCODE_OK) {
    throw Error("no data_reader profile '" + profile + "' in '" + profiles_file_ +
                "' (config/dds/loopback.xml has the project's profiles)");
  }
  auto status = std::make_unique<EndpointStatus>(topic->get_name(), std::move(on_event));
  auto listener = std::make_unique<ReaderListener>(*status, std::move(on_data));
  fdds::DataReader* reader = subscriber_->create_datareader_with_profile(
      topic, profile, listener.get(), fdds::StatusMask::all());
  if (reader == nullptr) {
    throw Error("could not create a reader of '" + topic->get_name() + "' with profile '" +
                profile + "'");
  }
  const EndpointStatus* s = status.get();
  statuses_.push_back(std::move(status));
  reader_listeners_.push_back(std::move(listener));
  return {reader, s};
}

}  // namespace wmr::dds
