#pragma once

// The records of the MCAP container format, as plain value types. Field names and widths follow
// the MCAP specification (https://mcap.dev/spec); every multi-byte integer on disk is
// little-endian. Times are nanoseconds since an epoch the recording chooses (wmr-hil: Unix).

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace wmr::mcap {

// Nanoseconds since the recording's epoch.
using Timestamp = std::uint64_t;
// Map<string, string> of the spec; std::map so that serialisation is ordered and deterministic.
using KeyValueMap = std::map<std::string, std::string>;

// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': opens and closes every MCAP file (major version '0').
inline constexpr std::array<std::byte, 8> kMagic = {std::byte{0x89}, std::byte{'M'}, std::byte{'C'},
                                                    std::byte{'A'},  std::byte{'P'}, std::byte{'0'},
                                                    std::byte{'\r'}, std::byte{'\n'}};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Every record is <opcode: uint8><content length: uint64><content>.
inline constexpr std::size_t kRecordPrefixBytes = 1 + 8;

enum class Compression { kNone, kZstd, kLz4 };

// The spec's name of a compression ("", "zstd", "lz4"; lz4 means the LZ4 *frame* format).
std::string_view CompressionName(Compression compression) noexcept;

struct Header {
  std::string profile;
  std::string library;
  bool operator==(const Header&) const = default;
};

struct Schema {
  std::uint16_t id{};  // never 0 (0 means "no schema" in a Channel)
  std::string name;
  std::string encoding;  // e.g. "omgidl"
  std::vector<std::byte> data;
  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id{};
  std::uint16_t schema_id{};  // 0: no schema
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  KeyValueMap metadata;
  bool operator==(const Channel&) const = default;
};

// A message whose payload the caller owns; what the writer takes and the reader's visitor gets.
struct MessageView {
  std::uint16_t channel_id{};
  std::uint32_t sequence{};
  Timestamp log_time{};
  Timestamp publish_time{};
  std::span<const std::byte> data;
};

// A message that owns its payload.
struct Message {
  std::uint16_t channel_id{};
  std::uint32_t sequence{};
  Timestamp log_time{};
  Timestamp publish_time{};
  std::vector<std::byte> data;
  bool operator==(const Message&) const = default;
};

struct Metadata {
  std::string name;
  KeyValueMap metadata;
  bool operator==(const Metadata&) const = default;
};

struct Statistics {
  std::uint64_t message_count{};
  std::uint16_t schema_count{};
  std::uint32_t channel_count{};
  std::uint32_t attachment_count{};
  std::uint32_t metadata_count{};
  std::uint32_t chunk_count{};
  Timestamp message_start_time{};  // 0 when there are no messages
  Timestamp message_end_time{};    // 0 when there are no messages
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  bool operator==(const Statistics&) const = default;
};

struct ChunkIndex {
  Timestamp message_start_time{};
  Timestamp message_end_time{};
  std::uint64_t chunk_start_offset{};  // bytes from the start of the file to the Chunk record
  std::uint64_t chunk_length{};        // bytes of the Chunk record, opcode and length included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel id -> file offset
  std::uint64_t message_index_length{};  // bytes of all Message Index records after the chunk
  std::string compression;
  std::uint64_t compressed_size{};
  std::uint64_t uncompressed_size{};
  bool operator==(const ChunkIndex&) const = default;
};

struct MetadataIndex {
  std::uint64_t offset{};  // bytes from the start of the file to the Metadata record
  std::uint64_t length{};  // bytes of the record, opcode and length included
  std::string name;
  bool operator==(const MetadataIndex&) const = default;
};

// The bytes of a string, for schema texts and payloads given as text.
inline std::span<const std::byte> AsBytes(std::string_view text) noexcept {
  return std::as_bytes(std::span<const char>(text.data(), text.size()));
}

}  // namespace wmr::mcap
