// The recorder's pure parts: topic patterns, the bounded queue, seq gaps, CDR round trips and
// field tables, the swap-mode comparison, and comparing two recordings.

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "wmr/recorder/bounded_queue.hpp"
#include "wmr/recorder/command_compare.hpp"
#include "wmr/recorder/messages.hpp"
#include "wmr/recorder/recorder_control.hpp"
#include "wmr/recorder/recording.hpp"
#include "wmr/recorder/recording_compare.hpp"
#include "wmr/recorder/seq_tracker.hpp"
#include "wmr/recorder/snapshot_window.hpp"
#include "wmr/recorder/topic_filter.hpp"

namespace wmr::recorder {
namespace {

TEST(GlobMatch, StarsAndLiterals) {
  EXPECT_TRUE(GlobMatch("wmr/sensor", "wmr/sensor"));
  EXPECT_FALSE(GlobMatch("wmr/sensor", "wmr/sensors"));
  EXPECT_TRUE(GlobMatch("*", ""));
  EXPECT_TRUE(GlobMatch("*", "wmr/health"));
  EXPECT_TRUE(GlobMatch("wmr/*", "wmr/ground_truth"));
  EXPECT_TRUE(GlobMatch("*state", "wmr/controller_state"));
  EXPECT_FALSE(GlobMatch("*state", "wmr/controller_states"));
  EXPECT_TRUE(GlobMatch("wmr/*_*", "wmr/ground_truth"));
  EXPECT_FALSE(GlobMatch("wmr/*_*", "wmr/sensor"));
  EXPECT_TRUE(GlobMatch("**a*", "banana"));
  EXPECT_FALSE(GlobMatch("", "x"));
  EXPECT_TRUE(GlobMatch("", ""));
}

TEST(TopicFilter, AllowThenExclude) {
  EXPECT_TRUE(TopicFilter().Accepts("wmr/sensor"));
  const TopicFilter f({"wmr/*"}, {"wmr/health", "*command"});
  EXPECT_TRUE(f.Accepts("wmr/sensor"));
  EXPECT_FALSE(f.Accepts("wmr/health"));
  EXPECT_FALSE(f.Accepts("wmr/command"));
  EXPECT_FALSE(f.Accepts("other/sensor"));
  const TopicFilter only_exclude({}, {"wmr/health"});
  EXPECT_TRUE(only_exclude.Accepts("wmr/ground_truth"));
  EXPECT_FALSE(only_exclude.Accepts("wmr/health"));
}

TEST(BoundedQueue, FullQueueCountsOverflows) {
  BoundedQueue<int> q(2);
  EXPECT_TRUE(q.TryPush(1));
  EXPECT_TRUE(q.TryPush(2));
  EXPECT_FALSE(q.TryPush(3));
  EXPECT_EQ(q.overflows(), 1u);
  EXPECT_EQ(q.high_water(), 2u);
  EXPECT_EQ(q.Pop(std::chrono::milliseconds(0)), 1);
  EXPECT_TRUE(q.TryPush(4));
  q.Close();
  EXPECT_FALSE(q.TryPush(5));  // refused after Close, and counted
  EXPECT_EQ(q.overflows(), 2u);
  EXPECT_EQ(q.Pop(std::chrono::milliseconds(0)), 2);
  EXPECT_EQ(q.Pop(std::chrono::milliseconds(0)), 4);
  EXPECT_FALSE(q.Pop(std::chrono::milliseconds(10)).has_value());
  EXPECT_TRUE(q.closed_and_empty());
  EXPECT_THROW(BoundedQueue<int>(0), std::invalid_argument);
}

TEST(BoundedQueue, PopBatchTakesEverythingInOrder) {
  BoundedQueue<int> q(64);
  std::vector<int> out{99};
  EXPECT_EQ(q.PopBatch(out, std::chrono::milliseconds(0)), 0u);
  EXPECT_TRUE(out.empty());
  for (int i = 1; i <= 20; ++i) EXPECT_TRUE(q.TryPush(i));
  EXPECT_EQ(q.PopBatch(out, std::chrono::milliseconds(0)), 20u);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], i + 1);
  EXPECT_TRUE(q.TryPush(21));
  q.Close();
  EXPECT_EQ(q.PopBatch(out, std::chrono::hours(1)), 1u);  // Close wakes it: no hour-long wait
  EXPECT_EQ(out.front(), 21);
  EXPECT_TRUE(q.closed_and_empty());
}

