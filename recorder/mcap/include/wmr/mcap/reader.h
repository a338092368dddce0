#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmr/mcap/records.h"

namespace wmr::mcap {

// A file that is not MCAP, or is corrupted: bad magic, a record length that cannot be, a CRC
// mismatch, a malformed record, a chunk that does not decompress, a message on an unknown
// channel. what() names the problem and the byte offset.
class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How much of a file could be read. A file without a footer (a writer that was killed) is not an
// error: the reader takes every complete record up to the first incomplete one and says so here.
struct ReadReport {
  bool complete = false;            // footer and closing magic present and consistent
  std::size_t complete_chunks = 0;  // chunks read and CRC-checked
  std::uint64_t messages = 0;       // messages delivered (inside and outside chunks)
  std::string problem;              // why the file is incomplete; empty when complete
  std::uint64_t valid_bytes = 0;    // offset where reading stopped (file size when complete)
};

// The largest uncompressed chunk the reader, doctor and recover accept by default: 128 MiB, 16 to
// 32 times the usual MCAP chunk (4-8 MiB; wmr-record's are smaller). A zstd frame of RLE blocks
// legitimately expands 16 KiB to 512 MiB, so a bound from the compressed size alone lets a
// damaged size field allocate that much (the mcap_repair fuzz target found one claiming 1 GB).
inline constexpr std::uint64_t kDefaultMaxChunkUncompressedBytes = std::uint64_t{1} << 27;

struct ReaderOptions {
  bool validate_crcs = true;  // chunk, data-section and summary CRCs (a stored 0 means "none")
  // Refuse chunks that claim a larger uncompressed size (a corrupted size must not allocate).
  std::uint64_t max_chunk_uncompressed_bytes = kDefaultMaxChunkUncompressedBytes;
};

// Receives the records of a file in file order. Schema and Channel records are delivered once per
// id (duplicates, e.g. the summary copies, are checked to be identical and not repeated). A
// MessageView's data points into the reader's buffers and is valid during the call only.
class McapVisitor {
 public:
  virtual ~McapVisitor() = default;
  virtual void OnHeader(const Header&) {}
  virtual void OnSchema(const Schema&) {}
  virtual void OnChannel(const Channel&) {}
  virtual void OnMessage(const MessageView&) {}
  virtual void OnMetadata(const Metadata&) {}
  virtual void OnStatistics(const Statistics&) {}
  virtual void OnChunkIndex(const ChunkIndex&) {}
};

// Everything in a file, owned.
struct Recording {
  Header header;
  std::vector<Schema> schemas;    // in order of first appearance
  std::vector<Channel> channels;  // in order of first appearance
  std::vector<Message> messages;  // in file order
  std::vector<Metadata> metadata;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  ReadReport report;
};

// Outcome of the non-throwing read: `recording` is set exactly when `error` is empty.
struct ReadResult {
  std::optional<Recording> recording;
  std::string error;
};

// Reads an MCAP file held in memory. Never reads outside `file`.
//
// Error contract: Read and ReadAll throw McapError for non-MCAP or corrupted input (empty input and
// inputs shorter than the magic included); a truncated file is not an error (see ReadReport).
// TryReadAll is noexcept and returns the error text instead, for callers at a boundary that must
// not throw (it also turns std::bad_alloc into an error). On an exception, the visitor may already
// have received the records before the faulty one.
class McapReader {
 public:
  explicit McapReader(ReaderOptions options = {}) : options_(options) {}

  ReadReport Read(std::span<const std::byte> file, McapVisitor& visitor) const;
  Recording ReadAll(std::span<const std::byte> file) const;
  ReadResult TryReadAll(std::span<const std::byte> file) const noexcept;

 private:
  ReaderOptions options_;
};

}  // namespace wmr::mcap
