// Fuzz target on reading a recording (fuzz/README.md): the MCAP reader (wmr::mcap) and everything
// the tools do with a file they opened: wmr-export (each topic's CSV, the sample table and
// summary of --summary, --compare), wmr-plot (the sample table), wmr-replay (the replay window,
// --swap-controller's decoded sensors and commands and their comparison). Bad input must be a
// recorder::RecordingError (the tools' "unreadable input", exit 2); anything else escaping, a
// crash, a hang, an allocation beyond -malloc_limit_mb or a sanitizer report is a bug.
//
// Properties checked beyond that: the three reader entry points (Read with a visitor, ReadAll,
// TryReadAll) agree; a file that is complete reads to its end; a recording is the same as
// itself (--compare) and its commands are identical to themselves (swap mode).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <ostream>
#include <span>
#include <streambuf>
#include <string>

#include "fuzz_target.hpp"
#include "wmr/mcap/reader.h"
#include "wmr/metrics/samples.hpp"
#include "wmr/metrics/summary.hpp"
#include "wmr/recorder/command_compare.hpp"
#include "wmr/recorder/recording.hpp"
#include "wmr/recorder/recording_compare.hpp"

namespace {

namespace mcap = wmr::mcap;
namespace msg = wmr::msg;
namespace recorder = wmr::recorder;

// An ostream that discards what it is given (the CSV and JSON the tools would write).
class NullBuffer final : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
  std::streamsize xsputn(const char*, std::streamsize n) override { return n; }
};

class CountingVisitor final : public mcap::McapVisitor {
 public:
  void OnMessage(const mcap::MessageView&) override { ++messages; }
  std::uint64_t messages = 0;
};

// Read, ReadAll and TryReadAll on the same bytes: the same verdict, the same counts.
void CheckReaderEntryPoints(std::span<const std::byte> file) {
  const mcap::McapReader reader;
  CountingVisitor visitor;
  std::optional<mcap::ReadReport> report;
  try {
    report = reader.Read(file, visitor);
  } catch (const mcap::McapError&) {
  }
  const mcap::ReadResult all = reader.TryReadAll(file);
  FUZZ_CHECK(all.recording.has_value() == report.has_value());
  FUZZ_CHECK(all.recording.has_value() == all.error.empty());
  if (!report) return;
  const mcap::ReadReport& r = all.recording->report;
  FUZZ_CHECK(r.complete == report->complete && r.messages == report->messages);
  FUZZ_CHECK(r.complete_chunks == report->complete_chunks && r.problem == report->problem);
  FUZZ_CHECK(visitor.messages == r.messages && all.recording->messages.size() == r.messages);
  FUZZ_CHECK(r.valid_bytes <= file.size());
  FUZZ_CHECK(r.complete ? r.valid_bytes == file.size() && r.problem.empty() : !r.problem.empty());
}

// wmr-export --summary and wmr-plot: the sample table of one robot, its summary and both files.
void SampleTable(const recorder::LoadedRecording& r, std::uint16_t robot_id, std::ostream& out) {
  const wmr::scoring::JoinResult join = recorder::JoinRecordedSamples(r, robot_id);
  const wmr::metrics::SummaryOptions options;
  nlohmann::json j = wmr::metrics::ToJson(wmr::metrics::Summarize(join.rows, options), options);
  j["dds"] = recorder::JoinCountsJson(join);
  out << j.dump(2) << "\n";
  wmr::metrics::WriteCsv(out, join.rows);
}

// wmr-replay --swap-controller: the robot's sensors and commands; commands equal themselves.
void SwapInput(const recorder::LoadedRecording& r, std::uint16_t robot_id) {
  if (r.FindChannel(msg::kSensorTopic) == nullptr || r.FindChannel(msg::kCommandTopic) == nullptr) {
    return;
  }
  std::size_t sensors = 0;
  for (const auto& s : recorder::DecodeTopic<msg::SensorSample>(r, msg::kSensorTopic)) {
    sensors += s.robot_id() == robot_id ? 1 : 0;
  }
  std::map<std::uint64_t, msg::Command> recorded;
  for (auto& c : recorder::DecodeTopic<msg::Command>(r, msg::kCommandTopic)) {
    if (c.robot_id() == robot_id) recorded.try_emplace(c.seq(), std::move(c));
  }
  const recorder::CommandComparison cmp = recorder::CompareCommands(recorded, recorded);
  FUZZ_CHECK(cmp.identical() && cmp.compared == recorded.size());
  (void)recorder::ToJson(cmp).dump(2);
  (void)sensors;
}

}  // namespace

WMR_FUZZ_TARGET(recorder::RecordingError) {
  const std::span<const std::byte> file = std::as_bytes(bytes);
  CheckReaderEntryPoints(file);

  // As the tools open a file: without --allow-incomplete a file without footer is refused.
  bool complete = false;
  try {
    complete = recorder::ReadRecording(file, "fuzz.mcap", false).recording.report.complete;
  } catch (const recorder::RecordingError&) {
  }
  const recorder::LoadedRecording r = recorder::ReadRecording(file, "fuzz.mcap", true);
  FUZZ_CHECK(complete == r.recording.report.complete);

  NullBuffer null_buffer;
  std::ostream null_out(&null_buffer);
  // wmr-export --topic: every topic of the file (a RecordingError is that tool's clear error).
  for (const auto& c : r.recording.channels) {
    try {
      recorder::WriteTopicCsv(r, c.topic, null_out);
    } catch (const recorder::RecordingError&) {
    }
  }
  // wmr-export --summary, wmr-plot: robot 1 (their default) and the first robot of the file.
  std::optional<std::uint16_t> first_robot;
  try {
    if (r.FindChannel(msg::kGroundTruthTopic) != nullptr) {
      const auto truth = recorder::DecodeTopic<msg::GroundTruth>(r, msg::kGroundTruthTopic);
      if (!truth.empty()) first_robot = truth.front().robot_id();
    }
  } catch (const recorder::RecordingError&) {
  }
  for (const std::uint16_t robot : {std::uint16_t{1}, first_robot.value_or(1)}) {
    try {
      SampleTable(r, robot, null_out);
    } catch (const recorder::RecordingError&) {
    }
    try {
      SwapInput(r, robot);
    } catch (const recorder::RecordingError&) {
    }
  }
  // wmr-export --compare: a recording holds the same messages as itself.
  const recorder::RecordingComparison same =
      recorder::CompareRecordings(r.recording, r.recording, recorder::TopicFilter());
  FUZZ_CHECK(same.same());
  null_out << recorder::ToJson(same).dump(2) << "\n";
  // wmr-replay: the window of every channel of our types, by log time.
  const auto window = recorder::SelectReplayWindow(
      r.recording, [&](std::uint16_t id) { return r.TypeOf(id).has_value(); }, 0, 0);
  FUZZ_CHECK(std::is_sorted(window.begin(), window.end(), [](const auto* a, const auto* b) {
    return a->log_time < b->log_time;
  }));
}
