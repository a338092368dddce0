#include "cut_cases.h"

#include <algorithm>
#include <set>

#include "wmr/mcap/crc32.h"
#include "wmr/mcap/reader.h"

namespace wmr::mcap::testing {

std::size_t SurvivorsOfCutChunk(Compression compression, const std::vector<Message>& chunk_messages,
                                std::uint64_t records_start, std::uint64_t records_end,
                                std::size_t cut) {
  switch (compression) {
    case Compression::kNone: {
      // Message record: opcode, length (8), channel (2), sequence (4), two times (16), payload.
      std::uint64_t end = records_start;
      std::size_t n = 0;
      for (const Message& m : chunk_messages) {
        end += 1 + 8 + 2 + 4 + 8 + 8 + m.data.size();
        if (end > cut) break;
        ++n;
      }
      return n;
    }
    case Compression::kLz4:
      return cut + 4 >= records_end ? chunk_messages.size() : 0;
    case Compression::kZstd:
      return cut >= records_end ? chunk_messages.size() : 0;
  }
  return 0;
}

std::uint32_t PayloadCrc(const std::vector<Message>& messages) {
  std::uint32_t crc = 0;
  for (const Message& m : messages) crc = Crc32Extend(crc, m.data);
  return crc;
}

CutSet MakeCutCases(Compression compression) {
  SampleSpec spec;
  spec.options.compression = compression;
  spec.options.chunk_size_bytes = 450;
  spec.messages = 45;
  CutSet set{WriteSample(spec), {}};
  const SampleRecording& s = set.sample;
  const Recording full = McapReader().ReadAll(s.bytes);
  const auto& indexes = full.chunk_indexes;
  std::vector<std::uint64_t> ends;
  for (const ChunkIndex& ci : indexes) ends.push_back(ci.chunk_start_offset + ci.chunk_length);

  // The cuts: every byte from the last chunk's start to the end of its Message Index records,
  // inside the Header record, and in the summary.
  const ChunkIndex& last = indexes.back();
  std::set<std::size_t> cuts;
  const std::size_t last_end =
      last.chunk_start_offset + last.chunk_length + last.message_index_length;
  for (std::size_t c = last.chunk_start_offset; c <= last_end; ++c) cuts.insert(c);
  for (std::size_t c : {8, 9, 12, 17, 20, 30}) cuts.insert(c);
  // Bytes 8.. hold the Header record; the first Schema follows it.
  const std::size_t summary_start = last_end + 13;  // after Data End (9 + 4 bytes)
  for (std::size_t c : {last_end + 5, summary_start, summary_start + 1, summary_start + 40,
                        s.bytes.size() - 30, s.bytes.size() - 8, s.bytes.size() - 1}) {
    cuts.insert(c);
  }
  const std::string prefix =
      compression == Compression::kNone ? "none" : std::string(CompressionName(compression));
  for (const std::size_t cut : cuts) {
    CutCase c;
    c.name = prefix + "-cut-" + std::to_string(cut);
    c.cut = cut;
    // Whole chunks before the cut, then what the format lets out of the chunk it cuts.
    std::size_t whole = 0;
    while (whole < ends.size() && ends[whole] <= cut) ++whole;
    const std::uint64_t before = whole == 0 ? 0 : s.durable_after_chunk[whole - 1];
    c.survivors.assign(s.messages.begin(),
                       s.messages.begin() + static_cast<std::ptrdiff_t>(before));
    if (whole < ends.size() && cut > indexes[whole].chunk_start_offset) {
      const ChunkIndex& ci = indexes[whole];
      const std::uint64_t first = before;
      const std::uint64_t count = s.durable_after_chunk[whole] - first;
      const std::vector<Message> chunk(
          s.messages.begin() + static_cast<std::ptrdiff_t>(first),
          s.messages.begin() + static_cast<std::ptrdiff_t>(first + count));
      const std::uint64_t records_end = ci.chunk_start_offset + ci.chunk_length;
      const std::uint64_t records_start = records_end - ci.compressed_size;
      const std::size_t n =
          SurvivorsOfCutChunk(compression, chunk, records_start, records_end, cut);
      c.survivors.insert(c.survivors.end(), chunk.begin(),
                         chunk.begin() + static_cast<std::ptrdiff_t>(n));
    }
    for (std::size_t i = 0; i < s.metadata_names.size(); ++i) {
      if (s.metadata_end_offsets[i] <= cut) c.metadata_names.push_back(s.metadata_names[i]);
    }
    set.cases.push_back(std::move(c));
  }
  return set;
}

}  // namespace wmr::mcap::testing
