// What a reader must survive: files cut at every byte (a killed recorder), flipped bytes, lengths
// that cannot be, and inputs that are not MCAP. Never a crash, never a read out of bounds (run
// under the sanitizers with WMR_SANITIZE=ON), always either an error or an honest ReadReport.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sample_recording.h"
#include "serialization.h"
#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/writer.h"

namespace wmr::mcap {
namespace {

using testing::ExpectedAfterCut;
using testing::SampleRecording;
using testing::SampleSpec;
using testing::WriteSample;

SampleRecording SmallSample(Compression compression) {
  SampleSpec spec;
  spec.options.compression = compression;
  spec.options.chunk_size_bytes = 450;  // 5-6 chunks in 2-3 kB
  spec.messages = 45;
  return WriteSample(spec);
}

std::vector<std::uint64_t> ChunkEnds(const Recording& full) {
  std::vector<std::uint64_t> ends;
  for (const ChunkIndex& ci : full.chunk_indexes) {
    ends.push_back(ci.chunk_start_offset + ci.chunk_length);
  }
  return ends;
}

class Truncation : public ::testing::TestWithParam<Compression> {};

TEST_P(Truncation, EveryCutRecoversExactlyTheCompleteChunks) {
  const SampleRecording sample = SmallSample(GetParam());
  const McapReader reader;
  const Recording full = reader.ReadAll(sample.bytes);
  ASSERT_TRUE(full.report.complete);
  ASSERT_GE(full.chunk_indexes.size(), 4U);
  const auto ends = ChunkEnds(full);

  for (std::size_t cut = 0; cut < sample.bytes.size(); ++cut) {
    const std::span<const std::byte> prefix(sample.bytes.data(), cut);
    const ReadResult result = reader.TryReadAll(prefix);
    if (cut < kMagic.size()) {
      EXPECT_FALSE(result.recording.has_value()) << cut;
      EXPECT_NE(result.error.find("not an MCAP file"), std::string::npos) << result.error;
      continue;
    }
    ASSERT_TRUE(result.recording.has_value()) << "cut " << cut << ": " << result.error;
    const Recording& r = *result.recording;
    const auto expected = ExpectedAfterCut(sample, ends, cut);
    EXPECT_FALSE(r.report.complete) << cut;
    EXPECT_FALSE(r.report.problem.empty()) << cut;
    EXPECT_LE(r.report.valid_bytes, cut);
    ASSERT_EQ(r.report.complete_chunks, expected.complete_chunks) << "cut " << cut;
    ASSERT_EQ(r.report.messages, expected.messages) << "cut " << cut;
    ASSERT_EQ(r.messages.size(), expected.messages);
    for (std::size_t i = 0; i < r.messages.size(); ++i) {
      ASSERT_EQ(r.messages[i], sample.messages[i]) << "cut " << cut << " message " << i;
    }
    std::vector<std::string> names;
    for (const Metadata& m : r.metadata) {
      names.push_back(m.name);
    }
    EXPECT_EQ(names, expected.metadata_names) << "cut " << cut;
  }
}

TEST_P(Truncation, EveryFlippedByteIsAnErrorOrAnIncompleteFile) {
  const SampleRecording sample = SmallSample(GetParam());
  const McapReader reader;
  std::vector<std::byte> bytes = sample.bytes;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] ^= std::byte{0x5A};
    const ReadResult result = reader.TryReadAll(bytes);
    // A flip in the closing magic or the footer's prefix makes the file look cut off; any other
    // flip must be caught by a CRC or a structural check.
    EXPECT_TRUE(!result.error.empty() || !result.recording->report.complete) << "byte " << i;
    bytes[i] ^= std::byte{0x5A};
  }
}

