// Writer -> bytes -> reader: everything written comes back, for each compression, and chunks
// close by size and by log time as WriterOptions say.

#include <gtest/gtest.h>

#include <cstring>

#include "sample_recording.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/writer.h"

namespace wmr::mcap {
namespace {

using testing::SampleRecording;
using testing::SampleSpec;
using testing::WriteSample;

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, EverythingWrittenIsRead) {
  SampleSpec spec;
  spec.options.compression = GetParam();
  spec.options.chunk_size_bytes = 2048;  // several chunks
  spec.options.profile = "wmr";
  const SampleRecording sample = WriteSample(spec);

  const Recording r = McapReader().ReadAll(sample.bytes);
  EXPECT_TRUE(r.report.complete) << r.report.problem;
  EXPECT_EQ(r.report.problem, "");
  EXPECT_EQ(r.report.valid_bytes, sample.bytes.size());
  EXPECT_GT(sample.chunks, 2U);
  EXPECT_EQ(r.report.complete_chunks, sample.chunks);
  EXPECT_EQ(r.header.profile, "wmr");
  EXPECT_EQ(r.header.library, "wmr-hil");

  ASSERT_EQ(r.schemas.size(), 2U);
  EXPECT_EQ(r.schemas[0].id, 1);
  EXPECT_EQ(r.schemas[0].name, "wmr::Pose2D");
  EXPECT_EQ(r.schemas[0].encoding, "omgidl");
  const std::string idl(reinterpret_cast<const char*>(r.schemas[0].data.data()),
                        r.schemas[0].data.size());
  EXPECT_NE(idl.find("struct Pose2D"), std::string::npos);

  ASSERT_EQ(r.channels.size(), 3U);
  EXPECT_EQ(r.channels[0].topic, "/wmr/pose");
  EXPECT_EQ(r.channels[0].message_encoding, "cdr");
  EXPECT_EQ(r.channels[0].schema_id, 1);
  EXPECT_EQ(r.channels[1].schema_id, 2);
  EXPECT_EQ(r.channels[0].metadata, (KeyValueMap{{"frame", "W"}, {"rate_hz", "100"}}));

  EXPECT_EQ(r.messages, sample.messages);  // payloads, times, sequences, in file order
  ASSERT_EQ(r.metadata.size(), 2U);
  EXPECT_EQ(r.metadata[0].name, "run");
  EXPECT_EQ(r.metadata[0].metadata.at("scenario"), "straight_seam");
  EXPECT_EQ(r.metadata[1].name, "calibration");

  ASSERT_TRUE(r.statistics.has_value());
  EXPECT_EQ(r.statistics->message_count, sample.messages.size());
  EXPECT_EQ(r.statistics->schema_count, 2);
  EXPECT_EQ(r.statistics->channel_count, 3U);
  EXPECT_EQ(r.statistics->metadata_count, 2U);
  EXPECT_EQ(r.statistics->chunk_count, sample.chunks);
  EXPECT_EQ(r.statistics->message_start_time, sample.messages.front().log_time);
  EXPECT_EQ(r.statistics->message_end_time, sample.messages.back().log_time);
  std::uint64_t counted = 0;
  for (const auto& [id, n] : r.statistics->channel_message_counts) {
    counted += n;
  }
  EXPECT_EQ(counted, sample.messages.size());

  ASSERT_EQ(r.chunk_indexes.size(), sample.chunks);
  for (const ChunkIndex& ci : r.chunk_indexes) {
    EXPECT_EQ(ci.compression, CompressionName(GetParam()));
    EXPECT_LE(ci.chunk_start_offset + ci.chunk_length, sample.bytes.size());
    EXPECT_EQ(sample.bytes[ci.chunk_start_offset], std::byte{0x06});
    EXPECT_FALSE(ci.message_index_offsets.empty());
    for (const auto& [channel, offset] : ci.message_index_offsets) {
      EXPECT_EQ(sample.bytes[offset], std::byte{0x07}) << "message index of channel " << channel;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(EachCompression, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& info) {
                           const auto name = CompressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

TEST(Writer, FileStartsAndEndsWithMagic) {
  MemorySink sink;
  McapWriter writer(sink);
  writer.Close();
  const auto& b = sink.bytes();
  ASSERT_GT(b.size(), 2 * kMagic.size());
  EXPECT_EQ(std::memcmp(b.data(), kMagic.data(), 8), 0);
  EXPECT_EQ(std::memcmp(b.data() + b.size() - 8, kMagic.data(), 8), 0);
  const Recording r = McapReader().ReadAll(b);
  EXPECT_TRUE(r.report.complete);
  EXPECT_EQ(r.messages.size(), 0U);
  EXPECT_EQ(r.report.complete_chunks, 0U);
}

TEST(Writer, ChunksCloseBySize) {
  SampleSpec spec;
  spec.options.compression = Compression::kNone;
  spec.options.chunk_size_bytes = 1000;
  spec.options.chunk_log_time_threshold = std::chrono::milliseconds{0};
  spec.messages = 200;
  const SampleRecording sample = WriteSample(spec);
  const Recording r = McapReader().ReadAll(sample.bytes);
  ASSERT_GT(r.chunk_indexes.size(), 3U);
  // Message records are 9 + 22 + 16..24 bytes: a chunk closes on the first message that
  // takes it to 1000 bytes, so every chunk but the last holds [1000, 1000 + 55) bytes.
  for (std::size_t i = 0; i + 1 < r.chunk_indexes.size(); ++i) {
    EXPECT_GE(r.chunk_indexes[i].uncompressed_size, 1000U) << i;
    EXPECT_LT(r.chunk_indexes[i].uncompressed_size, 1000U + 55U) << i;
  }
  EXPECT_EQ(r.messages, sample.messages);
}

TEST(Writer, ChunksCloseByLogTime) {
  SampleSpec spec;
  spec.options.chunk_size_bytes = std::size_t{1} << 20;  // never reached
  spec.options.chunk_log_time_threshold = std::chrono::milliseconds{100};
  spec.messages = 210;  // 10 ms steps, ~2.1 messages a step: ~1 s of log time
  const SampleRecording sample = WriteSample(spec);
  const Recording r = McapReader().ReadAll(sample.bytes);
  ASSERT_GE(r.chunk_indexes.size(), 8U);
  for (std::size_t i = 0; i + 1 < r.chunk_indexes.size(); ++i) {
    const auto& ci = r.chunk_indexes[i];
    // Closed as soon as the span reaches 100 ms; steps are 10 ms.
    EXPECT_EQ(ci.message_end_time - ci.message_start_time, 100'000'000U) << i;
  }
  EXPECT_EQ(r.messages, sample.messages);
}

TEST(Writer, EveryClosedChunkIsFlushed) {
  SampleSpec spec;
  spec.options.chunk_size_bytes = 1500;
  const SampleRecording sample = WriteSample(spec);
  // One flush per chunk, one for Close().
  EXPECT_EQ(sample.flush_offsets.size(), sample.chunks + 1);
  // The bytes up to each flush are what a killed recorder leaves: readable, incomplete.
  for (std::size_t k = 0; k < sample.chunks; ++k) {
    const std::span<const std::byte> kept(sample.bytes.data(), sample.flush_offsets[k]);
    const Recording r = McapReader().ReadAll(kept);
    EXPECT_FALSE(r.report.complete);
    EXPECT_EQ(r.report.complete_chunks, k + 1);
    EXPECT_EQ(r.messages.size(), sample.durable_after_chunk[k]);
    EXPECT_EQ(r.schemas.size(), 2U);
    EXPECT_EQ(r.channels.size(), 3U);
  }
}

TEST(Writer, RejectsMisuse) {
  MemorySink sink;
  WriterOptions zero_size;
  zero_size.chunk_size_bytes = 0;
  EXPECT_THROW(McapWriter(sink, zero_size), std::invalid_argument);
  McapWriter writer(sink);
  EXPECT_THROW(writer.AddChannel("/t", "cdr", 7), std::invalid_argument);
  const std::byte payload[1] = {};
  EXPECT_THROW(writer.Write(MessageView{3, 0, 0, 0, payload}), std::invalid_argument);
  writer.Close();
  EXPECT_THROW(writer.AddSchema("s", "omgidl", "x"), std::logic_error);
}

TEST(Writer, ChannelWithoutSchema) {
  MemorySink sink;
  WriterOptions lz4;
  lz4.compression = Compression::kLz4;
  McapWriter writer(sink, lz4);
  const auto ch = writer.AddChannel("/raw", "", 0);
  const std::byte payload[3] = {std::byte{1}, std::byte{2}, std::byte{3}};
  writer.Write(MessageView{ch, 7, 5, 4, payload});
  writer.Close();
  const Recording r = McapReader().ReadAll(sink.bytes());
  ASSERT_EQ(r.messages.size(), 1U);
  EXPECT_EQ(r.messages[0].sequence, 7U);
  EXPECT_EQ(r.messages[0].publish_time, 4U);
  EXPECT_EQ(r.messages[0].data.size(), 3U);
  EXPECT_TRUE(r.schemas.empty());
}

}  // namespace
}  // namespace wmr::mcap