// Three producers push 20000 items each into a queue of 64 while `pop` (one consumer step:
// how many items it took, 0 for none) drains it; every item is either taken or counted as an
// overflow, never lost or doubled.
template <class PopStep>
void ExpectEveryItemAccountedFor(PopStep pop) {
  BoundedQueue<int> q(64);
  constexpr int kPerProducer = 20000;
  std::vector<std::thread> producers;
  for (int p = 0; p < 3; ++p) {
    producers.emplace_back([&q] {
      for (int i = 0; i < kPerProducer; ++i) q.TryPush(i);
    });
  }
  std::uint64_t popped = 0;
  std::thread consumer([&] {
    while (true) {
      if (const std::size_t n = pop(q); n > 0) {
        popped += n;
      } else if (q.closed_and_empty()) {
        break;
      }
    }
  });
  for (auto& t : producers) t.join();
  q.Close();
  consumer.join();
  EXPECT_EQ(popped + q.overflows(), 3u * kPerProducer);
}

TEST(BoundedQueue, BatchConsumerAccountsForEveryItem) {
  std::vector<int> batch;
  ExpectEveryItemAccountedFor(
      [&batch](BoundedQueue<int>& q) { return q.PopBatch(batch, std::chrono::milliseconds(1)); });
}

TEST(BoundedQueue, ProducersAndConsumerAccountForEveryItem) {
  ExpectEveryItemAccountedFor([](BoundedQueue<int>& q) -> std::size_t {
    return q.Pop(std::chrono::milliseconds(10)) ? 1 : 0;
  });
}

TEST(SeqTracker, GapsPerRobot) {
  SeqTracker t;
  t.Add(1, 5);  // joined late: not a gap
  t.Add(1, 6);
  t.Add(1, 9);  // 7, 8 missing
  t.Add(2, 0);
  t.Add(2, 1);
  t.Add(1, 9);  // duplicate
  t.Add(1, 3);  // backwards
  EXPECT_EQ(t.counts().received, 7u);
  EXPECT_EQ(t.counts().gaps, 2u);
  EXPECT_EQ(t.counts().backwards, 2u);
}

msg::GroundTruth SomeTruth() {
  msg::GroundTruth g;
  g.robot_id(3);
  g.seq(42);
  g.t_s(0.42);
  g.x_m(0.1 + 0.2);
  g.phi_rad(-1e-300);
  g.safe_state(true);
  g.command_seq(41);
  return g;
}

TEST(Cdr, RoundTripWithEncapsulationHeader) {
  const msg::GroundTruth g = SomeTruth();
  const std::vector<std::byte> bytes = SerializeCdr(g);
  ASSERT_GE(bytes.size(), 4u);
  // CDR_LE encapsulation: 0x00 0x01, options 0x00 0x00.
  EXPECT_EQ(bytes[0], std::byte{0x00});
  EXPECT_EQ(bytes[1], std::byte{0x01});
  msg::GroundTruth back;
  ASSERT_TRUE(DeserializeCdr(bytes, back));
  EXPECT_TRUE(back == g);
  EXPECT_EQ(SerializeCdr(back), bytes);
}

TEST(Cdr, MalformedPayloadsAreRefusedNotThrown) {
  const std::vector<std::byte> bytes = SerializeCdr(SomeTruth());
  msg::GroundTruth out;
  EXPECT_FALSE(DeserializeCdr(std::span(bytes).first(2), out));
  EXPECT_FALSE(DeserializeCdr(std::span(bytes).first(bytes.size() / 2), out));
  msg::Health h;
  h.process("wmr-plant");
  h.message("x");
  std::vector<std::byte> hb = SerializeCdr(h);
  // Corrupt the length of the process string (after robot_id + padding) to something huge.
  for (std::size_t i = 8; i < 12 && i < hb.size(); ++i) hb[i] = std::byte{0x7f};
  msg::Health hout;
  EXPECT_FALSE(DeserializeCdr(hb, hout));
}

