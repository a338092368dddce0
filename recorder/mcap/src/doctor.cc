#include "wmr/mcap/doctor.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "compression.h"
#include "salvage.h"
#include "serialization.h"
#include "wmr/mcap/crc32.h"
#include "wmr/mcap/reader.h"
#include "wmr/mcap/records.h"

namespace wmr::mcap {

std::size_t DoctorReport::errors() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(findings.begin(), findings.end(),
                    [](const auto& f) { return f.severity == Severity::kError; }));
}

std::size_t DoctorReport::warnings() const noexcept { return findings.size() - errors(); }

namespace {

using detail::Cursor;
using detail::Hex32;
using detail::LoadLe64;
using detail::RecordName;

constexpr std::size_t kFooterRecordBytes = kRecordPrefixBytes + 8 + 8 + 4;

std::string Str(std::uint64_t v) { return std::to_string(v); }

// What the data section showed of one chunk.
struct ChunkSeen {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;  // of the record, prefix included
  detail::ChunkHeader header;
  bool decoded = false;  // decompressed to its declared size and its records parsed
  std::uint64_t messages = 0;
  std::map<std::uint16_t, std::uint64_t> per_channel;
  // uncompressed offset -> (channel, log_time) of each Message record
  std::map<std::uint64_t, std::pair<std::uint16_t, Timestamp>> by_offset;
  std::map<std::uint16_t, std::uint64_t> message_indexes;  // channel -> record offset
  std::uint64_t message_index_bytes = 0;
  bool indexed = false;  // a Chunk Index names it
};

struct MetadataSeen {
  std::uint64_t length = 0;
  std::string name;
};

struct SummaryRecord {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;  // prefix included
  std::uint8_t opcode = 0;
};

class Doctor {
 public:
  Doctor(std::span<const std::byte> file, const DoctorOptions& options)
      : file_(file), options_(options) {}

  DoctorReport Run() {
    report_.file_bytes = file_.size();
    if (file_.size() < kMagic.size() ||
        std::memcmp(file_.data(), kMagic.data(), kMagic.size()) != 0) {
      Error(0, "file",
            file_.size() < kMagic.size()
                ? "not an MCAP file: " + Str(file_.size()) + " bytes, shorter than the magic"
                : "not an MCAP file: the first 8 bytes are not the MCAP magic");
      return report_;
    }
    FindFooter();
    WalkDataSection();
    if (footer_ && data_end_end_) CheckSummary();
    if (footer_ && !data_end_end_) {
      Warning(*footer_, "Footer", "summary not checked: the data section could not be walked");
    }
    return report_;
  }

 private:
  void Add(Severity severity, std::uint64_t offset, std::string record, std::string problem) {
    if (report_.findings.size() >= options_.max_findings) {
      ++report_.findings_dropped;
      return;
    }
    report_.findings.push_back(Finding{severity, offset, std::move(record), std::move(problem)});
  }
  void Error(std::uint64_t offset, std::string record, std::string problem) {
    Add(Severity::kError, offset, std::move(record), std::move(problem));
  }
  void Warning(std::uint64_t offset, std::string record, std::string problem) {
    Add(Severity::kWarning, offset, std::move(record), std::move(problem));
  }

  void FindFooter() {
    const std::size_t n = file_.size();
    const std::size_t at =
        n >= kMagic.size() + kFooterRecordBytes ? n - kMagic.size() - kFooterRecordBytes : 0;
    const bool magic_at_end =
        n >= 2 * kMagic.size() + kFooterRecordBytes &&
        std::memcmp(file_.data() + n - kMagic.size(), kMagic.data(), kMagic.size()) == 0;
    if (!magic_at_end) {
      Error(n, "Footer",
            "no closing magic at the end: the file is incomplete (its writer did not close it; "
            "wmr-mcap recover rebuilds it)");
      return;
    }
    if (file_[at] != std::byte{static_cast<std::uint8_t>(Opcode::kFooter)} ||
        LoadLe64(file_, at + 1) != kFooterRecordBytes - kRecordPrefixBytes) {
      Error(at, "Footer",
            "expected a Footer record (opcode 0x02, length 20) before the closing magic, found "
            "opcode " +
                Str(static_cast<std::uint8_t>(file_[at])) + " length " +
                Str(LoadLe64(file_, at + 1)));
      return;
    }
    footer_ = at;
    report_.complete = true;
  }

