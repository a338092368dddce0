#include "wmr/mcap/reader.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <new>

#include "compression.h"
#include "serialization.h"
#include "wmr/mcap/crc32.h"

namespace wmr::mcap {
namespace {

using detail::Cursor;

constexpr std::size_t kFooterRecordBytes = kRecordPrefixBytes + 8 + 8 + 4;

std::string Hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

std::string OpcodeName(std::uint8_t op) {
  static constexpr const char* kNames[] = {
      "invalid",          "Header",     "Footer",        "Schema",         "Channel",
      "Message",          "Chunk",      "Message Index", "Chunk Index",    "Attachment",
      "Attachment Index", "Statistics", "Metadata",      "Metadata Index", "Summary Offset",
      "Data End"};
  if (op < std::size(kNames)) {
    return kNames[op];
  }
  return "opcode 0x" + Hex32(op).substr(8);
}

std::uint64_t Le64(std::span<const std::byte> b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  }
  return v;
}

struct RawRecord {
  std::uint8_t opcode{};
  std::uint64_t offset{};  // of the opcode byte, from the start of the file (or of the chunk data)
  std::span<const std::byte> content;
};

// Reads one file. Structural damage throws McapError; running out of bytes in a file without a
// footer ends the read with a problem in the report instead (a writer that was killed).
class Parser {
 public:
  Parser(std::span<const std::byte> file, const ReaderOptions& options, McapVisitor& visitor)
      : file_(file), options_(options), visitor_(visitor) {}

  ReadReport Run() {
    if (file_.empty()) {
      throw McapError("empty input (0 bytes): not an MCAP file");
    }
    if (file_.size() < kMagic.size() || std::memcmp(file_.data(), kMagic.data(), kMagic.size())) {
      throw McapError(
          "not an MCAP file: " +
          (file_.size() < kMagic.size()
               ? "only " + std::to_string(file_.size()) + " bytes, shorter than the magic"
               : std::string("the first 8 bytes are not the MCAP magic")));
    }
    DetectFooter();

    std::size_t pos = kMagic.size();
    const std::size_t data_limit = complete_ ? footer_offset_ : file_.size();
    RawRecord rec;
    bool first = true;
    bool data_end = false;
    while (!data_end) {
      if (pos == data_limit) {
        if (complete_) {
          throw McapError("data section has no Data End record before the footer");
        }
        return Incomplete(pos, first ? "file ends after the magic, before the Header"
                                     : "file ends at byte " + std::to_string(pos) +
                                           " without Data End: the writer did not close it");
      }
      if (!NextRecord(pos, data_limit, rec)) {
        return Incomplete(pos, problem_);
      }
      if (first != (rec.opcode == static_cast<std::uint8_t>(Opcode::kHeader))) {
        throw McapError(first ? "first record (at byte 8) is a " + OpcodeName(rec.opcode) +
                                    ", not a Header"
                              : "second Header record at byte " + std::to_string(rec.offset));
      }
      first = false;
      switch (static_cast<Opcode>(rec.opcode)) {
        case Opcode::kHeader: {
          Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Header record");
          Header header;
          header.profile = c.String();
          header.library = c.String();
          visitor_.OnHeader(header);
          break;
        }
        case Opcode::kSchema:
          OnSchemaRecord(rec);
          break;
        case Opcode::kChannel:
          OnChannelRecord(rec);
          break;
        case Opcode::kMessage:
          OnMessageRecord(rec, "Message record");
          break;
        case Opcode::kChunk:
          OnChunk(rec);
          break;
        case Opcode::kMetadata: {
          Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Metadata record");
          Metadata metadata;
          metadata.name = c.String();
          metadata.metadata = c.StringMap();
          visitor_.OnMetadata(metadata);
          break;
        }
        case Opcode::kDataEnd: {
          Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Data End record");
          const std::uint32_t stored = c.U32();
          if (options_.validate_crcs && stored != 0) {
            const std::uint32_t computed = Crc32(file_.first(rec.offset));
            if (computed != stored) {
              throw McapError("data section CRC mismatch: Data End at byte " +
                              std::to_string(rec.offset) + " stores " + Hex32(stored) +
                              ", bytes before it give " + Hex32(computed));
            }
          }
          data_end = true;
          break;
        }
        case Opcode::kFooter:
          throw McapError("Footer at byte " + std::to_string(rec.offset) + " before Data End");
        default:
          break;  // Message Index, Attachment, and opcodes this reader does not know: skipped
      }
    }
    return ReadSummary(pos);
  }

