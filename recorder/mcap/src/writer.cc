#include "wmr/mcap/writer.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "compression.h"
#include "serialization.h"
#include "wmr/mcap/crc32.h"

namespace wmr::mcap {

using detail::BeginRecord;
using detail::EndRecord;
using detail::PutBytes;
using detail::PutBytes32;
using detail::PutString;
using detail::PutStringMap;
using detail::PutU16;
using detail::PutU16U64Map;
using detail::PutU32;
using detail::PutU64;

namespace {

void SerializeSchema(std::vector<std::byte>& out, const Schema& s) {
  const auto at = BeginRecord(out, Opcode::kSchema);
  PutU16(out, s.id);
  PutString(out, s.name);
  PutString(out, s.encoding);
  PutBytes32(out, s.data);
  EndRecord(out, at);
}

void SerializeChannel(std::vector<std::byte>& out, const Channel& c) {
  const auto at = BeginRecord(out, Opcode::kChannel);
  PutU16(out, c.id);
  PutU16(out, c.schema_id);
  PutString(out, c.topic);
  PutString(out, c.message_encoding);
  PutStringMap(out, c.metadata);
  EndRecord(out, at);
}

void SerializeStatistics(std::vector<std::byte>& out, const Statistics& s) {
  const auto at = BeginRecord(out, Opcode::kStatistics);
  PutU64(out, s.message_count);
  PutU16(out, s.schema_count);
  PutU32(out, s.channel_count);
  PutU32(out, s.attachment_count);
  PutU32(out, s.metadata_count);
  PutU32(out, s.chunk_count);
  PutU64(out, s.message_start_time);
  PutU64(out, s.message_end_time);
  PutU16U64Map(out, s.channel_message_counts);
  EndRecord(out, at);
}

void SerializeChunkIndex(std::vector<std::byte>& out, const ChunkIndex& c) {
  const auto at = BeginRecord(out, Opcode::kChunkIndex);
  PutU64(out, c.message_start_time);
  PutU64(out, c.message_end_time);
  PutU64(out, c.chunk_start_offset);
  PutU64(out, c.chunk_length);
  PutU16U64Map(out, c.message_index_offsets);
  PutU64(out, c.message_index_length);
  PutString(out, c.compression);
  PutU64(out, c.compressed_size);
  PutU64(out, c.uncompressed_size);
  EndRecord(out, at);
}

void SerializeMetadataIndex(std::vector<std::byte>& out, const MetadataIndex& m) {
  const auto at = BeginRecord(out, Opcode::kMetadataIndex);
  PutU64(out, m.offset);
  PutU64(out, m.length);
  PutString(out, m.name);
  EndRecord(out, at);
}

}  // namespace

McapWriter::McapWriter(ByteSink& sink, WriterOptions options)
    : sink_(sink), options_(std::move(options)) {
  if (options_.chunk_size_bytes == 0) {
    throw std::invalid_argument("WriterOptions.chunk_size_bytes must be > 0, got 0");
  }
  if (options_.chunk_log_time_threshold.count() < 0) {
    throw std::invalid_argument("WriterOptions.chunk_log_time_threshold must be >= 0 ms, got " +
                                std::to_string(options_.chunk_log_time_threshold.count()));
  }
  if (options_.compression == Compression::kZstd &&
      (options_.zstd_level < 1 || options_.zstd_level > 19)) {
    throw std::invalid_argument("WriterOptions.zstd_level must be in [1, 19], got " +
                                std::to_string(options_.zstd_level));
  }
  chunk_records_.reserve(options_.chunk_size_bytes + options_.chunk_size_bytes / 8);
  Emit(kMagic);
  scratch_.clear();
  const auto at = BeginRecord(scratch_, Opcode::kHeader);
  PutString(scratch_, options_.profile);
  PutString(scratch_, options_.library);
  EndRecord(scratch_, at);
  EmitRecord(scratch_);
}

McapWriter::~McapWriter() {
  try {
    Close();
  } catch (...) {
    // Documented: Close() explicitly to see errors. The file then reads as a crashed recording.
  }
}

void McapWriter::Emit(std::span<const std::byte> bytes) {
  sink_.Write(bytes);
  offset_ += bytes.size();
  if (in_data_section_) {
    data_crc_ = Crc32Extend(data_crc_, bytes);
  }
}

void McapWriter::EmitRecord(const std::vector<std::byte>& record) { Emit(record); }

void McapWriter::RequireOpen() const {
  if (closed_) {
    throw std::logic_error("McapWriter: used after Close()");
  }
}

std::uint16_t McapWriter::AddSchema(std::string_view name, std::string_view encoding,
                                    std::span<const std::byte> data) {
  RequireOpen();
  if (schemas_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error("McapWriter: more than 65535 schemas");
  }
  Schema schema{static_cast<std::uint16_t>(schemas_.size() + 1), std::string(name),
                std::string(encoding), std::vector<std::byte>(data.begin(), data.end())};
  scratch_.clear();
  SerializeSchema(scratch_, schema);
  EmitRecord(scratch_);
  schemas_.push_back(std::move(schema));
  statistics_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t McapWriter::AddChannel(std::string_view topic, std::string_view message_encoding,
                                     std::uint16_t schema_id, const KeyValueMap& metadata) {
  RequireOpen();
  if (schema_id > schemas_.size()) {
    throw std::invalid_argument("McapWriter::AddChannel: unknown schema_id " +
                                std::to_string(schema_id) + " for topic " + std::string(topic));
  }
  if (channels_.size() >= std::numeric_limits<std::uint16_t>::max()) {
    throw std::length_error("McapWriter: more than 65535 channels");
  }
  Channel channel{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, std::string(topic),
                  std::string(message_encoding), metadata};
  scratch_.clear();
  SerializeChannel(scratch_, channel);
  EmitRecord(scratch_);
  channels_.push_back(std::move(channel));
  statistics_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return channels_.back().id;
}

void McapWriter::Write(const MessageView& message) {
  RequireOpen();
  if (message.channel_id == 0 || message.channel_id > channels_.size()) {
    throw std::invalid_argument("McapWriter::Write: unknown channel_id " +
                                std::to_string(message.channel_id));
  }
  // Message record (fixed 22-byte prefix, then the payload) appended to the open chunk.
  const std::uint64_t offset_in_chunk = chunk_records_.size();
  const auto at = BeginRecord(chunk_records_, Opcode::kMessage);
  PutU16(chunk_records_, message.channel_id);
  PutU32(chunk_records_, message.sequence);
  PutU64(chunk_records_, message.log_time);
  PutU64(chunk_records_, message.publish_time);
  PutBytes(chunk_records_, message.data);
  EndRecord(chunk_records_, at);
  chunk_message_index_[message.channel_id].emplace_back(message.log_time, offset_in_chunk);

  if (chunk_messages_ == 0) {
    chunk_start_time_ = chunk_end_time_ = message.log_time;
  } else {
    chunk_start_time_ = std::min(chunk_start_time_, message.log_time);
    chunk_end_time_ = std::max(chunk_end_time_, message.log_time);
  }
  ++chunk_messages_;

  if (statistics_.message_count == 0) {
    statistics_.message_start_time = statistics_.message_end_time = message.log_time;
  } else {
    statistics_.message_start_time = std::min(statistics_.message_start_time, message.log_time);
    statistics_.message_end_time = std::max(statistics_.message_end_time, message.log_time);
  }
  ++statistics_.message_count;
  ++statistics_.channel_message_counts[message.channel_id];

  const auto threshold_ns = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(options_.chunk_log_time_threshold)
          .count());
  if (chunk_records_.size() >= options_.chunk_size_bytes ||
      (threshold_ns > 0 && chunk_end_time_ - chunk_start_time_ >= threshold_ns)) {
    CloseChunk();
  }
}

void McapWriter::WriteMetadata(std::string_view name, const KeyValueMap& metadata) {
  RequireOpen();
  scratch_.clear();
  const auto at = BeginRecord(scratch_, Opcode::kMetadata);
  PutString(scratch_, name);
  PutStringMap(scratch_, metadata);
  EndRecord(scratch_, at);
  metadata_indexes_.push_back(MetadataIndex{offset_, scratch_.size(), std::string(name)});
  EmitRecord(scratch_);
  ++statistics_.metadata_count;
}

void McapWriter::CloseChunk() {
  RequireOpen();
  if (chunk_messages_ == 0) {
    return;
  }
  detail::Compress(options_.compression, options_.zstd_level, chunk_records_, compressed_);

  ChunkIndex index;
  index.message_start_time = chunk_start_time_;
  index.message_end_time = chunk_end_time_;
  index.chunk_start_offset = offset_;
  index.compression = std::string(CompressionName(options_.compression));
  index.compressed_size = compressed_.size();
  index.uncompressed_size = chunk_records_.size();

  // Chunk record: fixed fields into scratch_, then the compressed records without another copy.
  scratch_.clear();
  detail::PutU8(scratch_, static_cast<std::uint8_t>(Opcode::kChunk));
  const std::uint64_t content_length =
      8 + 8 + 8 + 4 + 4 + index.compression.size() + 8 + compressed_.size();
  PutU64(scratch_, content_length);
  PutU64(scratch_, chunk_start_time_);
  PutU64(scratch_, chunk_end_time_);
  PutU64(scratch_, chunk_records_.size());
  PutU32(scratch_, Crc32(chunk_records_));
  PutString(scratch_, index.compression);
  PutU64(scratch_, compressed_.size());
  Emit(scratch_);
  Emit(compressed_);
  index.chunk_length = kRecordPrefixBytes + content_length;

  // One Message Index record per channel present in the chunk, in channel id order.
  const std::uint64_t message_index_start = offset_;
  for (const auto& [channel_id, entries] : chunk_message_index_) {
    scratch_.clear();
    const auto at = BeginRecord(scratch_, Opcode::kMessageIndex);
    PutU16(scratch_, channel_id);
    PutU32(scratch_, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [log_time, offset] : entries) {
      PutU64(scratch_, log_time);
      PutU64(scratch_, offset);
    }
    EndRecord(scratch_, at);
    index.message_index_offsets[channel_id] = offset_;
    EmitRecord(scratch_);
  }
  index.message_index_length = offset_ - message_index_start;
  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;

  chunk_records_.clear();
  chunk_message_index_.clear();
  const std::uint64_t messages = chunk_messages_;
  chunk_messages_ = 0;
  sink_.Flush();
  durable_messages_ += messages;
}

void McapWriter::Close() {
  if (closed_) {
    return;
  }
  CloseChunk();
  closed_ = true;

  scratch_.clear();
  const auto data_end_at = BeginRecord(scratch_, Opcode::kDataEnd);
  PutU32(scratch_, data_crc_);  // CRC of every byte before this record
  EndRecord(scratch_, data_end_at);
  EmitRecord(scratch_);
  in_data_section_ = false;

  // Summary: records grouped by opcode, each group located by a Summary Offset record.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  struct Group {
    Opcode opcode;
    std::uint64_t start;
    std::uint64_t length;
  };
  std::vector<Group> groups;
  auto emit_summary = [&](Opcode opcode) {
    if (groups.empty() || groups.back().opcode != opcode) {
      groups.push_back(Group{opcode, offset_, 0});
    }
    groups.back().length += scratch_.size();
    summary_crc = Crc32Extend(summary_crc, scratch_);
    EmitRecord(scratch_);
  };
  for (const Schema& s : schemas_) {
    scratch_.clear();
    SerializeSchema(scratch_, s);
    emit_summary(Opcode::kSchema);
  }
  for (const Channel& c : channels_) {
    scratch_.clear();
    SerializeChannel(scratch_, c);
    emit_summary(Opcode::kChannel);
  }
  scratch_.clear();
  SerializeStatistics(scratch_, statistics_);
  emit_summary(Opcode::kStatistics);
  for (const ChunkIndex& c : chunk_indexes_) {
    scratch_.clear();
    SerializeChunkIndex(scratch_, c);
    emit_summary(Opcode::kChunkIndex);
  }
  for (const MetadataIndex& m : metadata_indexes_) {
    scratch_.clear();
    SerializeMetadataIndex(scratch_, m);
    emit_summary(Opcode::kMetadataIndex);
  }

  const std::uint64_t summary_offset_start = offset_;
  for (const Group& g : groups) {
    scratch_.clear();
    const auto at = BeginRecord(scratch_, Opcode::kSummaryOffset);
    detail::PutU8(scratch_, static_cast<std::uint8_t>(g.opcode));
    PutU64(scratch_, g.start);
    PutU64(scratch_, g.length);
    EndRecord(scratch_, at);
    summary_crc = Crc32Extend(summary_crc, scratch_);
    EmitRecord(scratch_);
  }

  // Footer: its CRC covers the summary start through the footer's summary_offset_start field.
  scratch_.clear();
  const auto footer_length_at = BeginRecord(scratch_, Opcode::kFooter);
  PutU64(scratch_, summary_start);
  PutU64(scratch_, summary_offset_start);
  detail::PatchU64(scratch_, footer_length_at, 8 + 8 + 4);
  summary_crc = Crc32Extend(summary_crc, scratch_);
  PutU32(scratch_, summary_crc);
  EmitRecord(scratch_);
  Emit(kMagic);
  sink_.Flush();
  durable_messages_ = statistics_.message_count;
}

}  // namespace wmr::mcap