  void WalkDataSection() {
    const std::size_t limit = footer_ ? *footer_ : file_.size();
    std::size_t pos = kMagic.size();
    bool first = true;
    while (pos < limit) {
      const std::size_t left = limit - pos;
      if (left < kRecordPrefixBytes) {
        Error(pos, "record",
              "only " + Str(left) + " bytes left, less than a record's 9-byte prefix");
        return;
      }
      const auto opcode = static_cast<std::uint8_t>(file_[pos]);
      const std::uint64_t length = LoadLe64(file_, pos + 1);
      if (opcode == 0) {
        Error(pos, "record",
              "opcode 0 (invalid) where a record should start: a torn write or "
              "a wrong length in the record before it; the rest is not checked");
        return;
      }
      if (length > left - kRecordPrefixBytes) {
        Error(pos, RecordName(opcode),
              "declares " + Str(length) + " bytes of content, only " +
                  Str(left - kRecordPrefixBytes) + " follow" +
                  (footer_ ? " before the footer" : " (the file is cut inside it)") +
                  "; the rest is not checked");
        return;
      }
      const auto content =
          file_.subspan(pos + kRecordPrefixBytes, static_cast<std::size_t>(length));
      const auto op = static_cast<Opcode>(opcode);
      ++report_.records;
      if (first && op != Opcode::kHeader) {
        Error(pos, RecordName(opcode), "the first record must be a Header");
      }
      if (op != Opcode::kMessageIndex) FinishMessageIndexes();
      try {
        switch (op) {
          case Opcode::kHeader:
            if (!first) Error(pos, "Header", "a second Header record");
            Cursor(content, pos + kRecordPrefixBytes, "Header record").String();
            break;
          case Opcode::kSchema:
            OnSchema(pos, content);
            break;
          case Opcode::kChannel:
            OnChannel(pos, content);
            break;
          case Opcode::kMessage:
            OnMessage(pos, content, nullptr, 0);
            ++report_.messages;
            break;
          case Opcode::kChunk:
            OnChunk(pos, content);
            break;
          case Opcode::kMessageIndex:
            OnMessageIndex(pos, content);
            break;
          case Opcode::kMetadata: {
            Cursor c(content, pos + kRecordPrefixBytes, "Metadata record");
            MetadataSeen m;
            m.name = c.String();
            c.StringMap();
            m.length = kRecordPrefixBytes + length;
            metadata_[pos] = m;
            break;
          }
          case Opcode::kAttachment:
            ++attachments_;
            break;
          case Opcode::kDataEnd: {
            Cursor c(content, pos + kRecordPrefixBytes, "Data End record");
            const std::uint32_t stored = c.U32();
            if (stored != 0) {
              const std::uint32_t computed = Crc32(file_.first(pos));
              if (computed != stored) {
                Error(pos, "Data End",
                      "data section CRC mismatch: stored " + Hex32(stored) + ", bytes 0.." +
                          Str(pos) + " give " + Hex32(computed));
              }
            }
            data_end_end_ = pos + kRecordPrefixBytes + length;
            return;
          }
          case Opcode::kFooter:
            Error(pos, "Footer", "a Footer before Data End");
            return;
          case Opcode::kChunkIndex:
          case Opcode::kStatistics:
          case Opcode::kSummaryOffset:
          case Opcode::kMetadataIndex:
          case Opcode::kAttachmentIndex:
            Warning(pos, RecordName(opcode), "a summary record in the data section");
            break;
          default:
            break;  // unknown opcodes are allowed and skipped
        }
      } catch (const McapError& e) {
        Error(pos, RecordName(opcode), e.what());
      }
      first = false;
      pos += kRecordPrefixBytes + static_cast<std::size_t>(length);
    }
    FinishMessageIndexes();
    Error(pos, "Data End",
          footer_ ? "no Data End record before the footer"
                  : "the file ends at byte " + Str(pos) + " without Data End");
  }

  void OnSchema(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Schema record");
    Schema s;
    s.id = c.U16();
    s.name = c.String();
    s.encoding = c.String();
    const auto d = c.Bytes32();
    s.data.assign(d.begin(), d.end());
    if (s.id == 0) {
      Warning(pos, "Schema", "id 0 is reserved (\"no schema\"): readers ignore this record");
      return;
    }
    const auto [it, inserted] = schemas_.try_emplace(s.id, s);
    if (!inserted && !(it->second == s)) {
      Error(pos, "Schema", "differs from an earlier Schema with id " + Str(s.id));
    }
  }

