// Two Nodes of one process over the shipped loopback profile (real UDP on 127.0.0.1: the
// intraprocess shortcut is off). Each test runs in a few seconds at most.

#include "wmr/dds/node.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <map>
#include <stdexcept>
#include <thread>
#include <utility>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "samples.hpp"
#include "test_support.hpp"
#include "wmr/dds/stamp.hpp"

namespace wmr::dds {
namespace {

using namespace std::chrono_literals;
namespace mt = wmr::msg::testing;

constexpr auto kMatchTimeout = 5s;

class NodeTest : public ::testing::Test {
 protected:
  void SetUp() override { testing::UseTransportEvenInProcess(); }
};

// Writes one sample per robot (two robots = two instances of the keyed topic) until the reader
// has one valid sample of each robot, then compares them bit for bit. Rewriting covers the
// BEST_EFFORT topics, where a datagram may be lost or sent before the reader matched.
template <class T, class Make>
void ExpectRoundTrip(Node& writer_node, Node& reader_node, Make make) {
  SCOPED_TRACE(std::string{TopicTraits<T>::kTopic});
  Writer<T> writer = writer_node.CreateWriter<T>();
  Reader<T> reader = reader_node.CreateReader<T>();
  ASSERT_TRUE(writer.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(reader.WaitForMatched(1, kMatchTimeout));

  const std::map<std::uint16_t, T> sent{{1, make(1)}, {2, make(2)}};
  std::map<std::uint16_t, T> received;
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (received.size() < sent.size() && std::chrono::steady_clock::now() < end) {
    for (const auto& [robot, sample] : sent) {
      if (!received.contains(robot)) {
        ASSERT_TRUE(writer.Write(sample));
      }
    }
    reader.WaitForData(20ms);
    T got;
    while (reader.Take(got)) received.insert_or_assign(got.robot_id(), got);
  }
  ASSERT_EQ(received.size(), 2U);
  for (const auto& [robot, sample] : sent) mt::ExpectBitEqual(received.at(robot), sample);
}

TEST_F(NodeTest, EveryTypeRoundTripsBitExactlyPerRobot) {
  ParticipantFactory factory(testing::IsolatedOptions());
  EXPECT_EQ(factory.profiles().source, ProfileSource::kShipped);
  EXPECT_EQ(factory.profiles().file.filename(), "loopback.xml");
  Node a(factory);
  Node b(factory);
  ExpectRoundTrip<msg::SensorSample>(a, b, [](auto r) { return mt::MakeSensorSample(r, 11 + r); });
  ExpectRoundTrip<msg::Command>(b, a, [](auto r) { return mt::MakeCommand(r, 21 + r); });
  ExpectRoundTrip<msg::GroundTruth>(a, b, [](auto r) { return mt::MakeGroundTruth(r, 31 + r); });
  ExpectRoundTrip<msg::ControllerState>(b, a,
                                        [](auto r) { return mt::MakeControllerState(r, 41 + r); });
  ExpectRoundTrip<msg::Health>(a, b,
                               [](auto r) { return mt::MakeHealth(r, "controller", 51 + r); });
}

TEST_F(NodeTest, ReaderCountsDeadlineMissedWhenTheWriterStops) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node a(factory);
  Node b(factory);
  std::atomic<int> reader_deadline_events{0};
  Writer<msg::SensorSample> writer = a.CreateWriter<msg::SensorSample>();
  Reader<msg::SensorSample> reader =
      b.CreateReader<msg::SensorSample>(QosVariant::kDefault, [&](const EndpointEvent& e) {
        if (e.kind == EndpointEventKind::kRequestedDeadlineMissed) ++reader_deadline_events;
      });
  ASSERT_TRUE(writer.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(reader.WaitForMatched(1, kMatchTimeout));

  // Publish faster than the 10 ms deadline until the reader has seen the instance (the deadline
  // is per instance and starts with its first sample), then stop.
  msg::SensorSample s = mt::MakeSensorSample(1, 1);
  msg::SensorSample got;
  bool seen = false;
  for (int i = 0; i < 500 && !seen; ++i) {
    s.seq(static_cast<std::uint64_t>(i));
    s.stamp_ns(MonotonicNowNs());
    ASSERT_TRUE(writer.Write(s));
    std::this_thread::sleep_for(2ms);
    while (reader.Take(got)) seen = true;
  }
  ASSERT_TRUE(seen);
  const std::uint64_t before = reader.status().deadline_missed();
  // Silence: 10 deadline periods. (We never assert that no deadline was missed while publishing:
  // a host stall of 20 ms makes one legitimately.)
  EXPECT_TRUE(WaitUntil([&] { return reader.status().deadline_missed() > before; }, 2s));
  EXPECT_GT(reader_deadline_events.load(), 0);
  // The writer side missed its offered deadline as well.
  EXPECT_TRUE(WaitUntil([&] { return writer.status().deadline_missed() > 0; }, 2s));
}

TEST_F(NodeTest, IncompatibleQosIsCountedOnBothSides) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node a(factory);
  Node b(factory);
  // A BEST_EFFORT writer cannot serve a RELIABLE (lockstep) reader.
  Writer<msg::Command> writer = a.CreateWriter<msg::Command>(QosVariant::kDefault);
  Reader<msg::Command> reader = b.CreateReader<msg::Command>(QosVariant::kLockstep);
  EXPECT_TRUE(WaitUntil([&] { return reader.status().counts().incompatible_qos > 0; }, 5s));
  EXPECT_TRUE(WaitUntil([&] { return writer.status().counts().incompatible_qos > 0; }, 5s));
  EXPECT_EQ(reader.status().matched(), 0);
}

TEST_F(NodeTest, LockstepPingPongLosesNothing) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node plant(factory);
  Node controller(factory);
  auto sensor_out = plant.CreateWriter<msg::SensorSample>(QosVariant::kLockstep);
  auto command_in = plant.CreateReader<msg::Command>(QosVariant::kLockstep);
  auto sensor_in = controller.CreateReader<msg::SensorSample>(QosVariant::kLockstep);
  auto command_out = controller.CreateWriter<msg::Command>(QosVariant::kLockstep);
  ASSERT_TRUE(sensor_out.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(command_out.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(sensor_in.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(command_in.WaitForMatched(1, kMatchTimeout));

  std::atomic<bool> stop{false};
  std::thread controller_thread([&] {
    msg::SensorSample s;
    msg::Command c = mt::MakeCommand(1, 5);
    while (!stop) {
      if (!sensor_in.WaitForData(50ms)) continue;
      while (sensor_in.Take(s)) {
        c.seq(s.seq());
        command_out.Write(c);
      }
    }
  });
  msg::SensorSample s = mt::MakeSensorSample(1, 6);
  msg::Command c;
  int answered = 0;
  constexpr int kSteps = 200;
  for (int k = 0; k < kSteps; ++k) {
    s.seq(static_cast<std::uint64_t>(k));
    ASSERT_TRUE(sensor_out.Write(s));
    // A reliable loop on loopback answers in well under a second even on a stalled VM; the
    // timeout only keeps a broken build from hanging.
    if (!command_in.WaitForData(2s)) break;
    ASSERT_TRUE(command_in.Take(c));
    EXPECT_EQ(c.seq(), static_cast<std::uint64_t>(k));
    ++answered;
  }
  stop = true;
  controller_thread.join();
  EXPECT_EQ(answered, kSteps);
}

// The endpoints get the QoS of idl/README.md's table: a typo in the XML would silently leave a
// policy at Fast DDS's default.
TEST_F(NodeTest, EndpointQosIsTheTablesQos) {
  namespace fdds = eprosima::fastdds::dds;
  using eprosima::fastrtps::Duration_t;
  ParticipantFactory factory(testing::IsolatedOptions());
  Node node(factory);
  const Duration_t k15ms(0, 15'000'000), k100ms(0, 100'000'000);

  const fdds::DataWriterQos sensor = node.CreateWriter<msg::SensorSample>().get()->get_qos();
  EXPECT_EQ(sensor.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sensor.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(sensor.history().depth, 1);
  EXPECT_EQ(sensor.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(sensor.deadline().period, k15ms);
  EXPECT_EQ(sensor.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_EQ(sensor.liveliness().lease_duration, k100ms);
  EXPECT_EQ(sensor.liveliness().announcement_period, Duration_t(0, 40'000'000));
  EXPECT_EQ(sensor.data_sharing().kind(), fdds::OFF);

  // Lockstep (idl/README.md, "Lockstep"): KEEP_ALL with a 512-sample window, a bounded blocking
  // write, 20 ms heartbeats, no deadline, no liveliness QoS (Fast DDS's default: infinite lease).
  const fdds::DataReaderQos command =
      node.CreateReader<msg::Command>(QosVariant::kLockstep).get()->get_qos();
  EXPECT_EQ(command.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(command.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(command.resource_limits().max_samples_per_instance, 512);
  EXPECT_EQ(command.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(command.deadline().period, eprosima::fastrtps::c_TimeInfinite);
  EXPECT_EQ(command.liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite);

  const fdds::DataWriterQos truth = node.CreateWriter<msg::GroundTruth>().get()->get_qos();
  EXPECT_EQ(truth.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(truth.history().depth, 100);
  EXPECT_EQ(truth.deadline().period, k15ms);
  EXPECT_EQ(truth.reliable_writer_qos().times.heartbeatPeriod, Duration_t(0, 50'000'000));

  for (const fdds::DataWriterQos& w :
       {node.CreateWriter<msg::SensorSample>(QosVariant::kLockstep).get()->get_qos(),
        node.CreateWriter<msg::Command>(QosVariant::kLockstep).get()->get_qos(),
        node.CreateWriter<msg::GroundTruth>(QosVariant::kLockstep).get()->get_qos(),
        node.CreateWriter<msg::ControllerState>(QosVariant::kLockstep).get()->get_qos()}) {
    EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(w.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
    EXPECT_EQ(w.resource_limits().max_samples_per_instance, 512);
    EXPECT_EQ(w.reliability().max_blocking_time, Duration_t(2, 0));
    EXPECT_EQ(w.reliable_writer_qos().times.heartbeatPeriod, Duration_t(0, 20'000'000));
    EXPECT_EQ(w.deadline().period, eprosima::fastrtps::c_TimeInfinite);
    EXPECT_EQ(w.liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite);
  }

  const fdds::DataReaderQos state = node.CreateReader<msg::ControllerState>().get()->get_qos();
  EXPECT_EQ(state.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(state.history().depth, 100);

  const fdds::DataWriterQos health = node.CreateWriter<msg::Health>().get()->get_qos();
  EXPECT_EQ(health.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(health.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(health.history().depth, 1);
  EXPECT_EQ(health.deadline().period, Duration_t(2, 0));
  EXPECT_EQ(health.liveliness().lease_duration, Duration_t(3, 0));
  EXPECT_EQ(health.reliable_writer_qos().times.heartbeatPeriod, Duration_t(0, 50'000'000));
}

TEST_F(NodeTest, MissingProfileThrowsWithItsName) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node a(factory);
  try {
    a.CreateWriterWithProfile<msg::SensorSample>("no_such_profile");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos) << e.what();
  }
  EXPECT_THROW(a.CreateReaderWithProfile<msg::SensorSample>("no_such_profile"), std::runtime_error);
}

TEST_F(NodeTest, UnknownParticipantProfileFallsBackToTheFilesDefault) {
  ParticipantOptions options;
  options.participant_profile = "no_such_participant";
  // The shipped file has a default participant profile, which is then used (and logged).
  ParticipantFactory factory(testing::IsolatedOptions(options), [](std::string_view) {});
  EXPECT_TRUE(factory.participant_profile().empty());
  Node a(factory);
}

// Quiesce: every sample acknowledged by a live reader, then the writer histories emptied, and the
// writer still usable. A KEEP_ALL lockstep writer holds what it wrote until Quiesce clears it.
TEST_F(NodeTest, QuiesceWaitsForAcknowledgmentsThenEmptiesTheHistories) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node a(factory);
  Node b(factory);
  Writer<msg::SensorSample> writer = a.CreateWriter<msg::SensorSample>(QosVariant::kLockstep);
  Reader<msg::SensorSample> reader = b.CreateReader<msg::SensorSample>(QosVariant::kLockstep);
  ASSERT_TRUE(writer.WaitForMatched(1, kMatchTimeout));
  ASSERT_TRUE(reader.WaitForMatched(1, kMatchTimeout));
  constexpr int kSamples = 50;
  for (int i = 0; i < kSamples; ++i) ASSERT_TRUE(writer.Write(mt::MakeSensorSample(1, i)));
  int taken = 0;
  const auto end = std::chrono::steady_clock::now() + 5s;
  msg::SensorSample got;
  while (taken < kSamples && std::chrono::steady_clock::now() < end) {
    reader.WaitForData(20ms);
    while (reader.Take(got)) ++taken;
  }
  ASSERT_EQ(taken, kSamples);

  const QuiesceReport q = a.Quiesce(2s);
  EXPECT_TRUE(q.unacknowledged_writers.empty());
  ASSERT_EQ(q.waits.size(), 1U);  // the one reliable writer of node a
  EXPECT_EQ(q.waits[0].topic, std::string{msg::kSensorTopic});
  EXPECT_TRUE(q.waits[0].acknowledged);
  EXPECT_EQ(q.samples_cleared, static_cast<std::size_t>(kSamples));
  EXPECT_EQ(a.Quiesce(2s).samples_cleared, 0U);                  // nothing left to clear
  EXPECT_TRUE(writer.Write(mt::MakeSensorSample(1, kSamples)));  // still usable
}

// A writer whose reader went away (matched when it wrote, or not): Quiesce returns within its
// budget either way (the test's own timeout is the bound) and still empties the history.
TEST_F(NodeTest, QuiesceEmptiesTheHistoryWhenTheReaderIsGone) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node a(factory);
  Writer<msg::SensorSample> writer = a.CreateWriter<msg::SensorSample>(QosVariant::kLockstep);
  {
    Node b(factory);
    b.CreateReader<msg::SensorSample>(QosVariant::kLockstep);
    ASSERT_TRUE(writer.WaitForMatched(1, kMatchTimeout));
  }
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(writer.Write(mt::MakeSensorSample(1, i)));
  const QuiesceReport q = a.Quiesce(300ms);
  EXPECT_EQ(q.samples_cleared, 5U);
  ASSERT_EQ(q.waits.size(), 1U);
}

}  // namespace
}  // namespace wmr::dds
