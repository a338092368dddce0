// wmr-mcap recover, in process: a recording cut at every byte of its last chunk (and in its header
// and summary) must come back as a complete file holding exactly the messages the format lets
// survive (cut_cases.h computes them from the sample as written); an intact file must come back
// with the same messages; damage in the middle loses only the damaged chunk.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "cut_cases.h"
#include "sample_recording.h"
#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/doctor.h"
#include "wmr/mcap/info.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/recover.h"
#include "wmr/mcap/writer.h"

namespace wmr::mcap {
namespace {

using testing::CutSet;
using testing::MakeCutCases;
using testing::SampleRecording;
using testing::SampleSpec;
using testing::WriteSample;

std::vector<std::byte> RecoverBytes(std::span<const std::byte> input,
                                    RecoveryReport* report = nullptr,
                                    const RecoverOptions& options = {}) {
  MemorySink sink;
  const RecoveryReport r = Recover(input, sink, options);
  if (report != nullptr) *report = r;
  EXPECT_EQ(r.output_bytes, sink.bytes().size());
  return sink.bytes();
}

std::string Describe(const RecoveryReport& r) {
  std::string s;
  for (const auto& loss : r.losses) {
    s += loss.record + " at " + std::to_string(loss.offset) + ": " + loss.what + "\n";
  }
  return s;
}

class EveryCut : public ::testing::TestWithParam<Compression> {};

TEST_P(EveryCut, KeepsExactlyTheMessagesTheFormatLetsSurvive) {
  const CutSet set = MakeCutCases(GetParam());
  ASSERT_GT(set.cases.size(), 300U);  // every byte of the last chunk, and more
  const McapReader reader;
  std::size_t partial_chunk_cases = 0;
  for (const auto& c : set.cases) {
    const std::span<const std::byte> input(set.sample.bytes.data(), c.cut);
    RecoveryReport report;
    const auto out = RecoverBytes(input, &report);
    // What our own reader sees in the output; the @mcap/core check is wmr-mcap-cutcheck.
    const ReadResult read = reader.TryReadAll(out);
    ASSERT_TRUE(read.recording.has_value()) << c.name << ": " << read.error;
    const Recording& r = *read.recording;
    ASSERT_TRUE(r.report.complete) << c.name;
    ASSERT_EQ(r.messages.size(), c.survivors.size()) << c.name << "\n" << Describe(report);
    EXPECT_EQ(report.messages_kept, c.survivors.size()) << c.name;
    for (std::size_t i = 0; i < r.messages.size(); ++i) {
      ASSERT_EQ(r.messages[i], c.survivors[i]) << c.name << " message " << i;
    }
    std::vector<std::string> names;
    for (const Metadata& m : r.metadata) names.push_back(m.name);
    EXPECT_EQ(names, c.metadata_names) << c.name;
    // The file is short of its end: something is always reported lost.
    EXPECT_FALSE(report.losses.empty()) << c.name;
    EXPECT_FALSE(report.input_complete) << c.name;
    if (c.cut >= 8 + 24) {
      EXPECT_EQ(r.schemas.size(), set.sample.schemas) << c.name;
      EXPECT_EQ(r.channels.size(), set.sample.channels) << c.name;
    }
    partial_chunk_cases += report.chunks_partial;
    // The rebuilt summary is right by our own doctor too.
    const DoctorReport doctor = Diagnose(out);
    EXPECT_EQ(doctor.errors(), 0U) << c.name << ": " << doctor.findings.front().problem;
  }
  // Uncompressed: most cuts inside the last chunk keep a prefix of it.
  if (GetParam() == Compression::kNone) {
    EXPECT_GT(partial_chunk_cases, 100U);
  }
}

INSTANTIATE_TEST_SUITE_P(EachCompression, EveryCut,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& info) {
                           const auto name = CompressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

SampleRecording Sample(Compression compression, std::size_t chunk_bytes = 450,
                       std::uint32_t messages = 45) {
  SampleSpec spec;
  spec.options.compression = compression;
  spec.options.chunk_size_bytes = chunk_bytes;
  spec.messages = messages;
  return WriteSample(spec);
}

TEST(Recover, IntactFileGivesTheSameMessagesMetadataAndChunks) {
  for (const Compression compression :
       {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const SampleRecording sample = Sample(compression);
    RecoveryReport report;
    const auto out = RecoverBytes(sample.bytes, &report);
    const Recording original = McapReader().ReadAll(sample.bytes);
    const Recording recovered = McapReader().ReadAll(out);
    ASSERT_TRUE(recovered.report.complete);
    EXPECT_EQ(recovered.messages, original.messages);
    EXPECT_EQ(recovered.messages.size(), sample.messages.size());
    EXPECT_EQ(recovered.schemas, original.schemas);
    EXPECT_EQ(recovered.channels, original.channels);
    EXPECT_EQ(recovered.metadata, original.metadata);
    EXPECT_EQ(recovered.header, original.header);
    EXPECT_EQ(recovered.chunk_indexes.size(), original.chunk_indexes.size());
    EXPECT_EQ(*recovered.statistics, *original.statistics);
    EXPECT_TRUE(report.input_complete) << Describe(report);
    EXPECT_TRUE(report.losses.empty());
    EXPECT_EQ(report.chunks_whole, sample.chunks);
    EXPECT_FALSE(report.ids_renumbered);
    // Same chunking and compression: the rebuilt file is the original byte for byte.
    EXPECT_EQ(out, sample.bytes);
  }
}

TEST(Recover, CompressionCanBeChanged) {
  const SampleRecording sample = Sample(Compression::kZstd);
  RecoverOptions options;
  options.compression = Compression::kLz4;
  const auto out = RecoverBytes(sample.bytes, nullptr, options);
  const Recording recovered = McapReader().ReadAll(out);
  EXPECT_EQ(recovered.messages.size(), sample.messages.size());
  for (const ChunkIndex& ci : recovered.chunk_indexes) EXPECT_EQ(ci.compression, "lz4");
}

// Byte offsets of the records of a chunk, from the reader's own index of the intact file.
ChunkIndex ChunkAt(const SampleRecording& sample, std::size_t k) {
  return McapReader().ReadAll(sample.bytes).chunk_indexes.at(k);
}

std::uint64_t MessagesInChunk(const SampleRecording& s, std::size_t k) {
  return s.durable_after_chunk[k] - (k == 0 ? 0 : s.durable_after_chunk[k - 1]);
}

TEST(Recover, FlippedByteInAChunkLosesThatChunkOnly) {
  for (const Compression compression :
       {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const SampleRecording sample = Sample(compression);
    const ChunkIndex ci = ChunkAt(sample, 2);
    std::vector<std::byte> bytes = sample.bytes;
    bytes[ci.chunk_start_offset + ci.chunk_length - ci.compressed_size / 2] ^= std::byte{0x10};
    RecoveryReport report;
    const auto out = RecoverBytes(bytes, &report);
    const Recording r = McapReader().ReadAll(out);
    const std::uint64_t lost = MessagesInChunk(sample, 2);
    ASSERT_EQ(r.messages.size(), sample.messages.size() - lost) << Describe(report);
    // The messages are the others, in order.
    std::vector<Message> expected(sample.messages.begin(),
                                  sample.messages.begin() + sample.durable_after_chunk[1]);
    expected.insert(expected.end(), sample.messages.begin() + sample.durable_after_chunk[2],
                    sample.messages.end());
    EXPECT_EQ(r.messages, expected);
    EXPECT_EQ(report.chunks_lost, 1U);
    ASSERT_FALSE(report.losses.empty());
    EXPECT_EQ(report.losses.front().offset, ci.chunk_start_offset) << Describe(report);
    EXPECT_EQ(report.losses.front().record, "Chunk");
  }
}

TEST(Recover, ImpossibleLengthInTheMiddleResumesAtTheNextVerifiedChunk) {
  const SampleRecording sample = Sample(Compression::kZstd);
  const ChunkIndex ci = ChunkAt(sample, 1);
  std::vector<std::byte> bytes = sample.bytes;
  bytes[ci.chunk_start_offset + 1 + 6] = std::byte{0x7F};  // the length now passes the footer
  RecoveryReport report;
  const auto out = RecoverBytes(bytes, &report);
  const Recording r = McapReader().ReadAll(out);
  std::vector<Message> expected(sample.messages.begin(),
                                sample.messages.begin() + sample.durable_after_chunk[0]);
  expected.insert(expected.end(), sample.messages.begin() + sample.durable_after_chunk[1],
                  sample.messages.end());
  EXPECT_EQ(r.messages, expected) << Describe(report);
  ASSERT_FALSE(report.losses.empty());
  EXPECT_EQ(report.losses.front().offset, ci.chunk_start_offset);
  EXPECT_NE(report.losses.front().what.find("resumed at the verified Chunk at byte " +
                                            std::to_string(ChunkAt(sample, 2).chunk_start_offset)),
            std::string::npos)
      << Describe(report);
}

TEST(Recover, ZeroFilledTailIsReadAsCut) {
  const SampleRecording sample = Sample(Compression::kNone);
  const ChunkIndex ci = ChunkAt(sample, 3);
  // A torn write: the file has its full length, but from the middle of chunk 3 on it is zeros.
  std::vector<std::byte> bytes = sample.bytes;
  const std::size_t torn = ci.chunk_start_offset + ci.chunk_length - 100;
  std::fill(bytes.begin() + static_cast<std::ptrdiff_t>(torn), bytes.end(), std::byte{0});
  RecoveryReport report;
  const auto out = RecoverBytes(bytes, &report);
  const Recording r = McapReader().ReadAll(out);
  // As if cut at `torn`: the uncompressed rule of cut_cases.h.
  const std::vector<Message> chunk(sample.messages.begin() + sample.durable_after_chunk[2],
                                   sample.messages.begin() + sample.durable_after_chunk[3]);
  const std::size_t n = testing::SurvivorsOfCutChunk(
      Compression::kNone, chunk, ci.chunk_start_offset + ci.chunk_length - ci.compressed_size,
      ci.chunk_start_offset + ci.chunk_length, torn);
  EXPECT_EQ(r.messages.size(), sample.durable_after_chunk[2] + n) << Describe(report);
  EXPECT_LT(n, chunk.size());
}

TEST(Recover, LargeCompressedChunkCutMidwayKeepsTheWholeBlocks) {
  // 600 KiB chunks: several zstd blocks (128 KiB) and lz4 blocks (64 KiB) each.
  for (const Compression compression : {Compression::kZstd, Compression::kLz4}) {
    SampleSpec spec;
    spec.options.compression = compression;
    spec.options.chunk_size_bytes = 600 * 1024;
    spec.options.chunk_log_time_threshold = std::chrono::milliseconds(0);
    spec.messages = 40'000;
    const SampleRecording sample = WriteSample(spec);
    ASSERT_GE(sample.chunks, 3U);
    const std::size_t last = sample.chunks - 2;  // a full-size chunk (the last one is the rest)
    const ChunkIndex ci = ChunkAt(sample, last);
    const std::size_t cut = ci.chunk_start_offset + ci.chunk_length - ci.compressed_size / 3;
    RecoveryReport report;
    const auto out = RecoverBytes(std::span<const std::byte>(sample.bytes.data(), cut), &report);
    const Recording r = McapReader().ReadAll(out);
    const std::uint64_t before = sample.durable_after_chunk[last - 1];
    const std::uint64_t in_chunk = MessagesInChunk(sample, last);
    ASSERT_GT(r.messages.size(), before) << Describe(report);             // some of the cut chunk
    ASSERT_LT(r.messages.size(), before + in_chunk) << Describe(report);  // but not all of it
    for (std::size_t i = 0; i < r.messages.size(); ++i) {
      ASSERT_EQ(r.messages[i], sample.messages[i]) << i;  // a prefix, byte for byte
    }
    EXPECT_EQ(report.chunks_partial, 1U);
  }
}

TEST(Recover, RefusesWhatIsNotMcap) {
  MemorySink sink;
  const std::string text = "this is not an MCAP file at all";
  EXPECT_THROW(Recover(AsBytes(text), sink), McapError);
  EXPECT_THROW(Recover({}, sink), McapError);
}

TEST(Info, CountsEqualTheSampleAsWritten) {
  for (const Compression compression :
       {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const SampleRecording sample = Sample(compression);
    const FileInfo info = Inspect(sample.bytes);
    EXPECT_TRUE(info.complete);
    EXPECT_TRUE(info.problems.empty());
    EXPECT_EQ(info.messages, sample.messages.size());
    EXPECT_EQ(info.chunks, sample.chunks);
    ASSERT_EQ(info.compression.size(), 1U);
    EXPECT_EQ(info.compression.begin()->first, CompressionName(compression));
    EXPECT_EQ(info.compression.begin()->second.chunks, sample.chunks);
    EXPECT_EQ(info.file_bytes, sample.bytes.size());
    EXPECT_EQ(info.metadata_names, sample.metadata_names);
    ASSERT_EQ(info.topics.size(), sample.topics.size());
    for (const TopicInfo& t : info.topics) {
      std::uint64_t n = 0;
      Timestamp first = 0, last = 0;
      for (const Message& m : sample.messages) {
        if (m.channel_id != t.channel_id) continue;
        first = n == 0 ? m.log_time : std::min(first, m.log_time);
        last = std::max(last, m.log_time);
        ++n;
      }
      EXPECT_EQ(t.topic, sample.topics[t.channel_id - 1]);
      EXPECT_EQ(t.messages, n) << t.topic;
      EXPECT_EQ(t.first_log_time, first);
      EXPECT_EQ(t.last_log_time, last);
      EXPECT_EQ(t.message_encoding, "cdr");
      EXPECT_EQ(t.schema_encoding, "omgidl");
      EXPECT_NEAR(t.rate_hz, static_cast<double>(n - 1) * 1e9 / static_cast<double>(last - first),
                  1e-9);
    }
  }
}

TEST(Info, CutFileIsIncompleteAndSaysWhy) {
  const SampleRecording sample = Sample(Compression::kZstd);
  const ChunkIndex ci = ChunkAt(sample, 2);
  const FileInfo info =
      Inspect(std::span<const std::byte>(sample.bytes.data(), ci.chunk_start_offset + 30));
  EXPECT_FALSE(info.complete);
  EXPECT_EQ(info.messages, sample.durable_after_chunk[1]);
  EXPECT_EQ(info.chunks, 2U);
  ASSERT_FALSE(info.problems.empty());
  EXPECT_NE(info.problems.front().find("at byte " + std::to_string(ci.chunk_start_offset)),
            std::string::npos)
      << info.problems.front();
}

}  // namespace
}  // namespace wmr::mcap

namespace wmr::mcap {
namespace {

// The message as a reader sees it, by topic rather than channel id.
struct Seen {
  std::string topic;
  Message message;
  bool operator<(const Seen& o) const {
    return std::tie(topic, message.sequence, message.log_time, message.data) <
           std::tie(o.topic, o.message.sequence, o.message.log_time, o.message.data);
  }
  bool operator==(const Seen& o) const { return topic == o.topic && message == o.message; }
};

std::vector<Seen> ByTopic(const Recording& r) {
  std::map<std::uint16_t, std::string> topics;
  for (const Channel& c : r.channels) topics[c.id] = c.topic;
  std::vector<Seen> out;
  for (Message m : r.messages) {
    const std::string topic = topics.at(m.channel_id);
    m.channel_id = 0;
    out.push_back(Seen{topic, std::move(m)});
  }
  return out;
}

TEST(Recover, EveryFlippedByteGivesACompleteFileWithOnlyOriginalMessages) {
  for (const Compression compression : {Compression::kNone, Compression::kZstd}) {
    SampleSpec spec;
    spec.options.compression = compression;
    spec.options.chunk_size_bytes = 450;
    spec.messages = 45;
    const SampleRecording sample = WriteSample(spec);
    auto original = ByTopic(McapReader().ReadAll(sample.bytes));
    std::sort(original.begin(), original.end());
    std::vector<std::byte> bytes = sample.bytes;
    std::size_t lossless = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      bytes[i] ^= std::byte{0x08};
      MemorySink sink;
      RecoveryReport report;
      // Uncompressed output: what is kept is the point here, and zstd's per-call context
      // (megabytes) would dominate the test's time.
      RecoverOptions options;
      options.compression = Compression::kNone;
      ASSERT_NO_THROW(report = Recover(bytes, sink, options)) << "byte " << i;
      const ReadResult read = McapReader().TryReadAll(sink.bytes());
      ASSERT_TRUE(read.recording.has_value()) << "byte " << i << ": " << read.error;
      ASSERT_TRUE(read.recording->report.complete) << "byte " << i;
      auto kept = ByTopic(*read.recording);
      std::sort(kept.begin(), kept.end());
      // Never a message that was not written (a changed payload, time or topic).
      ASSERT_TRUE(std::includes(original.begin(), original.end(), kept.begin(), kept.end()))
          << "byte " << i << " (" << CompressionName(compression) << ") kept a message that was "
          << "not in the original";
      lossless += kept.size() == original.size() ? 1 : 0;
      bytes[i] ^= std::byte{0x08};
    }
    // Flips outside the chunks' records (indexes, summary, headers) lose nothing.
    EXPECT_GT(lossless, bytes.size() / 4);
  }
}

}  // namespace
}  // namespace wmr::mcap