  void OnChannel(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Channel record");
    Channel ch;
    ch.id = c.U16();
    ch.schema_id = c.U16();
    ch.topic = c.String();
    ch.message_encoding = c.String();
    ch.metadata = c.StringMap();
    if (ch.schema_id != 0 && !schemas_.contains(ch.schema_id)) {
      Error(pos, "Channel",
            "channel " + Str(ch.id) + " refers to schema " + Str(ch.schema_id) +
                ", which has no Schema record before it");
    }
    const auto [it, inserted] = channels_.try_emplace(ch.id, ch);
    if (!inserted && !(it->second == ch)) {
      Error(pos, "Channel", "differs from an earlier Channel with id " + Str(ch.id));
    }
  }

  // A Message record, in a chunk (`chunk` set, `at` its uncompressed offset) or outside.
  std::optional<MessageView> OnMessage(std::size_t pos, std::span<const std::byte> content,
                                       ChunkSeen* chunk, std::uint64_t at) {
    const auto m = detail::ParseMessage(content);
    const std::string where = chunk ? " at uncompressed offset " + Str(at) : std::string();
    if (!m) {
      Error(pos, chunk ? "Chunk" : "Message",
            "Message record" + where + " has " + Str(content.size()) +
                " bytes, fewer than its 22 bytes of fixed fields");
      return std::nullopt;
    }
    if (!channels_.contains(m->channel_id)) {
      Error(pos, chunk ? "Chunk" : "Message",
            "message" + where + " on channel " + Str(m->channel_id) +
                ", which has no Channel record before it");
    }
    ++per_channel_[m->channel_id];
    ++total_messages_;
    first_time_ = total_messages_ == 1 ? m->log_time : std::min(first_time_, m->log_time);
    last_time_ = std::max(last_time_, m->log_time);
    return m;
  }

