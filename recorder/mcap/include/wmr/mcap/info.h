#pragma once

// What a recording holds, for `wmr-mcap info`: topics, counts, times, chunks. Pure, computed from
// every record that can be read (a cut or damaged file is described as far as it goes).

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "wmr/mcap/records.h"

namespace wmr::mcap {

struct TopicInfo {
  std::uint16_t channel_id{};
  std::string topic;
  std::string schema_name;       // "" when the channel has no schema
  std::string schema_encoding;   // e.g. "omgidl"
  std::string message_encoding;  // e.g. "cdr"
  std::uint64_t messages = 0;
  Timestamp first_log_time = 0;  // 0 when there are no messages
  Timestamp last_log_time = 0;
  // (messages - 1) / (last - first) in Hz; 0 with fewer than 2 messages or no time span.
  double rate_hz = 0.0;
};

struct ChunkTypeInfo {
  std::uint64_t chunks = 0;
  std::uint64_t compressed_bytes = 0;    // of their records fields
  std::uint64_t uncompressed_bytes = 0;  // declared
};

struct FileInfo {
  std::uint64_t file_bytes = 0;
  Header header;
  // Data End, summary and footer present and every record readable (what `recover` would keep
  // is then all there is).
  bool complete = false;
  std::vector<std::string> problems;  // why not complete: one line per record, with its offset
  std::vector<TopicInfo> topics;      // by channel id
  std::uint64_t messages = 0;
  Timestamp start_time = 0;  // earliest log time, 0 when there are no messages
  Timestamp end_time = 0;
  std::uint64_t chunks = 0;                          // chunks with at least one readable message
  std::uint64_t partial_chunks = 0;                  // of which cut (only a prefix readable)
  std::map<std::string, ChunkTypeInfo> compression;  // by compression name ("" = none)
  std::uint64_t schemas = 0;
  std::uint64_t metadata = 0;
  std::vector<std::string> metadata_names;
  std::uint64_t messages_outside_chunks = 0;
};

// Throws McapError when `file` does not start with the MCAP magic.
FileInfo Inspect(std::span<const std::byte> file);

}  // namespace wmr::mcap
