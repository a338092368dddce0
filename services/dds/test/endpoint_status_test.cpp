// The listeners' bookkeeping, driven directly with Fast DDS status structs (no participant).

#include "wmr/dds/endpoint_status.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace wmr::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

TEST(EndpointStatusTest, WriterEventsAreCountedAndForwarded) {
  std::vector<EndpointEvent> events;
  EndpointStatus status("wmr/sensor", [&](const EndpointEvent& e) { events.push_back(e); });
  WriterListener listener(status);

  fdds::OfferedDeadlineMissedStatus deadline;
  deadline.total_count = 3;
  deadline.total_count_change = 3;
  listener.on_offered_deadline_missed(nullptr, deadline);
  deadline.total_count = 5;
  deadline.total_count_change = 2;
  listener.on_offered_deadline_missed(nullptr, deadline);

  fdds::LivelinessLostStatus lost;
  lost.total_count = 1;
  lost.total_count_change = 1;
  listener.on_liveliness_lost(nullptr, lost);

  fdds::PublicationMatchedStatus matched;
  matched.current_count = 2;
  matched.current_count_change = 2;
  listener.on_publication_matched(nullptr, matched);

  const EndpointCounts c = status.counts();
  EXPECT_EQ(c.deadline_missed, 5U);
  EXPECT_EQ(c.liveliness_lost, 1U);
  EXPECT_EQ(c.matched, 2);
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].kind, EndpointEventKind::kOfferedDeadlineMissed);
  EXPECT_EQ(events[1].total_count, 5);
  EXPECT_EQ(events[1].change, 2);
  EXPECT_EQ(events[1].topic, "wmr/sensor");
  EXPECT_EQ(events[2].kind, EndpointEventKind::kLivelinessLost);
  EXPECT_EQ(events[3].kind, EndpointEventKind::kMatched);
}

TEST(EndpointStatusTest, ReaderEventsAreCounted) {
  EndpointStatus status("wmr/command");
  int data_calls = 0;
  ReaderListener listener(status, [&] { ++data_calls; });

  eprosima::fastrtps::RequestedDeadlineMissedStatus deadline;
  deadline.total_count = 4;
  deadline.total_count_change = 4;
  listener.on_requested_deadline_missed(nullptr, deadline);

  // A writer comes alive, then goes not-alive, then comes back.
  eprosima::fastrtps::LivelinessChangedStatus live;
  live.alive_count = 1;
  live.alive_count_change = 1;
  listener.on_liveliness_changed(nullptr, live);
  live = {};
  live.alive_count_change = -1;
  live.not_alive_count = 1;
  live.not_alive_count_change = 1;
  listener.on_liveliness_changed(nullptr, live);
  live = {};
  live.alive_count = 1;
  live.alive_count_change = 1;
  live.not_alive_count_change = -1;
  listener.on_liveliness_changed(nullptr, live);

  fdds::SampleLostStatus sample_lost;
  sample_lost.total_count = 7;
  sample_lost.total_count_change = 7;
  listener.on_sample_lost(nullptr, sample_lost);

  fdds::RequestedIncompatibleQosStatus incompatible;
  incompatible.total_count = 1;
  incompatible.total_count_change = 1;
  listener.on_requested_incompatible_qos(nullptr, incompatible);

  listener.on_data_available(nullptr);
  listener.on_data_available(nullptr);

  const EndpointCounts c = status.counts();
  EXPECT_EQ(c.deadline_missed, 4U);
  EXPECT_EQ(c.writers_lost, 1U);
  EXPECT_EQ(c.writers_recovered, 2U);
  EXPECT_EQ(c.samples_lost, 7U);
  EXPECT_EQ(c.incompatible_qos, 1U);
  EXPECT_EQ(c.data_available, 2U);
  EXPECT_EQ(data_calls, 2);
}

TEST(EndpointStatusTest, CallbackExceptionsAreContained) {
  EndpointStatus status("wmr/health", [](const EndpointEvent&) {
    throw std::runtime_error("a callback that throws");
  });
  WriterListener listener(status);
  fdds::OfferedDeadlineMissedStatus deadline;
  deadline.total_count = 1;
  deadline.total_count_change = 1;
  EXPECT_NO_THROW(listener.on_offered_deadline_missed(nullptr, deadline));
  EXPECT_EQ(status.counts().deadline_missed, 1U);
  EXPECT_EQ(status.counts().callback_errors, 1U);
}

}  // namespace
}  // namespace wmr::dds
