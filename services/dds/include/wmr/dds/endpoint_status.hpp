#pragma once

// Status listeners for EVERY DataWriter and DataReader. They count the QoS events a process acts
// on (deadline missed, liveliness lost, samples lost, incompatible QoS) in atomics that the loop
// can read without locks, and forward each event to an optional callback so that a process can
// enter its safe state.
//
// Listeners sit on the endpoints, not on the participant: an event is delivered to the most
// specific listener whose mask enables it, and Fast DDS 2.9.1 has a known crash when a deadline
// event is caught only by a participant listener. Node creates the participant, publisher and
// subscriber without listeners.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

namespace wmr::dds {

enum class EndpointEventKind {
  kOfferedDeadlineMissed,    // writer: an instance was not written within its deadline
  kRequestedDeadlineMissed,  // reader: an instance was not received within its deadline
  kLivelinessLost,           // writer: it failed to assert its liveliness within the lease
  kLivelinessChanged,        // reader: a matched writer became alive or not alive
  kSampleLost,               // reader: a sample never arrived (gap in the writer's sequence)
  kSampleRejected,           // reader: a sample arrived but the history had no room
  kIncompatibleQos,          // a remote endpoint of the topic was not matched because of its QoS
  kMatched,                  // the number of matched remote endpoints changed
};
std::string_view ToString(EndpointEventKind kind) noexcept;

struct EndpointEvent {
  EndpointEventKind kind{};
  std::string_view topic;
  std::int32_t total_count = 0;  // the status's running total (current_count for kMatched)
  std::int32_t change = 0;       // change since the previous event of this kind
  // Reader, kLivelinessChanged and kMatched: the remote writer concerned (its GUID, prefix then
  // entity id: Fast DDS's last_publication_handle). For kLivelinessChanged, change > 0 means a
  // writer went not alive.
  bool has_remote = false;
  std::array<std::uint8_t, 16> remote{};
};

// Called on a Fast DDS thread: keep it short, non-blocking and thread-safe. Exceptions it throws
// are caught and counted (callback_errors), never propagated into Fast DDS.
using EndpointCallback = std::function<void(const EndpointEvent&)>;

// A copy of the counters at one moment (each field read atomically; the set is not a snapshot).
struct EndpointCounts {
  std::uint64_t deadline_missed = 0;    // offered (writer) or requested (reader) deadline missed
  std::uint64_t liveliness_lost = 0;    // writer: liveliness lost events
  std::uint64_t writers_lost = 0;       // reader: matched writers that went not-alive
  std::uint64_t writers_recovered = 0;  // reader: writers that came (back) alive
  std::uint64_t samples_lost = 0;
  std::uint64_t samples_rejected = 0;
  std::uint64_t incompatible_qos = 0;
  std::uint64_t data_available = 0;  // reader: on_data_available calls
  std::uint64_t callback_errors = 0;
  std::int32_t matched = 0;  // remote endpoints matched now
  // Matches ever made (each remote endpoint that matched counts once per match): a writer that
  // DDS Security refused never adds to it.
  std::uint64_t matches_total = 0;
};

// The counters and the callback of one endpoint. Thread-safe; the getters are real-time safe.
class EndpointStatus {
 public:
  explicit EndpointStatus(std::string topic, EndpointCallback callback = {});
  EndpointStatus(const EndpointStatus&) = delete;
  EndpointStatus& operator=(const EndpointStatus&) = delete;

  const std::string& topic() const noexcept { return topic_; }
  EndpointCounts counts() const noexcept;
  std::uint64_t deadline_missed() const noexcept { return deadline_missed_.load(); }
  std::int32_t matched() const noexcept { return matched_.load(); }

  // Called by the listeners (and by unit tests).
  void OnDeadlineMissed(EndpointEventKind kind, std::int32_t total, std::int32_t change);
  void OnLivelinessLost(std::int32_t total, std::int32_t change);
  // `remote`: the writer concerned (Fast DDS's last_publication_handle), if known.
  void OnLivelinessChanged(std::int32_t alive_change, std::int32_t not_alive_change,
                           std::int32_t not_alive_count,
                           const std::array<std::uint8_t, 16>* remote = nullptr);
  void OnSampleLost(std::int32_t total, std::int32_t change);
  void OnSampleRejected(std::int32_t total, std::int32_t change);
  void OnIncompatibleQos(std::int32_t total, std::int32_t change);
  void OnMatched(std::int32_t current, std::int32_t change,
                 const std::array<std::uint8_t, 16>* remote = nullptr);
  void OnDataAvailable() noexcept { data_available_.fetch_add(1, std::memory_order_relaxed); }

 private:
  void Notify(EndpointEventKind kind, std::int32_t total, std::int32_t change,
              const std::array<std::uint8_t, 16>* remote = nullptr);

  std::string topic_;
  EndpointCallback callback_;
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
  std::atomic<std::uint64_t> writers_lost_{0};
  std::atomic<std::uint64_t> writers_recovered_{0};
  std::atomic<std::uint64_t> samples_lost_{0};
  std::atomic<std::uint64_t> samples_rejected_{0};
  std::atomic<std::uint64_t> incompatible_qos_{0};
  std::atomic<std::uint64_t> data_available_{0};
  std::atomic<std::uint64_t> callback_errors_{0};
  std::atomic<std::int32_t> matched_{0};
  std::atomic<std::uint64_t> matches_total_{0};
};

class WriterListener final : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterListener(EndpointStatus& status) : status_(status) {}
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& s) override;
  void on_offered_incompatible_qos(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& s) override;
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter* writer,
                          const eprosima::fastdds::dds::LivelinessLostStatus& s) override;

 private:
  EndpointStatus& status_;
};

class ReaderListener final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  // on_data_available, when given, runs on the Fast DDS thread after the count is bumped.
  explicit ReaderListener(EndpointStatus& status, std::function<void()> on_data = {})
      : status_(status), on_data_(std::move(on_data)) {}
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastrtps::RequestedDeadlineMissedStatus& s) override;
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader* reader,
                             const eprosima::fastrtps::LivelinessChangedStatus& s) override;
  void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                          const eprosima::fastrtps::SampleRejectedStatus& s) override;
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& s) override;

 private:
  EndpointStatus& status_;
  std::function<void()> on_data_;
};

}  // namespace wmr::dds