TEST(Csv, HeaderIsTheFieldsAndRowsReadBack) {
  EXPECT_EQ(CsvHeaderOf<msg::ControllerState>(),
            "robot_id,seq,t_s,stamp_ns,s1,s2,u1,u2,e1_dot,e3_dot,saturated");
  const std::string row = CsvRowOf(SomeTruth());
  EXPECT_EQ(row.rfind("3,42,0.42,0,0.30000000000000004,0,-1e-300,", 0), 0u) << row;
  msg::Health h;
  h.message("a,\"b\"");
  EXPECT_NE(CsvRowOf(h).find("\"a,\"\"b\"\"\""), std::string::npos);
}

msg::Command SomeCommand(std::uint64_t seq, double tau) {
  msg::Command c;
  c.robot_id(1);
  c.seq(seq);
  c.stamp_ns(static_cast<std::int64_t>(seq) * 7);
  c.tau_rw_nm(tau);
  c.tau_lw_nm(-tau);
  return c;
}

TEST(CompareCommands, IdenticalIgnoresStamps) {
  std::map<std::uint64_t, msg::Command> rec, live;
  for (std::uint64_t k = 0; k < 5; ++k) {
    rec[k] = SomeCommand(k, 0.1 * static_cast<double>(k));
    live[k] = SomeCommand(k, 0.1 * static_cast<double>(k));
    live[k].stamp_ns(12345);
  }
  const CommandComparison c = CompareCommands(rec, live);
  EXPECT_TRUE(c.identical());
  EXPECT_EQ(c.compared, 5u);
  EXPECT_EQ(c.fields.size(), 7u);
}

TEST(CompareCommands, FirstDivergenceMaxAndRms) {
  std::map<std::uint64_t, msg::Command> rec, live;
  for (std::uint64_t k = 0; k < 4; ++k) {
    rec[k] = SomeCommand(k, 1.0);
    live[k] = SomeCommand(k, k >= 2 ? 1.5 : 1.0);
  }
  live.erase(3);
  const CommandComparison c = CompareCommands(rec, live);
  EXPECT_FALSE(c.identical());
  EXPECT_EQ(c.first_divergent_seq, 2u);
  EXPECT_EQ(c.missing_live, 1u);
  EXPECT_EQ(c.compared, 3u);
  const FieldDifference& tau = c.fields[1];
  EXPECT_EQ(tau.field, "tau_rw_nm");
  EXPECT_DOUBLE_EQ(tau.max_abs, 0.5);
  EXPECT_DOUBLE_EQ(tau.rms, std::sqrt(0.25 / 3.0));
  EXPECT_EQ(tau.first_divergent_seq, 2u);
  EXPECT_EQ(c.fields[0].field, "mode");
  EXPECT_EQ(c.fields[0].differing, 0u);
  EXPECT_EQ(ToJson(c)["first_divergent_seq"], 2);
}

// Two channels, `n` messages each with seq 0..n-1 and a payload made of the seq; log times differ
// per file so that only the payload bytes can make them equal.
mcap::Recording TwoTopics(std::uint32_t n, mcap::Timestamp t0) {
  mcap::Recording r;
  r.channels.push_back({1, 1, "wmr/sensor", "cdr", {}});
  r.channels.push_back({2, 2, "wmr/health", "cdr", {}});
  for (std::uint32_t k = 0; k < n; ++k) {
    for (std::uint16_t c : {1, 2}) {
      r.messages.push_back(
          {c, k, t0 + k, t0 + k, {std::byte{0}, std::byte{1}, std::byte(k), std::byte(c)}});
    }
  }
  return r;
}

