#pragma once

// One process's DDS entities: a participant (from the XML profiles only, see ParticipantFactory),
// one publisher, one subscriber, the topics and the endpoints, each endpoint with its own status
// listener. Set-up throws; Writer::Write and Reader::Take do not, and are what the loop calls.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "wmr/app/exit_code.hpp"
#include "wmr/dds/endpoint_status.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/dds/participant_watch.hpp"
#include "wmr/dds/topic_traits.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class Publisher;
class Subscriber;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace wmr::dds {

// Waits until pred() holds or timeout passes (polling every millisecond). Set-up/test helper.
bool WaitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

// A typed handle to a DataWriter owned by a Node; valid while the Node lives. Cheap to copy.
template <class T>
class Writer {
 public:
  Writer() = default;
  // Publishes one sample (instance = its key). Returns false if Fast DDS refused it. Does not
  // allocate for our bounded types; never throws.
  bool Write(const T& sample) noexcept {
    // DataWriter::write takes void* but does not modify the sample.
    return writer_ != nullptr && writer_->write(const_cast<T*>(&sample));
  }
  const EndpointStatus& status() const noexcept { return *status_; }
  eprosima::fastdds::dds::DataWriter* get() const noexcept { return writer_; }
  // Waits until at least `readers` readers are matched. Set-up/test helper.
  bool WaitForMatched(std::int32_t readers, std::chrono::milliseconds timeout) const {
    return WaitUntil([&] { return status_->matched() >= readers; }, timeout);
  }

