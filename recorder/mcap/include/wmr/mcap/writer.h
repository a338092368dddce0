#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/records.h"

namespace wmr::mcap {

struct WriterOptions {
  std::string profile;              // Header.profile; "" = no well-known profile
  std::string library = "wmr-hil";  // Header.library
  Compression compression = Compression::kZstd;
  // A chunk is closed once its uncompressed records reach this many bytes.
  std::size_t chunk_size_bytes = std::size_t{1} << 20;
  // A chunk is also closed once the log times of its messages span this long (crash safety at
  // low message rates). Zero disables the rule.
  std::chrono::milliseconds chunk_log_time_threshold{1000};
  int zstd_level = 3;  // 1 (fast) .. 19; only used with Compression::kZstd
};

// Writes one MCAP file, single pass, to a ByteSink:
//
//   magic, Header, { Schema | Channel | Metadata | Chunk, Message Index... }, Data End,
//   summary (Schema..., Channel..., Statistics, Chunk Index..., Metadata Index...),
//   Summary Offset..., Footer, magic
//
// Schema and Channel records go into the data section outside chunks as soon as they are added,
// hence before any chunk that uses them, and are repeated in the summary. Messages are grouped
// into chunks (compressed per WriterOptions, CRC32 of the uncompressed records); each closed chunk
// and its Message Index records are followed by ByteSink::Flush(), so a recorder killed at any
// point leaves a file whose every closed chunk is readable (McapReader reports it incomplete).
//
// Errors: misuse (unknown channel or schema id, writing after Close, too many ids) throws
// std::invalid_argument / std::logic_error / std::length_error; sink failures propagate
// (std::system_error for FileSink). After a sink failure the writer is unusable.
// Not thread-safe; not real-time safe (allocates, compresses, and Flush may block on fdatasync).
class McapWriter {
 public:
  // Writes the magic and the Header record. Throws std::invalid_argument on bad options.
  McapWriter(ByteSink& sink, WriterOptions options = {});
  // Calls Close() if it has not been called, swallowing any error (call Close() to see them).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Adds a schema (ids 1, 2, ... in call order) and writes its record. `data` is the schema text,
  // e.g. IDL for encoding "omgidl".
  std::uint16_t AddSchema(std::string_view name, std::string_view encoding,
                          std::span<const std::byte> data);
  std::uint16_t AddSchema(std::string_view name, std::string_view encoding, std::string_view text) {
    return AddSchema(name, encoding, AsBytes(text));
  }
  // Adds a channel (ids 1, 2, ... in call order) and writes its record. schema_id is 0 or an id
  // returned by AddSchema.
  std::uint16_t AddChannel(std::string_view topic, std::string_view message_encoding,
                           std::uint16_t schema_id, const KeyValueMap& metadata = {});

  // Appends a message to the open chunk; closes the chunk when a threshold is reached.
  // message.channel_id must come from AddChannel.
  void Write(const MessageView& message);

  // Writes a Metadata record to the data section (outside chunks).
  void WriteMetadata(std::string_view name, const KeyValueMap& metadata);

  // Closes the open chunk now (no-op when it holds no message) and flushes the sink. A recorder
  // calls it from a wall-clock timer to bound what a crash can lose when messages are rare.
  void CloseChunk();

  // Closes the open chunk, writes Data End, the summary, the Summary Offsets, the Footer and the
  // closing magic, and flushes. Idempotent.
  void Close();

  bool closed() const noexcept { return closed_; }
  // Messages in chunks already closed and flushed: what a crash now would keep.
  std::uint64_t durable_messages() const noexcept { return durable_messages_; }
  // Counts so far (the Statistics record Close() writes).
  const Statistics& statistics() const noexcept { return statistics_; }
  // Bytes handed to the sink so far.
  std::uint64_t bytes_written() const noexcept { return offset_; }

 private:
  void Emit(std::span<const std::byte> bytes);
  void EmitRecord(const std::vector<std::byte>& record);
  void RequireOpen() const;

  ByteSink& sink_;
  WriterOptions options_;
  bool closed_ = false;
  bool in_data_section_ = true;
  std::uint64_t offset_ = 0;    // bytes emitted so far == file offset of the next byte
  std::uint32_t data_crc_ = 0;  // running CRC32 of the data section (file start onwards)
  std::uint64_t durable_messages_ = 0;

  std::vector<Schema> schemas_;    // schemas_[id - 1]
  std::vector<Channel> channels_;  // channels_[id - 1]
  Statistics statistics_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;

  // The open chunk: its uncompressed records and, per channel, (log_time, offset in records).
  std::vector<std::byte> chunk_records_;
  std::map<std::uint16_t, std::vector<std::pair<Timestamp, std::uint64_t>>> chunk_message_index_;
  std::uint64_t chunk_messages_ = 0;
  Timestamp chunk_start_time_ = 0;
  Timestamp chunk_end_time_ = 0;

  std::vector<std::byte> scratch_;     // one record being built
  std::vector<std::byte> compressed_;  // compressed chunk records
};

}  // namespace wmr::mcap
