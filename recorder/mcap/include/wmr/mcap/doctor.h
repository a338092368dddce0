#pragma once

// Checking a recording record by record (wmr-mcap doctor): every CRC, every index and the time
// order, each problem named with the record's offset and what was expected and found. Pure:
// bytes in, a report out.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace wmr::mcap {

enum class Severity {
  kError,    // the file breaks the MCAP spec or disagrees with itself (CRC, index, count, range)
  kWarning,  // legal but a reader may mishandle it (chunks out of time order, no chunk indexes)
};

struct Finding {
  Severity severity = Severity::kError;
  std::uint64_t offset = 0;  // file offset of the record (its opcode byte); file size for "end"
  std::string record;        // the record's type: "Chunk", "Chunk Index", "Footer", ...
  std::string problem;       // what is wrong: what was expected and what was found
};

struct DoctorReport {
  std::uint64_t file_bytes = 0;
  bool complete = false;      // Footer and closing magic at the end
  std::uint64_t records = 0;  // records walked, outside chunks
  std::uint64_t chunks = 0;
  std::uint64_t messages = 0;
  std::vector<Finding> findings;  // in file order of discovery, at most DoctorOptions::max_findings
  std::uint64_t findings_dropped = 0;  // beyond max_findings

  std::size_t errors() const noexcept;
  std::size_t warnings() const noexcept;
  bool clean() const noexcept { return findings.empty() && findings_dropped == 0; }
};

struct DoctorOptions {
  std::size_t max_findings = 1000;
};

// Checks, in one pass over the data section and one over the summary:
// - structure: magic at both ends, Header first, every record's length within the file, every
//   field within its record, Data End before the summary, only summary records after it;
// - CRCs: each chunk's uncompressed records, the data section (Data End), the summary (Footer);
//   a chunk that does not decompress to its declared size;
// - indexes: each Message Index entry points at a Message record of its channel with its log
//   time, one per message; each Chunk Index names a Chunk record at its offset with its length,
//   times, compression, sizes, Message Index offsets and length; every chunk has a Chunk Index;
//   Metadata Index entries; Statistics counts (messages, per channel, schemas, channels,
//   metadata, chunks, attachments, first/last time); Summary Offset groups; the Footer's offsets;
// - time: every message's log_time within its chunk's [message_start_time, message_end_time]
//   (error), the range tight (warning), chunks in order of their start times (warning).
// Never throws for any input (a std::bad_alloc aside).
DoctorReport Diagnose(std::span<const std::byte> file, const DoctorOptions& options = {});

}  // namespace wmr::mcap