  void OnChunk(std::size_t pos, std::span<const std::byte> content) {
    ++report_.chunks;
    ChunkSeen seen;
    seen.offset = pos;
    seen.length = kRecordPrefixBytes + content.size();
    const auto h = detail::ParseChunkHeader(content);
    if (!h) {
      Error(pos, "Chunk", "malformed: its fixed fields do not fit in the record");
      counts_reliable_ = false;
      chunks_.push_back(std::move(seen));
      last_chunk_ = chunks_.size() - 1;
      return;
    }
    seen.header = *h;
    if (h->records_at + h->records_size != content.size()) {
      Error(pos, "Chunk",
            "records field declares " + Str(h->records_size) + " bytes, the record holds " +
                Str(content.size() - std::min<std::size_t>(content.size(), h->records_at)));
    }
    if (!chunks_.empty() && chunks_.back().header.message_start_time > h->message_start_time) {
      const ChunkSeen& prev = chunks_.back();
      Warning(pos, "Chunk",
              "out of time order: message_start_time " + Str(h->message_start_time) +
                  " is before that of the previous chunk at byte " + Str(prev.offset) + " (" +
                  Str(prev.header.message_start_time) + ")");
    }
    const std::uint64_t present =
        std::min<std::uint64_t>(h->records_size, content.size() - h->records_at);
    const auto records = content.subspan(h->records_at, static_cast<std::size_t>(present));
    std::vector<std::byte> data;
    try {
      if (h->uncompressed_size > kDefaultMaxChunkUncompressedBytes) {
        throw McapError("declares " + Str(h->uncompressed_size) + " uncompressed bytes, over the " +
                        Str(kDefaultMaxChunkUncompressedBytes) + "-byte limit");
      }
      detail::Decompress(h->compression, records, static_cast<std::size_t>(h->uncompressed_size),
                         pos, data);
    } catch (const McapError& e) {
      Error(pos, "Chunk", std::string("does not decompress: ") + e.what());
      counts_reliable_ = false;
      chunks_.push_back(std::move(seen));
      last_chunk_ = chunks_.size() - 1;
      return;
    }
    if (h->uncompressed_crc != 0) {
      const std::uint32_t computed = Crc32(data);
      if (computed != h->uncompressed_crc) {
        Error(pos, "Chunk",
              "CRC mismatch: stored uncompressed_crc " + Hex32(h->uncompressed_crc) + ", its " +
                  Str(data.size()) + " uncompressed bytes give " + Hex32(computed));
      }
    }
    seen.decoded = true;
    std::uint64_t outside = 0;
    std::optional<std::pair<Timestamp, std::uint64_t>> first_outside;
    Timestamp min_time = 0;
    Timestamp max_time = 0;
    std::size_t at = 0;
    while (at < data.size()) {
      const std::size_t left = data.size() - at;
      if (left < kRecordPrefixBytes || data[at] == std::byte{0} ||
          LoadLe64(data, at + 1) > left - kRecordPrefixBytes) {
        Error(pos, "Chunk",
              "record at uncompressed offset " + Str(at) + " overruns the chunk's " +
                  Str(data.size()) + " bytes or has opcode 0");
        seen.decoded = false;
        counts_reliable_ = false;
        break;
      }
      const auto length = static_cast<std::size_t>(LoadLe64(data, at + 1));
      const auto inner = std::span<const std::byte>(data).subspan(at + kRecordPrefixBytes, length);
      const auto op = static_cast<Opcode>(data[at]);
      try {
        if (op == Opcode::kMessage) {
          if (const auto m = OnMessage(pos, inner, &seen, at)) {
            seen.by_offset[at] = {m->channel_id, m->log_time};
            ++seen.per_channel[m->channel_id];
            min_time = seen.messages == 0 ? m->log_time : std::min(min_time, m->log_time);
            max_time = std::max(max_time, m->log_time);
            ++seen.messages;
            ++report_.messages;
            if (m->log_time < h->message_start_time || m->log_time > h->message_end_time) {
              ++outside;
              if (!first_outside) first_outside = {m->log_time, at};
            }
          }
        } else if (op == Opcode::kSchema) {
          OnSchema(pos, inner);
        } else if (op == Opcode::kChannel) {
          OnChannel(pos, inner);
        } else {
          Warning(pos, "Chunk",
                  "a " + RecordName(static_cast<std::uint8_t>(op)) +
                      " record at uncompressed offset " + Str(at) +
                      " (chunks hold Schema, Channel and Message records)");
        }
      } catch (const McapError& e) {
        Error(pos, "Chunk", "record at uncompressed offset " + Str(at) + ": " + e.what());
      }
      at += kRecordPrefixBytes + length;
    }
    const std::string range =
        "[" + Str(h->message_start_time) + ", " + Str(h->message_end_time) + "]";
    if (outside > 0) {
      Error(pos, "Chunk",
            Str(outside) + " of its " + Str(seen.messages) +
                " messages have a log_time outside its message_start_time..message_end_time " +
                range + " (first: log_time " + Str(first_outside->first) +
                " at uncompressed offset " + Str(first_outside->second) + ")");
    } else if (seen.messages > 0 &&
               (min_time != h->message_start_time || max_time != h->message_end_time)) {
      Warning(pos, "Chunk",
              "time range " + range + " is wider than its messages' [" + Str(min_time) + ", " +
                  Str(max_time) + "]");
    }
    chunks_.push_back(std::move(seen));
    last_chunk_ = chunks_.size() - 1;
  }

  void OnMessageIndex(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Message Index record");
    const std::uint16_t channel = c.U16();
    const std::uint32_t bytes = c.U32();
    const auto entries = c.Bytes(bytes);
    if (!last_chunk_) {
      Error(pos, "Message Index", "not after a Chunk (and its other Message Index records)");
      return;
    }
    ChunkSeen& chunk = chunks_[*last_chunk_];
    chunk.message_index_bytes += kRecordPrefixBytes + content.size();
    message_index_channel_[pos] = channel;
    if (!chunk.message_indexes.try_emplace(channel, pos).second) {
      Error(pos, "Message Index",
            "a second Message Index for channel " + Str(channel) + " of the chunk at byte " +
                Str(chunk.offset));
      return;
    }
    if (bytes % 16 != 0) {
      Error(pos, "Message Index",
            "records field of " + Str(bytes) + " bytes, not a multiple of 16");
      return;
    }
    if (!chunk.decoded) return;  // the chunk's own finding says why
    const std::size_t n = bytes / 16;
    std::uint64_t bad = 0;
    std::string first_bad;
    for (std::size_t i = 0; i < n; ++i) {
      const Timestamp log_time = LoadLe64(entries, 16 * i);
      const std::uint64_t offset = LoadLe64(entries, 16 * i + 8);
      const auto it = chunk.by_offset.find(offset);
      std::string problem;
      if (it == chunk.by_offset.end()) {
        problem = "entry " + Str(i) + " points to uncompressed offset " + Str(offset) +
                  " of the chunk at byte " + Str(chunk.offset) + ", where no Message record starts";
      } else if (it->second.first != channel) {
        problem = "entry " + Str(i) + " (offset " + Str(offset) + ") is a message of channel " +
                  Str(it->second.first) + ", expected channel " + Str(channel);
      } else if (it->second.second != log_time) {
        problem = "entry " + Str(i) + " (offset " + Str(offset) + ") says log_time " +
                  Str(log_time) + ", the message there has " + Str(it->second.second);
      }
      if (!problem.empty()) {
        if (bad++ == 0) first_bad = problem;
      }
    }
    if (bad > 0) {
      Error(pos, "Message Index",
            first_bad + (bad > 1 ? " (and " + Str(bad - 1) + " more wrong entries)" : ""));
    }
    const std::uint64_t held = chunk.per_channel.contains(channel) ? chunk.per_channel[channel] : 0;
    if (n != held) {
      Error(pos, "Message Index",
            "lists " + Str(n) + " messages of channel " + Str(channel) + ", the chunk at byte " +
                Str(chunk.offset) + " holds " + Str(held));
    }
  }