INSTANTIATE_TEST_SUITE_P(EachCompression, Truncation,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& info) {
                           const auto name = CompressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

TEST(Corruption, FlippedByteInsideAChunkFailsItsCrc) {
  const SampleRecording sample = SmallSample(Compression::kNone);
  const Recording full = McapReader().ReadAll(sample.bytes);
  const ChunkIndex& ci = full.chunk_indexes.at(1);
  // Uncompressed records sit at the end of the chunk record.
  const std::size_t records_start = ci.chunk_start_offset + ci.chunk_length - ci.compressed_size;
  // Cut after this chunk so that only the chunk CRC (no data-section CRC) can catch the flip.
  const std::size_t cut = ci.chunk_start_offset + ci.chunk_length;
  for (std::size_t i = records_start; i < cut; i += 7) {
    std::vector<std::byte> bytes(sample.bytes.begin(), sample.bytes.begin() + cut);
    bytes[i] ^= std::byte{0x01};
    const ReadResult result = McapReader().TryReadAll(bytes);
    ASSERT_FALSE(result.recording.has_value()) << "byte " << i;
    EXPECT_NE(result.error.find("CRC mismatch"), std::string::npos) << result.error;
    EXPECT_NE(result.error.find("chunk at byte " + std::to_string(ci.chunk_start_offset)),
              std::string::npos)
        << result.error;
  }
}

TEST(Corruption, CompressedChunkCorruptionNeverYieldsWrongMessages) {
  for (const Compression c : {Compression::kZstd, Compression::kLz4}) {
    const SampleRecording sample = SmallSample(c);
    const Recording full = McapReader().ReadAll(sample.bytes);
    const ChunkIndex& ci = full.chunk_indexes.at(0);
    const std::size_t end = ci.chunk_start_offset + ci.chunk_length;
    // Cut after the chunk: no data-section CRC, only decompression and the chunk CRC.
    const std::vector<std::byte> cut(sample.bytes.begin(), sample.bytes.begin() + end);
    const std::vector<Message> before = McapReader().ReadAll(cut).messages;
    std::size_t errors = 0;
    for (std::size_t i = end - ci.compressed_size; i < end; ++i) {
      std::vector<std::byte> bytes = cut;
      bytes[i] ^= std::byte{0x10};
      const ReadResult result = McapReader().TryReadAll(bytes);
      if (!result.error.empty()) {
        ++errors;
        continue;
      }
      // A few bits of a compressed frame do not change its output (e.g. zstd's unused frame
      // header bit): then the CRC matches and the messages must be exactly the originals.
      EXPECT_EQ(result.recording->messages, before) << ci.compression << " byte " << i;
    }
    EXPECT_GT(errors, (ci.compressed_size * 9) / 10) << ci.compression;
  }
}

TEST(Corruption, ImpossibleLengthInACompleteFileIsAnError) {
  const SampleRecording sample = SmallSample(Compression::kZstd);
  const Recording full = McapReader().ReadAll(sample.bytes);
  std::vector<std::byte> bytes = sample.bytes;
  const std::size_t at = full.chunk_indexes.at(0).chunk_start_offset;
  detail::PatchU64(bytes, at + 1, std::uint64_t{1} << 62);
  const ReadResult result = McapReader().TryReadAll(bytes);
  ASSERT_FALSE(result.recording.has_value());
  EXPECT_NE(result.error.find("impossible record"), std::string::npos) << result.error;
}

TEST(Corruption, ImpossibleLengthInACutFileEndsTheRead) {
  const SampleRecording sample = SmallSample(Compression::kZstd);
  const Recording full = McapReader().ReadAll(sample.bytes);
  const std::size_t at = full.chunk_indexes.at(2).chunk_start_offset;
  std::vector<std::byte> bytes(sample.bytes.begin(), sample.bytes.begin() + at + 100);
  detail::PatchU64(bytes, at + 1, ~std::uint64_t{0});
  const Recording r = McapReader().ReadAll(bytes);
  EXPECT_FALSE(r.report.complete);
  EXPECT_EQ(r.report.complete_chunks, 2U);
  EXPECT_NE(r.report.problem.find("Chunk record at byte " + std::to_string(at)), std::string::npos)
      << r.report.problem;
}

// Found with a seed made for the recording fuzz target (recorder/fuzz; its -malloc_limit_mb
// reported it): a zstd chunk's declared size was checked
// against its frame header only, and both can claim up to the reader's limit from a few bytes:
// a 2 KB file made the reader allocate 512 MiB. The size is now checked against what the frame's
// blocks can make before anything is allocated.
TEST(Corruption, ZstdChunkClaimingMoreThanItsBlocksMakeIsRefusedUpFront) {
  const SampleRecording sample = SmallSample(Compression::kZstd);
  const Recording full = McapReader().ReadAll(sample.bytes);
  const std::size_t at = full.chunk_indexes.at(1).chunk_start_offset;
  std::vector<std::byte> bytes(sample.bytes.begin(), sample.bytes.begin() + at);
  // Under the reader's 128 MiB limit (kDefaultMaxChunkUncompressedBytes), so the block bound is
  // what refuses it.
  constexpr std::uint64_t kClaim = std::uint64_t{1} << 26;
  // One zstd frame: single segment, 4-byte content size 2^26, then one last RLE block of 128 KiB.
  std::vector<std::byte> frame;
  for (const unsigned b : {0x28U, 0xB5U, 0x2FU, 0xFDU, 0xA0U}) frame.push_back(std::byte(b));
  detail::PutU32(frame, static_cast<std::uint32_t>(kClaim));
  const std::uint32_t block = (128U * 1024U) << 3 | 1U << 1 | 1U;
  for (int i = 0; i < 3; ++i) frame.push_back(std::byte((block >> (8 * i)) & 0xFFU));
  frame.push_back(std::byte{0});
  std::vector<std::byte> content;
  detail::PutU64(content, 0);
  detail::PutU64(content, 0);
  detail::PutU64(content, kClaim);  // uncompressed_size, as the frame says
  detail::PutU32(content, 0);       // no CRC
  detail::PutString(content, "zstd");
  detail::PutU64(content, frame.size());
  detail::PutBytes(content, frame);
  detail::PutU8(bytes, static_cast<std::uint8_t>(Opcode::kChunk));
  detail::PutU64(bytes, content.size());
  detail::PutBytes(bytes, content);
  const ReadResult result = McapReader().TryReadAll(bytes);
  ASSERT_FALSE(result.recording.has_value());
  EXPECT_NE(result.error.find("declares 67108864 bytes, its zstd blocks make at most 131072"),
            std::string::npos)
      << result.error;

  // What compresses that well for real still reads: 512 KiB of zeros in a few dozen bytes.
  MemorySink sink;
  WriterOptions options;
  options.compression = Compression::kZstd;
  McapWriter writer(sink, options);
  const std::uint16_t channel = writer.AddChannel("zeros", "raw", 0);
  const std::vector<std::byte> zeros(512 * 1024, std::byte{0});
  writer.Write(
      {.channel_id = channel, .sequence = 1, .log_time = 1, .publish_time = 1, .data = zeros});
  writer.Close();
  const Recording back = McapReader().ReadAll(sink.bytes());
  ASSERT_EQ(back.messages.size(), 1U);
  EXPECT_EQ(back.messages[0].data, zeros);
  EXPECT_LT(back.chunk_indexes.at(0).compressed_size, 1024U);
}

TEST(Corruption, ZeroFilledTailIsReportedAsATornWrite) {
  const SampleRecording sample = SmallSample(Compression::kLz4);
  const Recording full = McapReader().ReadAll(sample.bytes);
  const std::size_t end =
      full.chunk_indexes.at(1).chunk_start_offset + full.chunk_indexes.at(1).chunk_length;
  std::vector<std::byte> bytes(sample.bytes.begin(), sample.bytes.begin() + end);
  bytes.resize(bytes.size() + 4096, std::byte{0});  // what ext4 can leave after a power cut
  const Recording r = McapReader().ReadAll(bytes);
  EXPECT_FALSE(r.report.complete);
  EXPECT_EQ(r.report.complete_chunks, 2U);
  EXPECT_NE(r.report.problem.find("torn write"), std::string::npos) << r.report.problem;
}

TEST(NotMcap, EmptyInputIsAClearError) {
  const ReadResult result = McapReader().TryReadAll({});
  EXPECT_FALSE(result.recording.has_value());
  EXPECT_EQ(result.error, "empty input (0 bytes): not an MCAP file");
  EXPECT_THROW(McapReader().ReadAll({}), McapError);
}

TEST(NotMcap, OtherFilesAreAClearError) {
  const std::string text = "%PDF-1.7\nthis is not a recording, but it is long enough to read\n";
  const ReadResult result = McapReader().TryReadAll(AsBytes(text));
  EXPECT_FALSE(result.recording.has_value());
  EXPECT_EQ(result.error, "not an MCAP file: the first 8 bytes are not the MCAP magic");
  const ReadResult only_magic = McapReader().TryReadAll(kMagic);
  ASSERT_TRUE(only_magic.recording.has_value()) << only_magic.error;
  EXPECT_FALSE(only_magic.recording->report.complete);
  EXPECT_NE(only_magic.recording->report.problem.find("before the Header"), std::string::npos);
}

TEST(NotMcap, MagicThenGarbageIsAnError) {
  std::vector<std::byte> bytes(kMagic.begin(), kMagic.end());
  for (const char c : std::string("\x05garbage that is not a header record")) {
    bytes.push_back(static_cast<std::byte>(c));
  }
  const ReadResult result = McapReader().TryReadAll(bytes);
  // The first "record" claims an enormous length: in a file without footer that reads as a cut.
  ASSERT_TRUE(result.recording.has_value()) << result.error;
  EXPECT_FALSE(result.recording->report.complete);
  EXPECT_EQ(result.recording->report.messages, 0U);
}

}  // namespace
}  // namespace wmr::mcap
