#pragma once

// Reading what can be read of a damaged or cut MCAP file (internal to wmr::mcap): the common
// scan under Recover() and Inspect(). Unlike McapReader, it never stops at the first fault: it
// records what it could not read and goes on where the format lets it.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "wmr/mcap/records.h"
#include "wmr/mcap/recover.h"

namespace wmr::mcap::detail {

// The fixed fields of a Chunk record; `records_at` is where its records start in the content.
struct ChunkHeader {
  Timestamp message_start_time{};
  Timestamp message_end_time{};
  std::uint64_t uncompressed_size{};
  std::uint32_t uncompressed_crc{};
  std::string compression;
  std::uint64_t records_size{};
  std::size_t records_at{};
};

// The chunk's fixed fields from `content` (which may be cut); nullopt when they are not all
// there or do not parse.
std::optional<ChunkHeader> ParseChunkHeader(std::span<const std::byte> content);

// A Message record's content; nullopt when it is shorter than the fixed fields.
std::optional<MessageView> ParseMessage(std::span<const std::byte> content);

// A chunk as far as it could be read.
struct SalvagedChunk {
  std::uint64_t offset = 0;        // of the Chunk record; for loose messages, of the first one
  std::uint64_t record_bytes = 0;  // bytes of the record present in the file
  bool loose = false;              // Message records found outside any chunk
  ChunkHeader header;
  std::vector<Message> messages;  // the whole Message records, in chunk order
  // Every record read and the CRC matched (or none was stored); false for a cut chunk, whose
  // kept messages are whole records of a prefix but cannot be checked against its CRC.
  bool whole = false;
  std::uint64_t uncompressed_bytes_read = 0;  // of header.uncompressed_size
};

struct Salvage {
  std::uint64_t file_bytes = 0;
  bool header_found = false;
  Header header;
  std::map<std::uint16_t, Schema> schemas;                   // by id, first copy kept
  std::map<std::uint16_t, Channel> channels;                 // by id, first copy kept
  std::vector<std::variant<SalvagedChunk, Metadata>> items;  // in file order
  std::vector<RecoveryLoss> losses;                          // what could not be read
  std::vector<RecoveryLoss> notes;  // faults that lost nothing (a bad whole-file CRC)
  bool data_end_found = false;
  bool footer_found = false;  // <Footer><magic> at the end of the file
  std::uint64_t attachments_skipped = 0;
  std::uint64_t chunks_whole = 0;    // read entirely, CRC matched
  std::uint64_t chunks_partial = 0;  // cut: some whole messages kept
  std::uint64_t chunks_lost = 0;     // nothing kept
};

// Throws McapError only when `file` does not start with the MCAP magic.
Salvage SalvageFile(std::span<const std::byte> file);

}  // namespace wmr::mcap::detail