  // After a chunk's Message Index records: every channel of the chunk has one, if any has.
  void FinishMessageIndexes() {
    if (!last_chunk_) return;
    const ChunkSeen& chunk = chunks_[*last_chunk_];
    last_chunk_.reset();
    if (chunk.message_indexes.empty()) {
      if (chunk.messages > 0) {
        Warning(chunk.offset, "Chunk", "no Message Index records follow it");
      }
      return;
    }
    for (const auto& [channel, count] : chunk.per_channel) {
      if (!chunk.message_indexes.contains(channel)) {
        Error(chunk.offset, "Chunk",
              "no Message Index record for channel " + Str(channel) + " (" + Str(count) +
                  " messages)");
      }
    }
  }

  void CheckSummary() {
    const std::size_t footer = *footer_;
    Cursor c(file_.subspan(footer + kRecordPrefixBytes, 20), footer + kRecordPrefixBytes,
             "Footer record");
    const std::uint64_t summary_start = c.U64();
    const std::uint64_t summary_offset_start = c.U64();
    const std::uint32_t summary_crc = c.U32();
    const std::size_t start = *data_end_end_;
    if (summary_start == 0 && start != footer) {
      Error(footer, "Footer",
            "summary_start is 0 (no summary), but " + Str(footer - start) +
                " bytes follow Data End (from byte " + Str(start) + ")");
    } else if (summary_start != 0 && summary_start != start) {
      Error(footer, "Footer",
            "summary_start is " + Str(summary_start) + ", expected " + Str(start) +
                " (the byte after Data End)");
    }
    if (summary_crc != 0) {
      const std::size_t end = footer + kRecordPrefixBytes + 8 + 8;
      const std::uint32_t computed = Crc32(file_.subspan(start, end - start));
      if (computed != summary_crc) {
        Error(footer, "Footer",
              "summary CRC mismatch: stored " + Hex32(summary_crc) + ", bytes " + Str(start) +
                  ".." + Str(end) + " give " + Hex32(computed));
      }
    }
    // The summary's records.
    std::vector<SummaryRecord> records;
    std::optional<Statistics> statistics;
    std::size_t pos = start;
    while (pos < footer) {
      const std::size_t left = footer - pos;
      if (left < kRecordPrefixBytes) {
        Error(pos, "record", "summary: " + Str(left) + " bytes before the footer make no record");
        break;
      }
      const auto opcode = static_cast<std::uint8_t>(file_[pos]);
      const std::uint64_t length = LoadLe64(file_, pos + 1);
      if (opcode == 0 || length > left - kRecordPrefixBytes) {
        Error(pos, RecordName(opcode),
              "summary: " +
                  (opcode == 0 ? std::string("opcode 0")
                               : "declares " + Str(length) + " bytes, only " +
                                     Str(left - kRecordPrefixBytes) + " follow before the footer") +
                  "; the rest of the summary is not checked");
        break;
      }
      const auto content =
          file_.subspan(pos + kRecordPrefixBytes, static_cast<std::size_t>(length));
      records.push_back(SummaryRecord{pos, kRecordPrefixBytes + length, opcode});
      try {
        switch (static_cast<Opcode>(opcode)) {
          case Opcode::kSchema:
            SummarySchema(pos, content);
            break;
          case Opcode::kChannel:
            SummaryChannel(pos, content);
            break;
          case Opcode::kStatistics:
            statistics = ParseStatistics(pos, content);
            statistics_at_ = pos;
            break;
          case Opcode::kChunkIndex:
            CheckChunkIndex(pos, content);
            break;
          case Opcode::kMetadataIndex:
            CheckMetadataIndex(pos, content);
            break;
          case Opcode::kSummaryOffset:
          case Opcode::kAttachmentIndex:
            break;  // checked below / not checked
          case Opcode::kHeader:
          case Opcode::kFooter:
          case Opcode::kMessage:
          case Opcode::kChunk:
          case Opcode::kMessageIndex:
          case Opcode::kMetadata:
          case Opcode::kAttachment:
          case Opcode::kDataEnd:
            Error(pos, RecordName(opcode), "not allowed in the summary section");
            break;
          default:
            break;
        }
      } catch (const McapError& e) {
        Error(pos, RecordName(opcode), e.what());
      }
      pos += kRecordPrefixBytes + static_cast<std::size_t>(length);
    }
    CheckSummaryOffsets(records, summary_offset_start);
    if (statistics) CheckStatistics(*statistics);
    bool any_index = false;
    for (const ChunkSeen& chunk : chunks_) any_index |= chunk.indexed;
    if (any_index) {
      for (const ChunkSeen& chunk : chunks_) {
        if (!chunk.indexed) {
          Error(chunk.offset, "Chunk", "no Chunk Index in the summary names it");
        }
      }
    } else if (!chunks_.empty()) {
      Warning(start, "Chunk Index",
              "the summary has no Chunk Index records: an indexed reader sees no messages");
    }
  }

