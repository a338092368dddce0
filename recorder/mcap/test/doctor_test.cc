// wmr-mcap doctor, in process: clean files are clean; each injected fault is named with its
// record and offset. The faults are injected into files our writer made, and the CRCs that would
// otherwise also fire are recomputed here (FixWholeFileCrcs), so the injected fault is the only
// thing wrong and the test sees whether doctor finds exactly it.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sample_recording.h"
#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/crc32.h"
#include "wmr/mcap/doctor.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/writer.h"

namespace wmr::mcap {
namespace {

using testing::SampleRecording;
using testing::SampleSpec;
using testing::WriteSample;

SampleRecording Sample(Compression compression) {
  SampleSpec spec;
  spec.options.compression = compression;
  spec.options.chunk_size_bytes = 450;
  spec.messages = 45;
  return WriteSample(spec);
}

std::uint64_t Get64(const std::vector<std::byte>& b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  return v;
}
void Put64(std::vector<std::byte>& b, std::size_t at, std::uint64_t v) {
  for (std::size_t i = 0; i < 8; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}
void Put32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) b[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFF);
}

// The spec's layout: <Footer: 9-byte prefix, summary_start, summary_offset_start, summary_crc>
// <magic> at the end; Data End (9 + 4 bytes) just before the summary.
constexpr std::size_t kFooterBytes = 9 + 8 + 8 + 4;
std::size_t FooterAt(const std::vector<std::byte>& b) { return b.size() - 8 - kFooterBytes; }
std::size_t SummaryStart(const std::vector<std::byte>& b) { return Get64(b, FooterAt(b) + 9); }

void FixWholeFileCrcs(std::vector<std::byte>& b) {
  const std::size_t data_end = SummaryStart(b) - 13;
  Put32(b, data_end + 9, Crc32(std::span<const std::byte>(b.data(), data_end)));
  const std::size_t footer = FooterAt(b);
  const std::size_t crc_at = footer + 9 + 16;
  Put32(b, crc_at,
        Crc32(std::span<const std::byte>(b.data() + SummaryStart(b), crc_at - SummaryStart(b))));
}

// Offsets of the summary records with `opcode`, in order.
std::vector<std::size_t> SummaryRecords(const std::vector<std::byte>& b, Opcode opcode) {
  std::vector<std::size_t> at;
  for (std::size_t pos = SummaryStart(b); pos < FooterAt(b); pos += 9 + Get64(b, pos + 1)) {
    if (b[pos] == std::byte{static_cast<std::uint8_t>(opcode)}) at.push_back(pos);
  }
  return at;
}

std::string All(const DoctorReport& r) {
  std::string s;
  for (const Finding& f : r.findings) {
    s += (f.severity == Severity::kError ? "E " : "W ") + f.record + " @" +
         std::to_string(f.offset) + ": " + f.problem + "\n";
  }
  return s;
}

bool Has(const DoctorReport& r, Severity severity, std::uint64_t offset, const std::string& record,
         const std::string& text) {
  for (const Finding& f : r.findings) {
    if (f.severity == severity && f.offset == offset && f.record == record &&
        f.problem.find(text) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(Doctor, CleanFilesAreClean) {
  for (const Compression compression :
       {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const SampleRecording sample = Sample(compression);
    const DoctorReport r = Diagnose(sample.bytes);
    EXPECT_TRUE(r.clean()) << All(r);
    EXPECT_TRUE(r.complete);
    EXPECT_EQ(r.chunks, sample.chunks);
    EXPECT_EQ(r.messages, sample.messages.size());
  }
  // No message at all, no chunk.
  MemorySink sink;
  {
    McapWriter writer(sink);
    writer.AddSchema("s", "omgidl", "struct S {};");
    writer.Close();
  }
  const DoctorReport empty = Diagnose(sink.bytes());
  EXPECT_TRUE(empty.clean()) << All(empty);
}

TEST(Doctor, EveryFlippedByteIsAnError) {
  const SampleRecording sample = Sample(Compression::kZstd);
  std::vector<std::byte> bytes = sample.bytes;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] ^= std::byte{0x01};
    const DoctorReport r = Diagnose(bytes);
    EXPECT_GT(r.errors(), 0U) << "byte " << i;
    bytes[i] ^= std::byte{0x01};
  }
}

TEST(Doctor, FlippedByteInAChunkIsItsCrc) {
  const SampleRecording sample = Sample(Compression::kNone);
  const ChunkIndex ci = McapReader().ReadAll(sample.bytes).chunk_indexes.at(2);
  std::vector<std::byte> bytes = sample.bytes;
  // A payload byte of the chunk's last message (the last 24 bytes of the records).
  bytes[ci.chunk_start_offset + ci.chunk_length - 5] ^= std::byte{0x40};
  FixWholeFileCrcs(bytes);
  const DoctorReport r = Diagnose(bytes);
  ASSERT_EQ(r.findings.size(), 1U) << All(r);
  EXPECT_TRUE(Has(r, Severity::kError, ci.chunk_start_offset, "Chunk", "CRC mismatch")) << All(r);
  // Without the fix-up, the data-section CRC fails as well.
  bytes = sample.bytes;
  bytes[ci.chunk_start_offset + ci.chunk_length - 5] ^= std::byte{0x40};
  const DoctorReport both = Diagnose(bytes);
  EXPECT_TRUE(Has(both, Severity::kError, ci.chunk_start_offset, "Chunk", "CRC mismatch"));
  EXPECT_TRUE(Has(both, Severity::kError, SummaryStart(bytes) - 13, "Data End",
                  "data section CRC mismatch"))
      << All(both);
}

TEST(Doctor, WrongStoredChunkCrc) {
  const SampleRecording sample = Sample(Compression::kLz4);
  const ChunkIndex ci = McapReader().ReadAll(sample.bytes).chunk_indexes.at(1);
  std::vector<std::byte> bytes = sample.bytes;
  // uncompressed_crc follows the prefix and three uint64 fields.
  const std::size_t crc_at = ci.chunk_start_offset + 9 + 24;
  bytes[crc_at] ^= std::byte{0x01};
  FixWholeFileCrcs(bytes);
  const DoctorReport r = Diagnose(bytes);
  ASSERT_EQ(r.findings.size(), 1U) << All(r);
  EXPECT_TRUE(Has(r, Severity::kError, ci.chunk_start_offset, "Chunk", "stored uncompressed_crc"))
      << All(r);
}

TEST(Doctor, WrongChunkIndexOffset) {
  const SampleRecording sample = Sample(Compression::kZstd);
  std::vector<std::byte> bytes = sample.bytes;
  const auto indexes = SummaryRecords(bytes, Opcode::kChunkIndex);
  ASSERT_GE(indexes.size(), 3U);
  const std::size_t at = indexes[1];
  const std::uint64_t chunk = Get64(bytes, at + 9 + 16);  // after the two times
  Put64(bytes, at + 9 + 16, chunk + 3);
  FixWholeFileCrcs(bytes);
  const DoctorReport r = Diagnose(bytes);
  EXPECT_TRUE(
      Has(r, Severity::kError, at, "Chunk Index",
          "chunk_start_offset " + std::to_string(chunk + 3) + ": no Chunk record starts there"))
      << All(r);
  EXPECT_TRUE(Has(r, Severity::kError, chunk, "Chunk", "no Chunk Index")) << All(r);
  EXPECT_EQ(r.findings.size(), 2U) << All(r);
}

TEST(Doctor, WrongMessageIndexEntry) {
  const SampleRecording sample = Sample(Compression::kNone);
  const Recording full = McapReader().ReadAll(sample.bytes);
  const ChunkIndex& ci = full.chunk_indexes.at(0);
  std::vector<std::byte> bytes = sample.bytes;
  const std::size_t index = ci.message_index_offsets.begin()->second;
  // channel (2), byte length (4), then (log_time, offset) pairs: move the first offset by one.
  const std::size_t entry_offset = index + 9 + 2 + 4 + 8;
  Put64(bytes, entry_offset, Get64(bytes, entry_offset) + 1);
  FixWholeFileCrcs(bytes);
  const DoctorReport r = Diagnose(bytes);
  ASSERT_EQ(r.findings.size(), 1U) << All(r);
  EXPECT_TRUE(Has(r, Severity::kError, index, "Message Index", "where no Message record starts"))
      << All(r);
}

TEST(Doctor, WrongStatisticsCount) {
  const SampleRecording sample = Sample(Compression::kZstd);
  std::vector<std::byte> bytes = sample.bytes;
  const auto stats = SummaryRecords(bytes, Opcode::kStatistics);
  ASSERT_EQ(stats.size(), 1U);
  Put64(bytes, stats[0] + 9, sample.messages.size() + 1);
  FixWholeFileCrcs(bytes);
  const DoctorReport r = Diagnose(bytes);
  ASSERT_EQ(r.findings.size(), 1U) << All(r);
  EXPECT_TRUE(Has(r, Severity::kError, stats[0], "Statistics",
                  "message_count is " + std::to_string(sample.messages.size() + 1) +
                      ", the file holds " + std::to_string(sample.messages.size())))
      << All(r);
}

TEST(Doctor, WrongSummaryOffset) {
  const SampleRecording sample = Sample(Compression::kZstd);
  std::vector<std::byte> bytes = sample.bytes;
  const auto offsets = SummaryRecords(bytes, Opcode::kSummaryOffset);
  ASSERT_GE(offsets.size(), 2U);
  // group_opcode (1), group_start (8), group_length (8): shorten the first group by one byte.
  const std::size_t length_at = offsets[0] + 9 + 1 + 8;
  Put64(bytes, length_at, Get64(bytes, length_at) - 1);
  FixWholeFileCrcs(bytes);
  const DoctorReport r = Diagnose(bytes);
  ASSERT_EQ(r.findings.size(), 1U) << All(r);
  EXPECT_TRUE(Has(r, Severity::kError, offsets[0], "Summary Offset", "ends inside a record"))
      << All(r);
}

TEST(Doctor, LogTimeOutsideItsChunkRange) {
  const SampleRecording sample = Sample(Compression::kZstd);
  const ChunkIndex ci = McapReader().ReadAll(sample.bytes).chunk_indexes.at(1);
  std::vector<std::byte> bytes = sample.bytes;
  // The chunk record's message_start_time: one ns after its first message.
  Put64(bytes, ci.chunk_start_offset + 9, ci.message_start_time + 1);
  FixWholeFileCrcs(bytes);
  const DoctorReport r = Diagnose(bytes);
  EXPECT_TRUE(Has(r, Severity::kError, ci.chunk_start_offset, "Chunk",
                  "have a log_time outside its message_start_time..message_end_time"))
      << All(r);
  // ... and its Chunk Index no longer agrees with it.
  EXPECT_TRUE(Has(r, Severity::kError, SummaryRecords(bytes, Opcode::kChunkIndex)[1], "Chunk Index",
                  "message_start_time is " + std::to_string(ci.message_start_time)))
      << All(r);
  EXPECT_EQ(r.findings.size(), 2U) << All(r);
}

TEST(Doctor, ChunksOutOfTimeOrderAreAWarning) {
  MemorySink sink;
  std::uint64_t second_chunk = 0;
  {
    McapWriter writer(sink);
    const auto ch = writer.AddChannel("/t", "cdr", 0);
    const std::byte payload[4] = {};
    writer.Write({ch, 0, 2000, 2000, payload});
    writer.Write({ch, 1, 3000, 3000, payload});
    writer.CloseChunk();
    second_chunk = writer.bytes_written();
    writer.Write({ch, 2, 1000, 1000, payload});  // earlier than the first chunk
    writer.Close();
  }
  const DoctorReport r = Diagnose(sink.bytes());
  EXPECT_EQ(r.errors(), 0U) << All(r);
  ASSERT_EQ(r.findings.size(), 1U) << All(r);
  EXPECT_TRUE(Has(r, Severity::kWarning, second_chunk, "Chunk", "out of time order")) << All(r);
}

TEST(Doctor, CutFileIsIncomplete) {
  const SampleRecording sample = Sample(Compression::kZstd);
  const ChunkIndex ci = McapReader().ReadAll(sample.bytes).chunk_indexes.at(2);
  const std::size_t cut = ci.chunk_start_offset + 40;
  const DoctorReport r = Diagnose(std::span<const std::byte>(sample.bytes.data(), cut));
  EXPECT_FALSE(r.complete);
  EXPECT_TRUE(Has(r, Severity::kError, cut, "Footer", "incomplete")) << All(r);
  EXPECT_TRUE(Has(r, Severity::kError, ci.chunk_start_offset, "Chunk", "the file is cut inside it"))
      << All(r);
}

TEST(Doctor, NotMcap) {
  const std::string text = "plain text, not MCAP";
  const DoctorReport r = Diagnose(AsBytes(text));
  ASSERT_EQ(r.findings.size(), 1U);
  EXPECT_TRUE(Has(r, Severity::kError, 0, "file", "not an MCAP file")) << All(r);
}

}  // namespace
}  // namespace wmr::mcap