TEST(CompareRecordings, SameMessagesAtOtherTimesAndInOtherOrderAreTheSame) {
  const mcap::Recording a = TwoTopics(5, 1000);
  mcap::Recording b = TwoTopics(5, 99999);
  std::ranges::reverse(b.messages);
  std::swap(b.channels[0].id, b.channels[1].id);  // ids are per file; topics are compared
  for (auto& m : b.messages) m.channel_id = m.channel_id == 1 ? 2 : 1;
  const RecordingComparison c = CompareRecordings(a, b, TopicFilter());
  EXPECT_TRUE(c.same());
  ASSERT_EQ(c.topics.size(), 2u);
  EXPECT_EQ(c.topics[0].topic, "wmr/health");
  EXPECT_EQ(c.topics[1].identical, 5u);
  EXPECT_EQ(c.topics[1].messages_b, 5u);
  EXPECT_FALSE(c.topics[1].first_divergent_sequence.has_value());
}

TEST(CompareRecordings, AByteAMissingMessageAndAMissingTopicDiffer) {
  const mcap::Recording a = TwoTopics(5, 0);
  mcap::Recording b = TwoTopics(5, 0);
  b.messages[2 * 3].data[3] = std::byte{0x7f};  // wmr/sensor seq 3
  std::erase_if(b.messages, [](const mcap::Message& m) {
    return m.channel_id == 2 && m.sequence == 1;  // wmr/health seq 1
  });
  RecordingComparison c = CompareRecordings(a, b, TopicFilter());
  EXPECT_FALSE(c.same());
  const TopicComparison& health = c.topics[0];
  EXPECT_EQ(health.only_a, 1u);
  EXPECT_EQ(health.only_b, 0u);
  EXPECT_EQ(health.first_divergent_sequence, 1u);
  const TopicComparison& sensor = c.topics[1];
  EXPECT_EQ(sensor.differing, 1u);
  EXPECT_EQ(sensor.identical, 4u);
  EXPECT_EQ(sensor.first_divergent_sequence, 3u);
  EXPECT_EQ(ToJson(c)["topics"]["wmr/sensor"]["first_divergent_sequence"], 3);

  // Left out by the filter, a differing topic does not count; a topic only one file has does.
  c = CompareRecordings(a, b, TopicFilter({}, {"wmr/*"}));
  EXPECT_TRUE(c.same());
  EXPECT_EQ(c.excluded, (std::vector<std::string>{"wmr/health", "wmr/sensor"}));
  mcap::Recording only_sensor = a;
  only_sensor.channels.pop_back();
  c = CompareRecordings(a, only_sensor, TopicFilter({}, {"wmr/sensor"}));
  ASSERT_EQ(c.topics.size(), 1u);
  EXPECT_TRUE(c.topics[0].in_a);
  EXPECT_FALSE(c.topics[0].in_b);
  EXPECT_EQ(c.topics[0].only_a, 5u);
  EXPECT_FALSE(c.same());
}

TEST(CompareRecordings, RepeatedSequencesCompareAsMultisets) {
  // Two robots publish the same seqs: the order they interleave in must not matter.
  mcap::Recording a;
  a.channels.push_back({1, 1, "wmr/sensor", "cdr", {}});
  a.messages.push_back({1, 7, 0, 0, {std::byte{1}}});
  a.messages.push_back({1, 7, 0, 0, {std::byte{2}}});
  mcap::Recording b = a;
  std::ranges::reverse(b.messages);
  EXPECT_TRUE(CompareRecordings(a, b, TopicFilter()).same());
  b.messages.push_back({1, 7, 0, 0, {std::byte{2}}});  // a duplicate in B only
  const RecordingComparison c = CompareRecordings(a, b, TopicFilter());
  EXPECT_FALSE(c.same());
  EXPECT_EQ(c.topics[0].identical, 2u);
  EXPECT_EQ(c.topics[0].only_b, 1u);
  EXPECT_EQ(c.topics[0].differing, 0u);
}