  void SummarySchema(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Schema record");
    Schema s;
    s.id = c.U16();
    s.name = c.String();
    s.encoding = c.String();
    const auto d = c.Bytes32();
    s.data.assign(d.begin(), d.end());
    const auto it = schemas_.find(s.id);
    if (it == schemas_.end()) {
      Warning(pos, "Schema", "schema " + Str(s.id) + " is in the summary, not in the data section");
    } else if (!(it->second == s)) {
      Error(pos, "Schema",
            "summary copy of schema " + Str(s.id) + " differs from the data section's");
    }
  }

  void SummaryChannel(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Channel record");
    Channel ch;
    ch.id = c.U16();
    ch.schema_id = c.U16();
    ch.topic = c.String();
    ch.message_encoding = c.String();
    ch.metadata = c.StringMap();
    const auto it = channels_.find(ch.id);
    if (it == channels_.end()) {
      Warning(pos, "Channel",
              "channel " + Str(ch.id) + " is in the summary, not in the data section");
    } else if (!(it->second == ch)) {
      Error(pos, "Channel",
            "summary copy of channel " + Str(ch.id) + " differs from the data section's");
    }
  }

  Statistics ParseStatistics(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Statistics record");
    Statistics s;
    s.message_count = c.U64();
    s.schema_count = c.U16();
    s.channel_count = c.U32();
    s.attachment_count = c.U32();
    s.metadata_count = c.U32();
    s.chunk_count = c.U32();
    s.message_start_time = c.U64();
    s.message_end_time = c.U64();
    s.channel_message_counts = c.U16U64Map();
    return s;
  }

  void CheckStatistics(const Statistics& s) {
    const std::size_t at = statistics_at_;
    if (!counts_reliable_) {
      Warning(at, "Statistics", "counts not checked: some chunks could not be read");
      return;
    }
    const auto expect = [&](const char* field, std::uint64_t stored, std::uint64_t actual,
                            const char* what) {
      if (stored != actual) {
        Error(at, "Statistics",
              std::string(field) + " is " + Str(stored) + ", the file holds " + Str(actual) + " " +
                  what);
      }
    };
    expect("message_count", s.message_count, total_messages_, "messages");
    expect("schema_count", s.schema_count, schemas_.size(), "schemas");
    expect("channel_count", s.channel_count, channels_.size(), "channels");
    expect("attachment_count", s.attachment_count, attachments_, "attachments");
    expect("metadata_count", s.metadata_count, metadata_.size(), "Metadata records");
    expect("chunk_count", s.chunk_count, chunks_.size(), "chunks");
    if (total_messages_ > 0) {
      expect("message_start_time", s.message_start_time, first_time_, "as the earliest log_time");
      expect("message_end_time", s.message_end_time, last_time_, "as the latest log_time");
    }
    std::set<std::uint16_t> ids;
    for (const auto& [id, n] : s.channel_message_counts) ids.insert(id);
    for (const auto& [id, n] : per_channel_) ids.insert(id);
    for (const std::uint16_t id : ids) {
      const auto stored = s.channel_message_counts.find(id);
      const auto actual = per_channel_.find(id);
      const std::uint64_t a = actual == per_channel_.end() ? 0 : actual->second;
      if (stored == s.channel_message_counts.end()) {
        if (a > 0) {
          Error(at, "Statistics",
                "channel_message_counts has no entry for channel " + Str(id) + ", which has " +
                    Str(a) + " messages");
        }
      } else if (stored->second != a) {
        Error(at, "Statistics",
              "channel_message_counts[" + Str(id) + "] is " + Str(stored->second) +
                  ", the file holds " + Str(a) + " messages of channel " + Str(id));
      }
    }
  }