 private:
  friend class Node;
  Writer(eprosima::fastdds::dds::DataWriter* w, const EndpointStatus* s) : writer_(w), status_(s) {}
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  const EndpointStatus* status_ = nullptr;
};

// A typed handle to a DataReader owned by a Node; valid while the Node lives. Cheap to copy.
template <class T>
class Reader {
 public:
  Reader() = default;
  // Takes the next unread valid sample (any instance) into `out`; false if there is none.
  // Never throws; does not allocate for our bounded types.
  bool Take(T& out, eprosima::fastdds::dds::SampleInfo* info = nullptr) noexcept {
    if (reader_ == nullptr) return false;
    eprosima::fastdds::dds::SampleInfo local;
    eprosima::fastdds::dds::SampleInfo& si = info != nullptr ? *info : local;
    while (reader_->take_next_sample(&out, &si) == ReturnCode::RETCODE_OK) {
      if (si.valid_data) return true;  // skip dispose/unregister notifications
    }
    return false;
  }
  // Blocks until an unread sample is available or timeout passes.
  bool WaitForData(std::chrono::nanoseconds timeout) noexcept {
    const auto ns = timeout.count();
    return reader_ != nullptr && reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(
                                     static_cast<std::int32_t>(ns / 1'000'000'000),
                                     static_cast<std::uint32_t>(ns % 1'000'000'000)));
  }
  const EndpointStatus& status() const noexcept { return *status_; }
  eprosima::fastdds::dds::DataReader* get() const noexcept { return reader_; }
  bool WaitForMatched(std::int32_t writers, std::chrono::milliseconds timeout) const {
    return WaitUntil([&] { return status_->matched() >= writers; }, timeout);
  }

 private:
  using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;
  friend class Node;
  Reader(eprosima::fastdds::dds::DataReader* r, const EndpointStatus* s) : reader_(r), status_(s) {}
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  const EndpointStatus* status_ = nullptr;
};

// What Node::Quiesce found: the reliable writers whose readers had not acknowledged everything
// within the budget (by topic), and how many samples were removed from the writers' histories.
struct QuiesceReport {
  struct Wait {
    std::string topic;
    double waited_ms = 0.0;
    bool acknowledged = false;
  };
  std::vector<Wait> waits;  // one per reliable writer, in the order waited for
  std::vector<std::string> unacknowledged_writers;
  std::size_t samples_cleared = 0;
};

// writer->wait_for_acknowledgments for `timeout` (0: returns at once, acknowledged only if
// nothing is outstanding); true if every matched reader acknowledged everything written.
bool WaitForAcknowledgments(eprosima::fastdds::dds::DataWriter* writer,
                            std::chrono::nanoseconds timeout) noexcept;

// The exit status of a process whose DDS teardown did not return within Node's bound.
inline constexpr int kExitTeardownHung = app::ToInt(app::ExitCode::kTeardownHung);

class Node {
 public:
  // Quiesce's budget in the destructor, and the bound on deleting the entities after it.
  static constexpr std::chrono::milliseconds kQuiesceBudget{500};
  static constexpr std::chrono::milliseconds kTeardownBound{3000};

  // Creates the participant (factory.Create()), a publisher and a subscriber. Throws
  // std::runtime_error.
  explicit Node(const ParticipantFactory& factory);
  // Quiesce(app::StopAckWait(kQuiesceBudget)), then deletes every contained entity, then the
  // participant, then the listeners. If Fast DDS does not return within kTeardownBound, the process
  // says so on stderr and exits with kExitTeardownHung instead of hanging.
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;
  Node(Node&&) = delete;
  Node& operator=(Node&&) = delete;

  // A writer of T's topic with the XML profile for `variant`. `on_event` gets the endpoint's QoS
  // events (see EndpointCallback). Throws std::runtime_error if the profile is missing or the
  // writer cannot be created.
  template <class T>
  Writer<T> CreateWriter(QosVariant variant = QosVariant::kDefault,
                         EndpointCallback on_event = {}) {
    return CreateWriterWithProfile<T>(ProfileName<T>(EndpointRole::kWriter, variant),
                                      std::move(on_event));
  }
  template <class T>
  Writer<T> CreateWriterWithProfile(const std::string& profile, EndpointCallback on_event = {}) {
    auto* topic = TopicFor<T>();
    auto [writer, status] = MakeWriter(topic, profile, std::move(on_event));
    return Writer<T>(writer, status);
  }

  // A reader of T's topic; `on_data` (optional) runs on the Fast DDS thread when data arrives.
  template <class T>
  Reader<T> CreateReader(QosVariant variant = QosVariant::kDefault, EndpointCallback on_event = {},
                         std::function<void()> on_data = {}) {
    return CreateReaderWithProfile<T>(ProfileName<T>(EndpointRole::kReader, variant),
                                      std::move(on_event), std::move(on_data));
  }
  template <class T>
  Reader<T> CreateReaderWithProfile(const std::string& profile, EndpointCallback on_event = {},
                                    std::function<void()> on_data = {}) {
    auto* topic = TopicFor<T>();
    auto [reader, status] = MakeReader(topic, profile, std::move(on_event), std::move(on_data));
    return Reader<T>(reader, status);
  }

  eprosima::fastdds::dds::DomainParticipant& participant() const noexcept { return *participant_; }
  // The other participants this one discovered, authenticated and refused (participant_watch.hpp).
  ParticipantCounts participants() const { return watch_->counts(); }

  // Quiets every writer before deletion: waits (within `budget`, shared by all) for each reliable
  // writer's samples to be acknowledged by its readers, then empties every writer's history.
  // After it, writes still work; the destructor calls it. Never throws.
  QuiesceReport Quiesce(std::chrono::milliseconds budget) noexcept;

 private:
  template <class T>
  eprosima::fastdds::dds::Topic* TopicFor() {
    return GetOrCreateTopic(std::string{TopicTraits<T>::kTopic}, [] {
      return eprosima::fastdds::dds::TypeSupport(new typename TopicTraits<T>::PubSubType());
    });
  }
  eprosima::fastdds::dds::Topic* GetOrCreateTopic(
      const std::string& name,
      const std::function<eprosima::fastdds::dds::TypeSupport()>& make_type);
  std::pair<eprosima::fastdds::dds::DataWriter*, const EndpointStatus*> MakeWriter(
      eprosima::fastdds::dds::Topic* topic, const std::string& profile, EndpointCallback on_event);
  std::pair<eprosima::fastdds::dds::DataReader*, const EndpointStatus*> MakeReader(
      eprosima::fastdds::dds::Topic* topic, const std::string& profile, EndpointCallback on_event,
      std::function<void()> on_data);

  // Listeners are declared before the participant so that they are destroyed after it.
  std::vector<std::unique_ptr<EndpointStatus>> statuses_;
  std::vector<std::unique_ptr<WriterListener>> writer_listeners_;
  std::vector<std::unique_ptr<ReaderListener>> reader_listeners_;
  std::unique_ptr<ParticipantWatch> watch_;
  std::string profiles_file_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
};

}  // namespace wmr::dds
