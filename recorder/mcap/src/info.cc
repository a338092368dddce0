#include "wmr/mcap/info.h"

#include <algorithm>

#include "salvage.h"

namespace wmr::mcap {

FileInfo Inspect(std::span<const std::byte> file) {
  const detail::Salvage salvage = detail::SalvageFile(file);
  FileInfo info;
  info.file_bytes = file.size();
  info.header = salvage.header;
  info.schemas = salvage.schemas.size();
  std::map<std::uint16_t, TopicInfo> topics;
  for (const auto& [id, channel] : salvage.channels) {
    TopicInfo& t = topics[id];
    t.channel_id = id;
    t.topic = channel.topic;
    t.message_encoding = channel.message_encoding;
    if (const auto it = salvage.schemas.find(channel.schema_id); it != salvage.schemas.end()) {
      t.schema_name = it->second.name;
      t.schema_encoding = it->second.encoding;
    }
  }
  for (const auto& item : salvage.items) {
    if (const auto* metadata = std::get_if<Metadata>(&item)) {
      ++info.metadata;
      info.metadata_names.push_back(metadata->name);
      continue;
    }
    const auto& chunk = std::get<detail::SalvagedChunk>(item);
    if (chunk.loose) {
      info.messages_outside_chunks += chunk.messages.size();
    } else {
      ++info.chunks;
      info.partial_chunks += chunk.whole ? 0 : 1;
      ChunkTypeInfo& c = info.compression[chunk.header.compression];
      ++c.chunks;
      c.compressed_bytes += chunk.header.records_size;
      c.uncompressed_bytes += chunk.header.uncompressed_size;
    }
    for (const Message& m : chunk.messages) {
      auto it = topics.find(m.channel_id);
      if (it == topics.end()) {
        // A message whose channel record was lost: listed under its id.
        it = topics.emplace(m.channel_id, TopicInfo{}).first;
        it->second.channel_id = m.channel_id;
        it->second.topic = "(channel " + std::to_string(m.channel_id) + ", no Channel record)";
      }
      TopicInfo& t = it->second;
      t.first_log_time = t.messages == 0 ? m.log_time : std::min(t.first_log_time, m.log_time);
      t.last_log_time = std::max(t.last_log_time, m.log_time);
      ++t.messages;
      info.start_time = info.messages == 0 ? m.log_time : std::min(info.start_time, m.log_time);
      info.end_time = std::max(info.end_time, m.log_time);
      ++info.messages;
    }
  }
  for (auto& [id, t] : topics) {
    if (t.messages >= 2 && t.last_log_time > t.first_log_time) {
      t.rate_hz = static_cast<double>(t.messages - 1) * 1e9 /
                  static_cast<double>(t.last_log_time - t.first_log_time);
    }
    info.topics.push_back(t);
  }
  for (const RecoveryLoss& loss : salvage.losses) {
    info.problems.push_back(loss.record + " at byte " + std::to_string(loss.offset) + ": " +
                            loss.what);
  }
  for (const RecoveryLoss& note : salvage.notes) {
    info.problems.push_back(note.record + " at byte " + std::to_string(note.offset) + ": " +
                            note.what);
  }
  info.complete = salvage.footer_found && salvage.data_end_found && salvage.losses.empty();
  return info;
}

}  // namespace wmr::mcap
