#include "wmr/dds/endpoint_status.hpp"

#include <utility>

namespace wmr::dds {

std::string_view ToString(EndpointEventKind kind) noexcept {
  switch (kind) {
    case EndpointEventKind::kOfferedDeadlineMissed:
      return "offered deadline missed";
    case EndpointEventKind::kRequestedDeadlineMissed:
      return "requested deadline missed";
    case EndpointEventKind::kLivelinessLost:
      return "liveliness lost";
    case EndpointEventKind::kLivelinessChanged:
      return "liveliness changed";
    case EndpointEventKind::kSampleLost:
      return "sample lost";
    case EndpointEventKind::kSampleRejected:
      return "sample rejected";
    case EndpointEventKind::kIncompatibleQos:
      return "incompatible QoS";
    case EndpointEventKind::kMatched:
      return "matched";
  }
  return "?";
}

EndpointStatus::EndpointStatus(std::string topic, EndpointCallback callback)
    : topic_(std::move(topic)), callback_(std::move(callback)) {}

EndpointCounts EndpointStatus::counts() const noexcept {
  EndpointCounts c;
  c.deadline_missed = deadline_missed_.load();
  c.liveliness_lost = liveliness_lost_.load();
  c.writers_lost = writers_lost_.load();
  c.writers_recovered = writers_recovered_.load();
  c.samples_lost = samples_lost_.load();
  c.samples_rejected = samples_rejected_.load();
  c.incompatible_qos = incompatible_qos_.load();
  c.data_available = data_available_.load();
  c.callback_errors = callback_errors_.load();
  c.matched = matched_.load();
  c.matches_total = matches_total_.load();
  return c;
}

namespace {
// Status changes are non-negative for running totals; guard anyway against a negative change.
std::uint64_t Positive(std::int32_t change) {
  return change > 0 ? static_cast<std::uint64_t>(change) : 0U;
}
}  // namespace

void EndpointStatus::OnDeadlineMissed(EndpointEventKind kind, std::int32_t total,
                                      std::int32_t change) {
  deadline_missed_.fetch_add(Positive(change));
  Notify(kind, total, change);
}

void EndpointStatus::OnLivelinessLost(std::int32_t total, std::int32_t change) {
  liveliness_lost_.fetch_add(Positive(change));
  Notify(EndpointEventKind::kLivelinessLost, total, change);
}

void EndpointStatus::OnLivelinessChanged(std::int32_t alive_change, std::int32_t not_alive_change,
                                         std::int32_t not_alive_count,
                                         const std::array<std::uint8_t, 16>* remote) {
  // A writer going not-alive raises not_alive_count; coming (back) alive raises alive_count.
  writers_lost_.fetch_add(Positive(not_alive_change));
  writers_recovered_.fetch_add(Positive(alive_change));
  Notify(EndpointEventKind::kLivelinessChanged, not_alive_count, not_alive_change, remote);
}

void EndpointStatus::OnSampleLost(std::int32_t total, std::int32_t change) {
  samples_lost_.fetch_add(Positive(change));
  Notify(EndpointEventKind::kSampleLost, total, change);
}

void EndpointStatus::OnSampleRejected(std::int32_t total, std::int32_t change) {
  samples_rejected_.fetch_add(Positive(change));
  Notify(EndpointEventKind::kSampleRejected, total, change);
}

void EndpointStatus::OnIncompatibleQos(std::int32_t total, std::int32_t change) {
  incompatible_qos_.fetch_add(Positive(change));
  Notify(EndpointEventKind::kIncompatibleQos, total, change);
}

void EndpointStatus::OnMatched(std::int32_t current, std::int32_t change,
                               const std::array<std::uint8_t, 16>* remote) {
  matched_.store(current);
  matches_total_.fetch_add(Positive(change));
  Notify(EndpointEventKind::kMatched, current, change, remote);
}

void EndpointStatus::Notify(EndpointEventKind kind, std::int32_t total, std::int32_t change,
                            const std::array<std::uint8_t, 16>* remote) {
  if (!callback_) return;
  try {
    EndpointEvent e{kind, topic_, total, change};
    if (remote != nullptr) {
      e.has_remote = true;
      e.remote = *remote;
    }
    callback_(e);
  } catch (...) {
    // Never let an exception unwind into a Fast DDS thread.
    callback_errors_.fetch_add(1);
  }
}

// --- listeners --------------------------------------------------------------------------------

namespace {
// A publication handle is the writer's GUID (prefix, then entity id).
std::array<std::uint8_t, 16> HandleBytes(const eprosima::fastrtps::rtps::InstanceHandle_t& h) {
  std::array<std::uint8_t, 16> b{};
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = h.value[i];
  return b;
}
}  // namespace

namespace fdds = eprosima::fastdds::dds;

void WriterListener::on_publication_matched(fdds::DataWriter*,
                                            const fdds::PublicationMatchedStatus& s) {
  status_.OnMatched(s.current_count, s.current_count_change);
}
void WriterListener::on_offered_deadline_missed(fdds::DataWriter*,
                                                const fdds::OfferedDeadlineMissedStatus& s) {
  status_.OnDeadlineMissed(EndpointEventKind::kOfferedDeadlineMissed, s.total_count,
                           s.total_count_change);
}
void WriterListener::on_offered_incompatible_qos(fdds::DataWriter*,
                                                 const fdds::OfferedIncompatibleQosStatus& s) {
  status_.OnIncompatibleQos(s.total_count, s.total_count_change);
}
void WriterListener::on_liveliness_lost(fdds::DataWriter*, const fdds::LivelinessLostStatus& s) {
  status_.OnLivelinessLost(s.total_count, s.total_count_change);
}

void ReaderListener::on_data_available(fdds::DataReader*) {
  status_.OnDataAvailable();
  if (on_data_) on_data_();
}
void ReaderListener::on_subscription_matched(fdds::DataReader*,
                                             const fdds::SubscriptionMatchedStatus& s) {
  const std::array<std::uint8_t, 16> remote = HandleBytes(s.last_publication_handle);
  status_.OnMatched(s.current_count, s.current_count_change, &remote);
}
void ReaderListener::on_requested_deadline_missed(
    fdds::DataReader*, const eprosima::fastrtps::RequestedDeadlineMissedStatus& s) {
  status_.OnDeadlineMissed(EndpointEventKind::kRequestedDeadlineMissed, s.total_count,
                           s.total_count_change);
}
void ReaderListener::on_liveliness_changed(fdds::DataReader*,
                                           const eprosima::fastrtps::LivelinessChangedStatus& s) {
  const std::array<std::uint8_t, 16> remote = HandleBytes(s.last_publication_handle);
  status_.OnLivelinessChanged(s.alive_count_change, s.not_alive_count_change, s.not_alive_count,
                              &remote);
}
void ReaderListener::on_sample_rejected(fdds::DataReader*,
                                        const eprosima::fastrtps::SampleRejectedStatus& s) {
  status_.OnSampleRejected(s.total_count, s.total_count_change);
}
void ReaderListener::on_requested_incompatible_qos(fdds::DataReader*,
                                                   const fdds::RequestedIncompatibleQosStatus& s) {
  status_.OnIncompatibleQos(s.total_count, s.total_count_change);
}
void ReaderListener::on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) {
  status_.OnSampleLost(s.total_count, s.total_count_change);
}

}  // namespace wmr::dds
