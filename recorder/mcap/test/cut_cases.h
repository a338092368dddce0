#pragma once

// The files `wmr-mcap recover` is tested on: a sample recording cut at every byte of its last
// chunk (and its Message Index records), and at a few offsets in the header and the summary, each
// with the messages that must survive, computed from the sample as written and the MCAP layout,
// not from the recovery's own output. Shared by recover_test.cc (in-process) and
// wmr-mcap-cutcheck (the same files for @mcap/core, tests/mcap-js/verify_many.mjs).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sample_recording.h"
#include "wmr/mcap/records.h"

namespace wmr::mcap::testing {

struct CutCase {
  std::string name;  // "zstd-cut-1234"
  std::size_t cut = 0;
  std::vector<Message> survivors;  // in file order, with the sample's channel ids
  std::vector<std::string> metadata_names;
};

struct CutSet {
  SampleRecording sample;
  std::vector<CutCase> cases;
};

// The sample of robustness_test.cc (45 messages, 450-byte chunks) with `compression`.
CutSet MakeCutCases(Compression compression);

// Which messages of a chunk cut `cut` bytes into the file survive, by the format alone:
// uncompressed, each whole Message record before the cut; lz4 (one block: these chunks are far
// smaller than its 64 KiB blocks), all of them once the cut is past the block, i.e. at most in
// the frame's 4-byte end mark; zstd (one block, no checksum), only the whole chunk.
// `chunk_messages` are the chunk's messages in order; `records_start` the file offset of its
// records field; `records_end` the offset just past it.
std::size_t SurvivorsOfCutChunk(Compression compression, const std::vector<Message>& chunk_messages,
                                std::uint64_t records_start, std::uint64_t records_end,
                                std::size_t cut);

// CRC-32 of the payloads of `messages`, concatenated in order (what verify_many.mjs computes).
std::uint32_t PayloadCrc(const std::vector<Message>& messages);

}  // namespace wmr::mcap::testing