// Found by the recording fuzz target (recorder/fuzz): a topic name that is not UTF-8 made
// `wmr-export --compare`'s JSON report throw in dump(), so the report was lost.
TEST(CompareRecordings, TopicNamesThatAreNotUtf8StillMakeAJsonReport) {
  mcap::Recording a;
  a.channels.push_back({1, 1, "wmr/\xF2sensor", "cdr", {}});
  a.channels.push_back({2, 1, "wmr/\xC0health", "cdr", {}});
  a.messages.push_back({1, 7, 0, 0, {std::byte{1}}});
  const RecordingComparison c = CompareRecordings(a, a, TopicFilter({}, {"*health"}));
  ASSERT_TRUE(c.same());
  const nlohmann::json j = ToJson(c);
  std::string text;
  ASSERT_NO_THROW(text = j.dump(2));
  EXPECT_EQ(j["topics"].count("wmr/\xEF\xBF\xBDsensor"), 1u) << text;  // U+FFFD
  EXPECT_EQ(j["topics"]["wmr/\xEF\xBF\xBDsensor"]["identical"], 1);
  EXPECT_EQ(j["excluded"], nlohmann::json::array({"wmr/\xEF\xBF\xBDhealth"}));
}

TEST(JoinCountsJson, EachCountUnderItsOwnNameAndNothingElse) {
  // The "dds" object of summary.json (wmr-export --summary): the four counts of the join, by name.
  scoring::JoinResult join;
  join.rows.resize(3);
  join.ground_truth_received = 11;
  join.ground_truth_missing = 2;
  join.ground_truth_duplicates = 5;
  join.controller_state_missing = 7;
  join.missing_seqs = {4, 9};
  const nlohmann::json expected = nlohmann::json::parse(
      R"({"ground_truth_received": 11, "ground_truth_missing": 2,
          "ground_truth_duplicates": 5, "controller_state_missing": 7})");
  EXPECT_EQ(JoinCountsJson(join), expected);
}

// The log times of the selected messages, in the order selected.
std::vector<mcap::Timestamp> LogTimes(const std::vector<const mcap::Message*>& selected) {
  std::vector<mcap::Timestamp> t;
  for (const mcap::Message* m : selected) t.push_back(m->log_time);
  return t;
}

TEST(SelectReplayWindow, WindowIsRelativeToTheEarliestMessageOfAnyChannel) {
  mcap::Recording r;
  r.messages.push_back({1, 0, 1100, 0, {}});
  r.messages.push_back({2, 0, 1050, 0, {}});  // the earliest, on a channel not replayed
  r.messages.push_back({1, 1, 1150, 0, {}});
  r.messages.push_back({1, 2, 1120, 0, {}});
  r.messages.push_back({1, 3, 1300, 0, {}});
  r.messages.push_back({1, 4, 1110, 0, {}});  // rel 60: the window's first instant, kept
  r.messages.push_back({1, 5, 1210, 0, {}});  // rel 160: the window's end, left out
  const auto channel1 = [](std::uint16_t id) { return id == 1; };
  // [60, 160) after 1050, by log time.
  EXPECT_EQ(LogTimes(SelectReplayWindow(r, channel1, 60, 100)),
            (std::vector<mcap::Timestamp>{1110, 1120, 1150}));
  // No window: from 60 to the end.
  EXPECT_EQ(LogTimes(SelectReplayWindow(r, channel1, 60, 0)),
            (std::vector<mcap::Timestamp>{1110, 1120, 1150, 1210, 1300}));
  // Everything of both channels.
  EXPECT_EQ(SelectReplayWindow(
                r, [](std::uint16_t) { return true; }, 0, 0)
                .size(),
            7u);
  EXPECT_TRUE(SelectReplayWindow(
                  r, [](std::uint16_t) { return false; }, 0, 0)
                  .empty());
  EXPECT_TRUE(SelectReplayWindow(mcap::Recording{}, channel1, 0, 0).empty());
}

TEST(SelectReplayWindow, EqualLogTimesKeepFileOrder) {
  mcap::Recording r;
  r.messages.push_back({1, 10, 500, 0, {}});
  r.messages.push_back({2, 20, 400, 0, {}});
  r.messages.push_back({1, 11, 500, 0, {}});
  r.messages.push_back({2, 21, 500, 0, {}});
  std::vector<std::uint32_t> sequences;
  for (const mcap::Message* m : SelectReplayWindow(
           r, [](std::uint16_t) { return true; }, 0, 0)) {
    sequences.push_back(m->sequence);
  }
  EXPECT_EQ(sequences, (std::vector<std::uint32_t>{20, 10, 11, 21}));
}

