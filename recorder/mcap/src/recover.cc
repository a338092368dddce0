#include "wmr/mcap/recover.h"

#include <algorithm>
#include <limits>

#include "salvage.h"
#include "wmr/mcap/writer.h"

namespace wmr::mcap {
namespace {

// Counts what goes through a sink (the output's size) and passes it on.
class CountingSink final : public ByteSink {
 public:
  explicit CountingSink(ByteSink& inner) : inner_(inner) {}
  void Write(std::span<const std::byte> bytes) override {
    inner_.Write(bytes);
    bytes_ += bytes.size();
  }
  void Flush() override { inner_.Flush(); }
  std::uint64_t bytes() const noexcept { return bytes_; }

 private:
  ByteSink& inner_;
  std::uint64_t bytes_ = 0;
};

std::optional<Compression> CompressionFromName(const std::string& name) {
  if (name.empty()) return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return std::nullopt;
}

}  // namespace

RecoveryReport Recover(std::span<const std::byte> input, ByteSink& out,
                       const RecoverOptions& options) {
  detail::Salvage salvage = detail::SalvageFile(input);
  RecoveryReport report;
  report.input_bytes = input.size();
  report.chunks_whole = salvage.chunks_whole;
  report.chunks_partial = salvage.chunks_partial;
  report.chunks_lost = salvage.chunks_lost;

  WriterOptions writer_options;
  if (salvage.header_found) {
    writer_options.profile = salvage.header.profile;
    writer_options.library = salvage.header.library;
  }
  if (options.compression) {
    writer_options.compression = *options.compression;
  } else {
    writer_options.compression = Compression::kZstd;
    for (const auto& item : salvage.items) {
      const auto* chunk = std::get_if<detail::SalvagedChunk>(&item);
      if (chunk != nullptr && !chunk->loose) {
        if (const auto c = CompressionFromName(chunk->header.compression)) {
          writer_options.compression = *c;
        }
        break;
      }
    }
  }
  writer_options.zstd_level = options.zstd_level;
  // Chunks are closed where the input's were: no size or time rule of our own.
  writer_options.chunk_log_time_threshold = std::chrono::milliseconds(0);
  std::size_t largest = 0;
  for (const auto& item : salvage.items) {
    if (const auto* chunk = std::get_if<detail::SalvagedChunk>(&item)) {
      std::size_t bytes = 0;
      for (const Message& m : chunk->messages) bytes += kRecordPrefixBytes + 22 + m.data.size();
      largest = std::max(largest, bytes);
    }
  }
  writer_options.chunk_size_bytes = largest + 1;

  CountingSink sink(out);
  McapWriter writer(sink, writer_options);

  // Ids in input order; renumbered (1..n, as the writer assigns them) only if they were not.
  std::map<std::uint16_t, std::uint16_t> schema_ids;
  for (const auto& [id, schema] : salvage.schemas) {
    schema_ids[id] = writer.AddSchema(schema.name, schema.encoding, schema.data);
    report.ids_renumbered |= schema_ids[id] != id;
  }
  std::map<std::uint16_t, std::uint16_t> channel_ids;
  std::map<std::uint16_t, std::string> topics;
  for (const auto& [id, channel] : salvage.channels) {
    std::uint16_t schema_id = 0;
    if (channel.schema_id != 0) {
      const auto it = schema_ids.find(channel.schema_id);
      if (it == schema_ids.end()) {
        salvage.losses.push_back(
            RecoveryLoss{0, "Schema",
                         "channel " + std::to_string(id) + " (" + channel.topic +
                             ") refers to schema " + std::to_string(channel.schema_id) +
                             ", which is not in the file: written without a schema"});
      } else {
        schema_id = it->second;
      }
    }
    channel_ids[id] =
        writer.AddChannel(channel.topic, channel.message_encoding, schema_id, channel.metadata);
    report.ids_renumbered |= channel_ids[id] != id;
    topics[id] = channel.topic;
  }
  report.schemas = salvage.schemas.size();
  report.channels = salvage.channels.size();

  std::map<std::uint16_t, std::uint64_t> unknown_channel_messages;
  for (const auto& item : salvage.items) {
    if (const auto* metadata = std::get_if<Metadata>(&item)) {
      writer.WriteMetadata(metadata->name, metadata->metadata);
      ++report.metadata;
      continue;
    }
    const auto& chunk = std::get<detail::SalvagedChunk>(item);
    for (const Message& m : chunk.messages) {
      const auto it = channel_ids.find(m.channel_id);
      if (it == channel_ids.end()) {
        ++unknown_channel_messages[m.channel_id];
        continue;
      }
      writer.Write(MessageView{it->second, m.sequence, m.log_time, m.publish_time, m.data});
      ++report.messages_kept;
      ++report.messages_per_topic[topics[m.channel_id]];
    }
    writer.CloseChunk();
  }
  for (const auto& [channel, count] : unknown_channel_messages) {
    salvage.losses.push_back(
        RecoveryLoss{0, "Message",
                     std::to_string(count) + " messages on channel " + std::to_string(channel) +
                         ", which has no Channel record in the file: dropped"});
  }
  writer.Close();
  report.output_bytes = sink.bytes();
  report.input_complete = salvage.footer_found && salvage.data_end_found &&
                          salvage.losses.empty() && salvage.notes.empty();
  report.losses = std::move(salvage.losses);
  report.notes = std::move(salvage.notes);
  return report;
}

}  // namespace wmr::mcap
