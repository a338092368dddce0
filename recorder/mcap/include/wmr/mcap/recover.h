#pragma once

// Rebuilding a complete MCAP file from what can be read of a cut or damaged one (wmr-mcap
// recover). Pure: bytes in, bytes out through a ByteSink, a report of what was kept and lost.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/records.h"

namespace wmr::mcap {

// One thing of the input that did not make it into the output, or made it only in part.
struct RecoveryLoss {
  std::uint64_t offset = 0;  // file offset of the record concerned (of its opcode byte)
  std::string record;        // its type ("Chunk", "Header", ...) or "bytes" for a skipped range
  std::string what;          // what was lost and why, with the figures
};

struct RecoveryReport {
  // The input had Data End, summary and footer, nothing was lost and no fault noted.
  bool input_complete = false;
  std::uint64_t input_bytes = 0;
  std::uint64_t output_bytes = 0;
  std::uint64_t messages_kept = 0;
  std::map<std::string, std::uint64_t> messages_per_topic;  // kept, by topic
  std::uint64_t chunks_whole = 0;                           // read entirely, CRC checked
  std::uint64_t chunks_partial = 0;  // cut: whole records of the readable prefix kept
  std::uint64_t chunks_lost = 0;     // nothing kept (cut in its header, corrupt, bad CRC)
  std::uint64_t schemas = 0;
  std::uint64_t channels = 0;
  std::uint64_t metadata = 0;
  bool ids_renumbered = false;  // schema or channel ids were not 1..n in the input
  std::vector<RecoveryLoss> losses;
  // Faults found that cost no message (e.g. a data-section CRC mismatch while every chunk passed
  // its own CRC): what the rebuilt file no longer has.
  std::vector<RecoveryLoss> notes;
};

struct RecoverOptions {
  // Compression of the output's chunks; default: that of the input's first chunk (zstd if none).
  std::optional<Compression> compression;
  int zstd_level = 3;
};

// Reads `input` as far as it can and writes to `out` a complete MCAP file: the Header, every
// schema and channel found (in the data section or the summary), the metadata, and every whole
// Message record, in their input order and with the input's chunk boundaries, then Data End, a
// summary (schemas, channels, Statistics, Chunk Index, Metadata Index), Summary Offsets, Footer.
//
// What is kept:
// - a chunk read whole whose CRC matches (or has none stored): all its messages;
// - a chunk cut by the end of the file (a killed recorder): the whole Message records of the part
//   that can be decompressed. Uncompressed: every record before the cut. zstd and lz4: the
//   records of every block that is whole before the cut (zstd blocks hold up to 128 KiB, lz4
//   blocks 64 KiB by default, so a small chunk cut anywhere yields nothing but a cut at the lz4
//   end mark yields all of it). A tail of zero bytes (a torn write) counts as cut away.
// - after damage in the middle (an impossible length, a zero opcode, a malformed record) the
//   scan resumes at the next Chunk record whose CRC verifies, and says which bytes it skipped.
// What is dropped, and listed in `losses`: a chunk whose CRC does not match or that does not
// decompress (its payload cannot be trusted), messages on a channel with no Channel record,
// attachments (not written by this library).
//
// Throws McapError when `input` is not MCAP (no magic); sink errors propagate.
RecoveryReport Recover(std::span<const std::byte> input, ByteSink& out,
                       const RecoverOptions& options = {});

}  // namespace wmr::mcap