 private:
  // A complete file ends with <Footer><magic>; the footer is at a fixed distance from the end.
  void DetectFooter() {
    const std::size_t n = file_.size();
    if (n < kMagic.size() + kRecordPrefixBytes + kFooterRecordBytes + kMagic.size()) {
      return;
    }
    if (std::memcmp(file_.data() + n - kMagic.size(), kMagic.data(), kMagic.size()) != 0) {
      return;
    }
    const std::size_t at = n - kMagic.size() - kFooterRecordBytes;
    if (file_[at] != std::byte{static_cast<std::uint8_t>(Opcode::kFooter)} ||
        Le64(file_, at + 1) != kFooterRecordBytes - kRecordPrefixBytes) {
      return;
    }
    Cursor c(file_.subspan(at + kRecordPrefixBytes, kFooterRecordBytes - kRecordPrefixBytes),
             at + kRecordPrefixBytes, "Footer record");
    summary_start_ = c.U64();
    summary_offset_start_ = c.U64();
    summary_crc_ = c.U32();
    footer_offset_ = at;
    complete_ = true;
  }

  // Splits off the record at `pos` (within [pos, limit)) into `rec` and advances `pos`. Returns
  // false, with problem_ set, when the record is cut off in a file without a footer.
  bool NextRecord(std::size_t& pos, std::size_t limit, RawRecord& rec) {
    const std::size_t left = limit - pos;
    if (left < kRecordPrefixBytes) {
      return CutOff("record at byte " + std::to_string(pos) + " is cut off in its " +
                    std::to_string(left) + "-byte prefix");
    }
    rec.opcode = static_cast<std::uint8_t>(file_[pos]);
    const std::uint64_t length = Le64(file_, pos + 1);
    if (rec.opcode == 0) {
      return CutOff("zero byte at " + std::to_string(pos) +
                    " where a record should start (opcode 0 is invalid; torn write?)");
    }
    if (length > left - kRecordPrefixBytes) {
      return CutOff(OpcodeName(rec.opcode) + " record at byte " + std::to_string(pos) +
                    " declares " + std::to_string(length) + " bytes, only " +
                    std::to_string(left - kRecordPrefixBytes) + " follow");
    }
    rec.offset = pos;
    rec.content = file_.subspan(pos + kRecordPrefixBytes, static_cast<std::size_t>(length));
    pos += kRecordPrefixBytes + static_cast<std::size_t>(length);
    return true;
  }

  bool CutOff(std::string problem) {
    if (complete_) {
      throw McapError("impossible record: " + problem);
    }
    problem_ = std::move(problem);
    return false;
  }

  ReadReport Incomplete(std::size_t pos, std::string problem) {
    report_.complete = false;
    report_.problem = std::move(problem);
    report_.valid_bytes = pos;
    return report_;
  }

  ReadReport ReadSummary(std::size_t pos) {
    if (complete_) {
      if (summary_start_ != 0 && summary_start_ != pos) {
        throw McapError("footer says the summary starts at byte " + std::to_string(summary_start_) +
                        ", but Data End ends at byte " + std::to_string(pos));
      }
      if (summary_start_ == 0 && pos != footer_offset_) {
        throw McapError("footer says there is no summary, but records follow Data End at byte " +
                        std::to_string(pos));
      }
      if (options_.validate_crcs && summary_crc_ != 0) {
        const std::size_t end = footer_offset_ + kRecordPrefixBytes + 8 + 8;
        const std::uint32_t computed = Crc32(file_.subspan(pos, end - pos));
        if (computed != summary_crc_) {
          throw McapError("summary CRC mismatch: footer stores " + Hex32(summary_crc_) +
                          ", summary bytes give " + Hex32(computed));
        }
      }
    }
    const std::size_t limit = complete_ ? footer_offset_ : file_.size();
    RawRecord rec;
    while (pos < limit) {
      if (!NextRecord(pos, limit, rec)) {
        return Incomplete(pos, "file ends inside the summary section: " + problem_);
      }
      switch (static_cast<Opcode>(rec.opcode)) {
        case Opcode::kSchema:
          OnSchemaRecord(rec);
          break;
        case Opcode::kChannel:
          OnChannelRecord(rec);
          break;
        case Opcode::kStatistics:
          OnStatistics(rec);
          break;
        case Opcode::kChunkIndex:
          OnChunkIndex(rec);
          break;
        case Opcode::kFooter:
          // Only reachable without a detected footer: the closing magic is missing or cut.
          return Incomplete(pos, "footer present but the closing magic is missing or cut");
        case Opcode::kHeader:
        case Opcode::kMessage:
        case Opcode::kChunk:
        case Opcode::kDataEnd:
          throw McapError(OpcodeName(rec.opcode) + " record at byte " + std::to_string(rec.offset) +
                          " is not allowed in the summary section");
        default:
          break;  // Metadata Index, Summary Offset, Attachment Index, unknown: skipped
      }
    }
    if (!complete_) {
      return Incomplete(pos, "file ends after the summary section without a footer");
    }
    if (statistics_) {
      if (statistics_->message_count != report_.messages) {
        throw McapError("Statistics count " + std::to_string(statistics_->message_count) +
                        " messages, the file holds " + std::to_string(report_.messages));
      }
      if (statistics_->chunk_count != report_.complete_chunks) {
        throw McapError("Statistics count " + std::to_string(statistics_->chunk_count) +
                        " chunks, the file holds " + std::to_string(report_.complete_chunks));
      }
    }
    report_.complete = true;
    report_.valid_bytes = file_.size();
    return report_;
  }