  void CheckChunkIndex(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Chunk Index record");
    ChunkIndex ci;
    ci.message_start_time = c.U64();
    ci.message_end_time = c.U64();
    ci.chunk_start_offset = c.U64();
    ci.chunk_length = c.U64();
    ci.message_index_offsets = c.U16U64Map();
    ci.message_index_length = c.U64();
    ci.compression = c.String();
    ci.compressed_size = c.U64();
    ci.uncompressed_size = c.U64();
    const auto it = std::find_if(chunks_.begin(), chunks_.end(), [&](const ChunkSeen& s) {
      return s.offset == ci.chunk_start_offset;
    });
    if (it == chunks_.end()) {
      Error(pos, "Chunk Index",
            "chunk_start_offset " + Str(ci.chunk_start_offset) + ": no Chunk record starts there");
      return;
    }
    ChunkSeen& chunk = *it;
    if (chunk.indexed) {
      Error(pos, "Chunk Index", "a second Chunk Index for the chunk at byte " + Str(chunk.offset));
    }
    chunk.indexed = true;
    const std::string of = " (chunk at byte " + Str(chunk.offset) + ")";
    const auto expect = [&](const char* field, std::uint64_t stored, std::uint64_t actual) {
      if (stored != actual) {
        Error(pos, "Chunk Index",
              std::string(field) + " is " + Str(stored) + ", expected " + Str(actual) + of);
      }
    };
    expect("chunk_length", ci.chunk_length, chunk.length);
    expect("message_start_time", ci.message_start_time, chunk.header.message_start_time);
    expect("message_end_time", ci.message_end_time, chunk.header.message_end_time);
    expect("compressed_size", ci.compressed_size, chunk.header.records_size);
    expect("uncompressed_size", ci.uncompressed_size, chunk.header.uncompressed_size);
    expect("message_index_length", ci.message_index_length, chunk.message_index_bytes);
    if (ci.compression != chunk.header.compression) {
      Error(pos, "Chunk Index",
            "compression is \"" + ci.compression + "\", expected \"" + chunk.header.compression +
                "\"" + of);
    }
    for (const auto& [channel, offset] : ci.message_index_offsets) {
      const auto found = chunk.message_indexes.find(channel);
      if (found == chunk.message_indexes.end()) {
        Error(pos, "Chunk Index",
              "message_index_offsets[" + Str(channel) + "] is " + Str(offset) +
                  ", but the chunk has no Message Index for channel " + Str(channel) + of);
      } else if (found->second != offset) {
        Error(pos, "Chunk Index",
              "message_index_offsets[" + Str(channel) + "] is " + Str(offset) + ", expected " +
                  Str(found->second) + of);
      }
    }
    for (const auto& [channel, offset] : chunk.message_indexes) {
      if (!ci.message_index_offsets.contains(channel)) {
        Error(pos, "Chunk Index",
              "message_index_offsets has no entry for channel " + Str(channel) +
                  ", whose Message Index is at byte " + Str(offset) + of);
      }
    }
  }

  void CheckMetadataIndex(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Metadata Index record");
    const std::uint64_t offset = c.U64();
    const std::uint64_t length = c.U64();
    const std::string name = c.String();
    const auto it = metadata_.find(offset);
    if (it == metadata_.end()) {
      Error(pos, "Metadata Index", "offset " + Str(offset) + ": no Metadata record starts there");
      return;
    }
    if (it->second.length != length) {
      Error(pos, "Metadata Index",
            "length is " + Str(length) + ", the Metadata record at byte " + Str(offset) + " has " +
                Str(it->second.length));
    }
    if (it->second.name != name) {
      Error(pos, "Metadata Index",
            "name is \"" + name + "\", the Metadata record at byte " + Str(offset) + " is \"" +
                it->second.name + "\"");
    }
  }