// The snapshot window: what goes into an event, what ages out, what a second trigger does.
struct TestItem {
  std::uint64_t log_time = 0;
  std::vector<std::byte> data;
};

class ListSink final : public SnapshotSink<TestItem> {
 public:
  struct Event {
    std::uint64_t trigger = 0;
    std::vector<std::uint64_t> times;
    int extends = 0;
    bool closed = false, cut_short = false;
  };
  void OpenEvent(std::uint64_t t, const std::string&) override { events.push_back({t, {}}); }
  void Extend(std::uint64_t, const std::string&) override { ++events.back().extends; }
  void Write(const TestItem& i) override { events.back().times.push_back(i.log_time); }
  void CloseEvent(bool cut_short) override {
    events.back().closed = true;
    events.back().cut_short = cut_short;
  }
  std::vector<Event> events;
};

TestItem At(std::uint64_t t, std::size_t bytes = 10) { return {t, std::vector<std::byte>(bytes)}; }

TEST(SnapshotWindow, EventHoldsTheSecondsBeforeAndAfterAndNothingOlder) {
  ListSink sink;
  SnapshotWindow<TestItem> w({.before_ns = 100, .after_ns = 50, .max_bytes = 0}, sink);
  for (std::uint64_t t = 0; t <= 1000; t += 10) w.Add(At(t));
  EXPECT_LE(w.buffered(), 11u);  // 900..1000: what is older than 100 ns aged out
  EXPECT_EQ(w.counts().aged_out, 101u - w.buffered());
  w.Trigger(1000, "safe state");
  for (std::uint64_t t = 1010; t <= 1200; t += 10) w.Add(At(t));
  ASSERT_EQ(sink.events.size(), 1u);
  const auto& e = sink.events[0];
  EXPECT_TRUE(e.closed);  // closed by the first message after 1050
  EXPECT_FALSE(e.cut_short);
  std::vector<std::uint64_t> expected;
  for (std::uint64_t t = 900; t <= 1050; t += 10) expected.push_back(t);
  EXPECT_EQ(e.times, expected);
  // The buffer kept filling during the event: the next one has its whole window.
  EXPECT_EQ(w.buffered(), 11u);
  w.Trigger(1200, "again");
  ASSERT_EQ(sink.events.size(), 2u);
  EXPECT_EQ(sink.events[1].times.front(), 1100u);
  EXPECT_EQ(sink.events[1].times.size(), 11u);
}

TEST(SnapshotWindow, TriggerInThePastLeavesOutWhatIsOlderThanItsWindow) {
  ListSink sink;
  SnapshotWindow<TestItem> w({.before_ns = 100, .after_ns = 0, .max_bytes = 0}, sink);
  for (std::uint64_t t = 0; t <= 300; t += 10) w.Add(At(t));
  w.Trigger(250, "late trigger");  // buffer holds 200..300; the event starts at 150
  w.Tick(251);
  ASSERT_EQ(sink.events.size(), 1u);
  EXPECT_EQ(sink.events[0].times.front(), 200u);
  EXPECT_EQ(sink.events[0].times.back(), 250u);  // later messages are not the event's
  EXPECT_TRUE(sink.events[0].closed);
  EXPECT_EQ(w.buffered(), 11u);  // all of 200..300 stays for the next event
}

TEST(SnapshotWindow, SecondTriggerExtendsTheOpenEvent) {
  ListSink sink;
  SnapshotWindow<TestItem> w({.before_ns = 20, .after_ns = 30, .max_bytes = 0}, sink);
  for (std::uint64_t t = 0; t <= 100; t += 10) w.Add(At(t));
  w.Trigger(100, "a");
  w.Add(At(110));
  w.Trigger(110, "b");  // the end moves from 130 to 140
  for (std::uint64_t t = 120; t <= 200; t += 10) w.Add(At(t));
  ASSERT_EQ(sink.events.size(), 1u);
  EXPECT_EQ(sink.events[0].extends, 1);
  EXPECT_EQ(sink.events[0].times, (std::vector<std::uint64_t>{80, 90, 100, 110, 120, 130, 140}));
  EXPECT_EQ(w.counts().events, 1u);
  EXPECT_EQ(w.counts().triggers, 2u);
}