  void OnSchemaRecord(const RawRecord& rec) {
    Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Schema record");
    Schema s;
    s.id = c.U16();
    s.name = c.String();
    s.encoding = c.String();
    const auto data = c.Bytes32();
    s.data.assign(data.begin(), data.end());
    if (s.id == 0) {
      return;  // the spec: invalid, ignored by readers
    }
    const auto [it, inserted] = schemas_.try_emplace(s.id, s);
    if (!inserted) {
      if (!(it->second == s)) {
        throw McapError("Schema record at byte " + std::to_string(rec.offset) +
                        " differs from an "
                        "earlier Schema with id " +
                        std::to_string(s.id));
      }
      return;
    }
    visitor_.OnSchema(s);
  }

  void OnChannelRecord(const RawRecord& rec) {
    Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Channel record");
    Channel ch;
    ch.id = c.U16();
    ch.schema_id = c.U16();
    ch.topic = c.String();
    ch.message_encoding = c.String();
    ch.metadata = c.StringMap();
    if (ch.schema_id != 0 && !schemas_.contains(ch.schema_id)) {
      throw McapError("Channel " + std::to_string(ch.id) + " at byte " +
                      std::to_string(rec.offset) + " refers to schema " +
                      std::to_string(ch.schema_id) + ", which has no Schema record before it");
    }
    const auto [it, inserted] = channels_.try_emplace(ch.id, ch);
    if (!inserted) {
      if (!(it->second == ch)) {
        throw McapError("Channel record at byte " + std::to_string(rec.offset) +
                        " differs from an earlier Channel with id " + std::to_string(ch.id));
      }
      return;
    }
    visitor_.OnChannel(ch);
  }

  void OnMessageRecord(const RawRecord& rec, std::string_view what) {
    Cursor c(rec.content, rec.offset + kRecordPrefixBytes, what);
    MessageView m;
    m.channel_id = c.U16();
    m.sequence = c.U32();
    m.log_time = c.U64();
    m.publish_time = c.U64();
    m.data = c.Bytes(c.remaining());
    if (!channels_.contains(m.channel_id)) {
      c.Fail("message on channel " + std::to_string(m.channel_id) +
             ", which has no Channel record before it");
    }
    visitor_.OnMessage(m);
    ++report_.messages;
  }

