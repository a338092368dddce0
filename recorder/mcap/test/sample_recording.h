#pragma once

// A small deterministic recording shared by the unit tests and wmr-mcap-selftest: two schemas,
// three channels, metadata, and messages at 100 Hz and 10 Hz with seeded pseudo-random payloads.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "wmr/mcap/byte_sink.h"
#include "wmr/mcap/records.h"
#include "wmr/mcap/writer.h"

namespace wmr::mcap::testing {

struct SampleSpec {
  WriterOptions options;
  std::uint32_t messages = 120;                         // total, spread over the three channels
  Timestamp start_time = 1'700'000'000'000'000'000ULL;  // ns
};

struct SampleRecording {
  std::vector<std::byte> bytes;     // the closed file
  std::vector<Message> messages;    // as written, in write order
  std::vector<std::string> topics;  // topics[channel_id - 1]
  std::vector<std::string> metadata_names;
  std::vector<std::uint64_t> metadata_end_offsets;  // file offset just past each Metadata record
  std::size_t schemas = 0;
  std::size_t channels = 0;
  std::vector<std::size_t> flush_offsets;  // sink flush points
  // durable_after_chunk[k]: messages in chunks 0..k, i.e. the first that many messages written.
  std::vector<std::uint64_t> durable_after_chunk;
  std::size_t chunks = 0;
};

SampleRecording WriteSample(const SampleSpec& spec);

// What a reader must recover from the first `cut` bytes of `sample.bytes`, given the end offset
// (start + length) of every chunk in the file.
struct Expected {
  std::size_t complete_chunks = 0;
  std::uint64_t messages = 0;
  std::map<std::string, std::uint64_t> messages_per_topic;
  std::vector<std::string> metadata_names;
  Timestamp first_log_time = 0;
  Timestamp last_log_time = 0;
};
Expected ExpectedAfterCut(const SampleRecording& sample,
                          const std::vector<std::uint64_t>& chunk_end_offsets, std::size_t cut);

}  // namespace wmr::mcap::testing
