#include "sample_recording.h"

#include <algorithm>
#include <random>

namespace wmr::mcap::testing {
namespace {

constexpr char kPoseIdl[] =
    "module wmr { struct Pose2D { double x_m; double y_m; double theta_rad; }; };\n";
constexpr char kWheelIdl[] =
    "module wmr { struct WheelSpeeds { double left_rad_s; double right_rad_s; }; };\n";

}  // namespace

SampleRecording WriteSample(const SampleSpec& spec) {
  MemorySink sink;
  McapWriter writer(sink, spec.options);
  SampleRecording out;

  const auto pose_schema = writer.AddSchema("wmr::Pose2D", "omgidl", kPoseIdl);
  const auto wheel_schema = writer.AddSchema("wmr::WheelSpeeds", "omgidl", kWheelIdl);
  out.schemas = 2;
  out.topics = {"/wmr/pose", "/wmr/wheel_speeds", "/wmr/pose_estimate"};
  const std::uint16_t channels[] = {
      writer.AddChannel(out.topics[0], "cdr", pose_schema, {{"frame", "W"}, {"rate_hz", "100"}}),
      writer.AddChannel(out.topics[1], "cdr", wheel_schema, {{"rate_hz", "100"}}),
      writer.AddChannel(out.topics[2], "cdr", pose_schema, {{"rate_hz", "10"}})};
  out.channels = 3;

  auto write_metadata = [&](const std::string& name, const KeyValueMap& map) {
    writer.WriteMetadata(name, map);
    out.metadata_names.push_back(name);
    out.metadata_end_offsets.push_back(writer.bytes_written());
  };
  auto note_chunks = [&] {
    while (out.durable_after_chunk.size() < writer.statistics().chunk_count) {
      out.durable_after_chunk.push_back(writer.durable_messages());
    }
  };
  write_metadata("run", {{"scenario", "straight_seam"}, {"seed", "42"}});

  std::mt19937 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uint32_t sequence[3] = {0, 0, 0};
  // 10 ms steps; channels 1 and 2 every step, channel 3 every tenth.
  std::uint32_t written = 0;
  for (std::uint32_t step = 0; written < spec.messages; ++step) {
    const Timestamp t = spec.start_time + std::uint64_t{step} * 10'000'000ULL;
    for (int c = 0; c < 3 && written < spec.messages; ++c) {
      if (c == 2 && step % 10 != 0) {
        continue;
      }
      Message m{channels[c], sequence[c]++, t, t - 1000, {}};
      m.data.resize(c == 1 ? 16 : 24);  // CDR-sized payloads
      for (auto& b : m.data) {
        b = static_cast<std::byte>(byte(rng));
      }
      writer.Write(MessageView{m.channel_id, m.sequence, m.log_time, m.publish_time, m.data});
      note_chunks();
      out.messages.push_back(std::move(m));
      ++written;
    }
    if (step == 5) {
      write_metadata("calibration", {{"wheel_radius_m", "0.075"}});
    }
  }
  writer.Close();
  note_chunks();
  out.chunks = writer.statistics().chunk_count;
  out.bytes = sink.bytes();
  out.flush_offsets = sink.flush_offsets();
  return out;
}

Expected ExpectedAfterCut(const SampleRecording& sample,
                          const std::vector<std::uint64_t>& chunk_end_offsets, std::size_t cut) {
  Expected e;
  while (e.complete_chunks < chunk_end_offsets.size() &&
         chunk_end_offsets[e.complete_chunks] <= cut) {
    ++e.complete_chunks;
  }
  e.messages = e.complete_chunks == 0 ? 0 : sample.durable_after_chunk[e.complete_chunks - 1];
  for (std::uint64_t i = 0; i < e.messages; ++i) {
    const Message& m = sample.messages[i];
    ++e.messages_per_topic[sample.topics[m.channel_id - 1]];
    e.first_log_time = i == 0 ? m.log_time : std::min(e.first_log_time, m.log_time);
    e.last_log_time = std::max(e.last_log_time, m.log_time);
  }
  for (std::size_t i = 0; i < sample.metadata_names.size(); ++i) {
    if (sample.metadata_end_offsets[i] <= cut) {
      e.metadata_names.push_back(sample.metadata_names[i]);
    }
  }
  return e;
}

}  // namespace wmr::mcap::testing