  void OnChunk(const RawRecord& rec) {
    Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Chunk record");
    c.U64();  // message_start_time
    c.U64();  // message_end_time
    const std::uint64_t uncompressed_size = c.U64();
    const std::uint32_t stored_crc = c.U32();
    const std::string compression = c.String();
    const auto records = c.Bytes(c.U64());
    const std::string where = "chunk at byte " + std::to_string(rec.offset);
    if (uncompressed_size > options_.max_chunk_uncompressed_bytes) {
      throw McapError(where + " declares " + std::to_string(uncompressed_size) +
                      " uncompressed bytes, more than the reader's limit of " +
                      std::to_string(options_.max_chunk_uncompressed_bytes));
    }
    // LZ4 cannot expand more than 255:1; a larger claim is a corrupted size field.
    if (compression == "lz4" && uncompressed_size > records.size() * 255 + 64) {
      throw McapError(where + " declares an impossible lz4 ratio (" +
                      std::to_string(uncompressed_size) + " from " +
                      std::to_string(records.size()) + " bytes)");
    }
    detail::Decompress(compression, records, static_cast<std::size_t>(uncompressed_size),
                       rec.offset, chunk_data_);
    if (options_.validate_crcs && stored_crc != 0) {
      const std::uint32_t computed = Crc32(chunk_data_);
      if (computed != stored_crc) {
        throw McapError(where + ": CRC mismatch, stored " + Hex32(stored_crc) +
                        ", uncompressed records give " + Hex32(computed));
      }
    }
    // The records inside: lengths are checked against the chunk, where a cut means corruption.
    const std::span<const std::byte> data(chunk_data_);
    std::size_t pos = 0;
    const std::string message_what = "Message record in " + where;
    while (pos < data.size()) {
      const std::size_t left = data.size() - pos;
      if (left < kRecordPrefixBytes || data[pos] == std::byte{0} ||
          Le64(data, pos + 1) > left - kRecordPrefixBytes) {
        throw McapError(where + ": record at uncompressed offset " + std::to_string(pos) +
                        " overruns the chunk or has opcode 0");
      }
      const auto length = static_cast<std::size_t>(Le64(data, pos + 1));
      // Offsets inside a chunk are reported relative to the chunk record, which is what a person
      // can find in the file.
      RawRecord inner{static_cast<std::uint8_t>(data[pos]), rec.offset,
                      data.subspan(pos + kRecordPrefixBytes, length)};
      switch (static_cast<Opcode>(inner.opcode)) {
        case Opcode::kSchema:
          OnSchemaRecord(inner);
          break;
        case Opcode::kChannel:
          OnChannelRecord(inner);
          break;
        case Opcode::kMessage:
          OnMessageRecord(inner, message_what);
          break;
        default:
          break;  // not expected in chunks; skipped like unknown records
      }
      pos += kRecordPrefixBytes + length;
    }
    ++report_.complete_chunks;
  }

  void OnStatistics(const RawRecord& rec) {
    Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Statistics record");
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
    statistics_ = s;
    visitor_.OnStatistics(s);
  }

  void OnChunkIndex(const RawRecord& rec) {
    Cursor c(rec.content, rec.offset + kRecordPrefixBytes, "Chunk Index record");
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
    visitor_.OnChunkIndex(ci);
  }

  std::span<const std::byte> file_;
  const ReaderOptions& options_;
  McapVisitor& visitor_;

  bool complete_ = false;
  std::size_t footer_offset_ = 0;
  std::uint64_t summary_start_ = 0;
  std::uint64_t summary_offset_start_ = 0;
  std::uint32_t summary_crc_ = 0;

  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::optional<Statistics> statistics_;
  std::vector<std::byte> chunk_data_;
  std::string problem_;
  ReadReport report_;
};

class Collector final : public McapVisitor {
 public:
  explicit Collector(Recording& r) : r_(r) {}
  void OnHeader(const Header& h) override { r_.header = h; }
  void OnSchema(const Schema& s) override { r_.schemas.push_back(s); }
  void OnChannel(const Channel& c) override { r_.channels.push_back(c); }
  void OnMessage(const MessageView& m) override {
    r_.messages.push_back(Message{m.channel_id, m.sequence, m.log_time, m.publish_time,
                                  std::vector<std::byte>(m.data.begin(), m.data.end())});
  }
  void OnMetadata(const Metadata& m) override { r_.metadata.push_back(m); }
  void OnStatistics(const Statistics& s) override { r_.statistics = s; }
  void OnChunkIndex(const ChunkIndex& c) override { r_.chunk_indexes.push_back(c); }

 private:
  Recording& r_;
};

}  // namespace

ReadReport McapReader::Read(std::span<const std::byte> file, McapVisitor& visitor) const {
  return Parser(file, options_, visitor).Run();
}

Recording McapReader::ReadAll(std::span<const std::byte> file) const {
  Recording recording;
  Collector collector(recording);
  recording.report = Read(file, collector);
  return recording;
}

namespace {

// Sets the error text without letting an allocation failure escape a noexcept function: the
// fallback fits the small-string buffer, so it does not allocate.
void SetError(ReadResult& result, const char* prefix, const char* text) noexcept {
  try {
    result.error = std::string(prefix) + text;
  } catch (...) {
    result.error.clear();
    result.error.append("out of memory");
  }
}

}  // namespace

ReadResult McapReader::TryReadAll(std::span<const std::byte> file) const noexcept {
  ReadResult result;
  try {
    result.recording = ReadAll(file);
  } catch (const McapError& e) {
    SetError(result, "", e.what());
  } catch (const std::bad_alloc&) {
    SetError(result, "", "out of memory while reading the MCAP file");
  } catch (const std::exception& e) {
    SetError(result, "unexpected error reading the MCAP file: ", e.what());
  } catch (...) {
    SetError(result, "", "unexpected error reading the MCAP file");
  }
  if (!result.error.empty()) {
    result.recording.reset();
  }
  return result;
}

}  // namespace wmr::mcap