TEST(SnapshotWindow, ByteBoundDropsTheOldestAndTickAndFinishClose) {
  ListSink sink;
  SnapshotWindow<TestItem> w({.before_ns = 1000, .after_ns = 100, .max_bytes = 35}, sink);
  for (std::uint64_t t = 0; t < 10; ++t) w.Add(At(t * 10, 10));
  EXPECT_EQ(w.buffered(), 3u);
  EXPECT_LE(w.buffered_bytes(), 35u);
  EXPECT_EQ(w.counts().evicted_bytes, 7u);
  w.Trigger(90, "x");
  w.Tick(150);  // before the end (190): still open
  EXPECT_TRUE(w.event_open());
  w.Tick(191);
  EXPECT_FALSE(w.event_open());
  EXPECT_FALSE(sink.events[0].cut_short);
  w.Trigger(300, "y");
  w.Finish();
  ASSERT_EQ(sink.events.size(), 2u);
  EXPECT_TRUE(sink.events[1].cut_short);
  EXPECT_THROW(SnapshotWindow<TestItem>({.before_ns = 0, .after_ns = 0, .max_bytes = 0}, sink),
               std::invalid_argument);
}

TEST(RecorderControl, RulesPerModeAndState) {
  const ControlState cont{false, false}, cont_paused{false, true}, snap{true, false},
      snap_paused{true, true};
  EXPECT_TRUE(Decide(cont, ControlCommand::kPause).act);
  EXPECT_FALSE(Decide(cont_paused, ControlCommand::kPause).act);  // already paused: ok, no-op
  EXPECT_TRUE(Decide(cont_paused, ControlCommand::kPause).ok);
  EXPECT_TRUE(Decide(cont_paused, ControlCommand::kResume).act);
  EXPECT_FALSE(Decide(cont, ControlCommand::kResume).act);
  EXPECT_TRUE(Decide(cont, ControlCommand::kSplit).act);
  EXPECT_TRUE(Decide(cont_paused, ControlCommand::kSplit).act);
  EXPECT_FALSE(Decide(snap, ControlCommand::kSplit).ok);
  EXPECT_FALSE(Decide(cont, ControlCommand::kSnapshot).ok);
  EXPECT_NE(Decide(cont, ControlCommand::kSnapshot).message.find("--mode snapshot"),
            std::string::npos);
  EXPECT_TRUE(Decide(snap, ControlCommand::kSnapshot).act);
  EXPECT_FALSE(Decide(snap_paused, ControlCommand::kSnapshot).ok);
  EXPECT_TRUE(Decide(snap, ControlCommand::kStatus).ok);
  EXPECT_FALSE(Decide(snap, ControlCommand::kStatus).act);
  for (const char* n : {"pause", "resume", "split", "snapshot", "status"}) {
    const auto c = ParseControlCommand(n);
    ASSERT_TRUE(c.has_value()) << n;
    EXPECT_EQ(ControlCommandName(*c), n);
  }
  EXPECT_FALSE(ParseControlCommand("Pause").has_value());
}

TEST(BoundedQueue, ForcePushGoesPastTheCapacityButNotPastClose) {
  BoundedQueue<int> q(1);
  EXPECT_TRUE(q.TryPush(1));
  EXPECT_FALSE(q.TryPush(2));
  EXPECT_TRUE(q.ForcePush(3));
  EXPECT_EQ(q.high_water(), 2u);
  q.Close();
  EXPECT_FALSE(q.ForcePush(4));
  EXPECT_EQ(q.Pop(std::chrono::milliseconds(0)), 1);
  EXPECT_EQ(q.Pop(std::chrono::milliseconds(0)), 3);
}

}  // namespace
}  // namespace wmr::recorder