  void CheckSummaryOffsets(const std::vector<SummaryRecord>& records,
                           std::uint64_t summary_offset_start) {
    const auto first_offset = std::find_if(records.begin(), records.end(), [](const auto& r) {
      return r.opcode == static_cast<std::uint8_t>(Opcode::kSummaryOffset);
    });
    const std::uint64_t expected_start = first_offset == records.end() ? 0 : first_offset->offset;
    if (summary_offset_start != expected_start) {
      Error(*footer_, "Footer",
            "summary_offset_start is " + Str(summary_offset_start) + ", expected " +
                Str(expected_start) +
                (expected_start == 0 ? " (no Summary Offset record)"
                                     : " (the first Summary Offset record)"));
    }
    std::set<std::uint8_t> covered;
    for (const SummaryRecord& r : records) {
      if (r.opcode != static_cast<std::uint8_t>(Opcode::kSummaryOffset)) continue;
      const auto content = file_.subspan(r.offset + kRecordPrefixBytes,
                                         static_cast<std::size_t>(r.length - kRecordPrefixBytes));
      try {
        Cursor c(content, r.offset + kRecordPrefixBytes, "Summary Offset record");
        const std::uint8_t group = c.U8();
        const std::uint64_t start = c.U64();
        const std::uint64_t length = c.U64();
        covered.insert(group);
        // The group must be a run of whole records, all of that opcode.
        auto it = std::find_if(records.begin(), records.end(),
                               [&](const auto& x) { return x.offset == start; });
        if (it == records.end()) {
          Error(r.offset, "Summary Offset",
                RecordName(group) + " group: group_start " + Str(start) +
                    " is not the start of a summary record");
          continue;
        }
        std::uint64_t bytes = 0;
        std::string problem;
        for (; it != records.end() && bytes < length; ++it) {
          if (it->opcode != group) {
            problem = "holds a " + RecordName(it->opcode) + " record at byte " + Str(it->offset);
            break;
          }
          bytes += it->length;
        }
        if (problem.empty() && bytes != length) {
          problem = "group_length " + Str(length) + " ends inside a record (whole records give " +
                    Str(bytes) + ")";
        }
        if (problem.empty() && it != records.end() && it->opcode == group) {
          problem = "group_length " + Str(length) + " leaves out the " + RecordName(group) +
                    " record at byte " + Str(it->offset);
        }
        if (!problem.empty()) {
          Error(r.offset, "Summary Offset",
                RecordName(group) + " group at byte " + Str(start) + ": " + problem);
        }
      } catch (const McapError& e) {
        Error(r.offset, "Summary Offset", e.what());
      }
    }
    if (covered.empty()) return;
    std::set<std::uint8_t> groups;
    for (const SummaryRecord& r : records) {
      if (r.opcode != static_cast<std::uint8_t>(Opcode::kSummaryOffset)) groups.insert(r.opcode);
    }
    for (const std::uint8_t g : groups) {
      if (!covered.contains(g)) {
        Warning(*footer_, "Summary Offset",
                "no Summary Offset record for the " + RecordName(g) + " records of the summary");
      }
    }
  }

  std::span<const std::byte> file_;
  const DoctorOptions& options_;
  DoctorReport report_;
  std::optional<std::size_t> footer_;
  std::optional<std::size_t> data_end_end_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<ChunkSeen> chunks_;
  std::optional<std::size_t> last_chunk_;  // the chunk whose Message Index records may follow
  std::map<std::uint64_t, std::uint16_t> message_index_channel_;
  std::map<std::uint64_t, MetadataSeen> metadata_;
  std::map<std::uint16_t, std::uint64_t> per_channel_;
  std::uint64_t total_messages_ = 0;
  Timestamp first_time_ = 0;
  Timestamp last_time_ = 0;
  std::uint64_t attachments_ = 0;
  bool counts_reliable_ = true;
  std::size_t statistics_at_ = 0;
};

}  // namespace

DoctorReport Diagnose(std::span<const std::byte> file, const DoctorOptions& options) {
  return Doctor(file, options).Run();
}

}  // namespace wmr::mcap
