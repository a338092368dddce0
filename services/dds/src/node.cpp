#include "wmr/dds/node.hpp"

#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "wmr/app/child_process.hpp"
#include "wmr/app/log.hpp"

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
    : watch_(std::make_unique<ParticipantWatch>(factory.secured())),
      profiles_file_(factory.profiles().file.string()),
      participant_(factory.Create(watch_.get())) {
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

// Ends the process with a clear message when Fast DDS does not return from deleting the
// entities within `bound` (services/dds/README.md, "Teardown"): a process whose work is done must
// not linger.
class TeardownBound {
 public:
  explicit TeardownBound(std::chrono::milliseconds bound)
      : thread_([this, bound] {
          std::unique_lock lock(mutex_);
          if (!cv_.wait_for(lock, bound, [this] { return done_; })) {
            std::fprintf(stderr,
                         "wmr::dds::Node: Fast DDS did not finish deleting this process's DDS "
                         "entities within %lld ms; exiting with status %d instead of hanging\n",
                         static_cast<long long>(bound.count()), kExitTeardownHung);
            std::fflush(stderr);
            _exit(kExitTeardownHung);
          }
        }) {}
  ~TeardownBound() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    cv_.notify_one();
    thread_.join();
  }
  TeardownBound(const TeardownBound&) = delete;
  TeardownBound& operator=(const TeardownBound&) = delete;

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

Node::~Node() {
  if (const ParticipantCounts c = watch_->counts(); c.unauthenticated > 0 || c.refused > 0) {
    std::string guids;
    for (const auto& g : c.unauthenticated_guids) guids += " " + g;
    WMR_LOG_WARN(
        "DDS Security: %llu participant(s) discovered that never authenticated:%s "
        "(%llu handshake(s) refused)",
        static_cast<unsigned long long>(c.unauthenticated), guids.c_str(),
        static_cast<unsigned long long>(c.refused));
  }
  Quiesce(app::StopAckWait(kQuiesceBudget));
  // Endpoints, then publisher/subscriber, then topics (delete_contained_entities does it in that
  // order), then the participant; the listeners (members) go last, after nothing can call them.
  TeardownBound bound(kTeardownBound);
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

bool WaitForAcknowledgments(fdds::DataWriter* writer, std::chrono::nanoseconds timeout) noexcept {
  if (writer == nullptr) return true;
  const std::int64_t ns = std::max<std::int64_t>(timeout.count(), 0);
  return writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
             static_cast<std::int32_t>(ns / 1'000'000'000),
             static_cast<std::uint32_t>(ns % 1'000'000'000))) == ReturnCode_t::RETCODE_OK;
}

QuiesceReport Node::Quiesce(std::chrono::milliseconds budget) noexcept {
  QuiesceReport report;
  std::vector<fdds::DataWriter*> writers;
  if (publisher_ == nullptr || !publisher_->get_datawriters(writers)) return report;
  const auto end = std::chrono::steady_clock::now() + budget;
  for (fdds::DataWriter* w : writers) {
    if (w->get_qos().reliability().kind != fdds::RELIABLE_RELIABILITY_QOS) continue;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
        end - std::chrono::steady_clock::now());
    const auto t0 = std::chrono::steady_clock::now();
    const bool acked = WaitForAcknowledgments(w, left);
    const double waited_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    report.waits.push_back({w->get_topic()->get_name(), waited_ms, acked});
    if (!acked) report.unacknowledged_writers.push_back(w->get_topic()->get_name());
  }
  // An empty history before deletion: Fast DDS 2.9.1 releases a deleted writer's changes while
  // its heartbeat event can still scan them, and the scan never ends (services/dds/README.md).
  for (fdds::DataWriter* w : writers) {
    std::size_t removed = 0;
    if (w->clear_history(&removed) == ReturnCode_t::RETCODE_OK) report.samples_cleared += removed;
  }
  return report;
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
