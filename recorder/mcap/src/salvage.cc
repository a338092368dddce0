#include "salvage.h"

#include <algorithm>
#include <cstring>

#include "compression.h"
#include "serialization.h"
#include "wmr/mcap/crc32.h"
#include "wmr/mcap/reader.h"

namespace wmr::mcap::detail {
namespace {

constexpr std::size_t kFooterRecordBytes = kRecordPrefixBytes + 8 + 8 + 4;
// A chunk may not claim more than this (as ReaderOptions' default): a corrupted size field must
// not make the scan allocate.
constexpr std::uint64_t kMaxChunkBytes = kDefaultMaxChunkUncompressedBytes;
// A file without a footer that ends in at least this many zero bytes had its tail torn (the
// filesystem zero-fills what a crash left unwritten): the zeros are read as cut away, so that a
// message whose payload was zeroed is not kept. Shorter runs occur in real records (the high
// bytes of small integers at the end of a Message Index).
constexpr std::size_t kTornTailBytes = 16;

std::string Str(std::uint64_t v) { return std::to_string(v); }

std::optional<std::size_t> FooterOffset(std::span<const std::byte> file) {
  const std::size_t n = file.size();
  if (n < kMagic.size() + kFooterRecordBytes + kMagic.size()) return std::nullopt;
  if (std::memcmp(file.data() + n - kMagic.size(), kMagic.data(), kMagic.size()) != 0) {
    return std::nullopt;
  }
  const std::size_t at = n - kMagic.size() - kFooterRecordBytes;
  if (file[at] != std::byte{static_cast<std::uint8_t>(Opcode::kFooter)} ||
      LoadLe64(file, at + 1) != kFooterRecordBytes - kRecordPrefixBytes) {
    return std::nullopt;
  }
  return at;
}

// The whole Message (and Schema/Channel) records of uncompressed chunk bytes, up to the first
// record that is cut or malformed. Returns the bytes of whole records.
std::size_t ParseChunkRecords(std::span<const std::byte> data, std::vector<Message>& messages,
                              std::map<std::uint16_t, Schema>& schemas,
                              std::map<std::uint16_t, Channel>& channels) {
  std::size_t pos = 0;
  while (pos < data.size()) {
    const std::size_t left = data.size() - pos;
    if (left < kRecordPrefixBytes || data[pos] == std::byte{0}) break;
    const std::uint64_t length = LoadLe64(data, pos + 1);
    if (length > left - kRecordPrefixBytes) break;
    const auto content = data.subspan(pos + kRecordPrefixBytes, static_cast<std::size_t>(length));
    const auto opcode = static_cast<Opcode>(data[pos]);
    try {
      if (opcode == Opcode::kMessage) {
        const auto m = ParseMessage(content);
        if (!m) break;
        messages.push_back(Message{m->channel_id, m->sequence, m->log_time, m->publish_time,
                                   std::vector<std::byte>(m->data.begin(), m->data.end())});
      } else if (opcode == Opcode::kSchema) {
        Cursor c(content, 0, "Schema record");
        Schema s;
        s.id = c.U16();
        s.name = c.String();
        s.encoding = c.String();
        const auto d = c.Bytes32();
        s.data.assign(d.begin(), d.end());
        if (s.id != 0) schemas.try_emplace(s.id, std::move(s));
      } else if (opcode == Opcode::kChannel) {
        Cursor c(content, 0, "Channel record");
        Channel ch;
        ch.id = c.U16();
        ch.schema_id = c.U16();
        ch.topic = c.String();
        ch.message_encoding = c.String();
        ch.metadata = c.StringMap();
        channels.try_emplace(ch.id, std::move(ch));
      }
    } catch (const McapError&) {
      break;
    }
    pos += kRecordPrefixBytes + static_cast<std::size_t>(length);
  }
  return pos;
}

// A Chunk record at `at` that is whole within [at, end), carries a CRC and matches it: a place
// the scan can trust again after damage.
bool IsVerifiedChunk(std::span<const std::byte> file, std::size_t at, std::size_t end,
                     std::vector<std::byte>& scratch) {
  if (file[at] != std::byte{static_cast<std::uint8_t>(Opcode::kChunk)}) return false;
  if (end - at < kRecordPrefixBytes) return false;
  const std::uint64_t length = LoadLe64(file, at + 1);
  if (length > end - at - kRecordPrefixBytes) return false;
  const auto content = file.subspan(at + kRecordPrefixBytes, static_cast<std::size_t>(length));
  const auto h = ParseChunkHeader(content);
  if (!h || h->uncompressed_crc == 0 || h->uncompressed_size > kMaxChunkBytes ||
      h->records_at + h->records_size != content.size()) {
    return false;
  }
  try {
    Decompress(h->compression, content.subspan(h->records_at),
               static_cast<std::size_t>(h->uncompressed_size), at, scratch);
  } catch (const McapError&) {
    return false;
  }
  return Crc32(scratch) == h->uncompressed_crc;
}

class Scanner {
 public:
  explicit Scanner(std::span<const std::byte> file) : file_(file) {}

  Salvage Run() {
    s_.file_bytes = file_.size();
    if (file_.size() < kMagic.size()) {
      throw McapError("not an MCAP file: only " + Str(file_.size()) +
                      " bytes, shorter than the magic");
    }
    const auto footer = FooterOffset(file_);
    if (std::memcmp(file_.data(), kMagic.data(), kMagic.size()) != 0) {
      // A damaged opening magic in a file that is otherwise MCAP: a Footer and closing magic at
      // the end, or a Header record right after the 8 bytes.
      const bool header_follows =
          file_.size() >= kMagic.size() + kRecordPrefixBytes &&
          file_[kMagic.size()] == std::byte{static_cast<std::uint8_t>(Opcode::kHeader)} &&
          LoadLe64(file_, kMagic.size() + 1) <= file_.size() - kMagic.size() - kRecordPrefixBytes;
      if (!footer && !header_follows) {
        throw McapError("not an MCAP file: the first 8 bytes are not the MCAP magic");
      }
      s_.notes.push_back(RecoveryLoss{0, "magic",
                                      "the first 8 bytes are not the MCAP magic, but " +
                                          std::string(footer ? "the file ends with a Footer and "
                                                               "the magic"
                                                             : "a Header record follows them") +
                                          ": read as MCAP"});
    }
    s_.footer_found = footer.has_value();
    std::size_t end = footer ? *footer : file_.size();
    if (!footer) {
      std::size_t z = end;
      while (z > kMagic.size() && file_[z - 1] == std::byte{0}) --z;
      if (end - z >= kTornTailBytes) {
        Loss(z, "bytes",
             "the file's last " + Str(end - z) +
                 " bytes are zeros (a torn write): read as if it ended at byte " + Str(z));
        end = z;
      }
    }
    end_ = end;
    WalkDataSection();
    if (footer) ReadSummaryCopies(*footer);
    return std::move(s_);
  }

 private:
  void Loss(std::uint64_t offset, std::string record, std::string what) {
    s_.losses.push_back(RecoveryLoss{offset, std::move(record), std::move(what)});
  }

  void WalkDataSection() {
    std::size_t pos = kMagic.size();
    bool first = true;
    in_loose_ = false;
    while (pos < end_) {
      const std::size_t left = end_ - pos;
      std::string damage;
      std::uint8_t opcode = 0;
      std::uint64_t length = 0;
      if (left < kRecordPrefixBytes) {
        if (s_.footer_found) {
          damage = Str(left) + " bytes before the footer do not make a record";
        } else {
          Loss(pos, "bytes", "the file ends " + Str(left) + " bytes into a record's 9-byte prefix");
          return;
        }
      } else {
        opcode = static_cast<std::uint8_t>(file_[pos]);
        length = LoadLe64(file_, pos + 1);
        if (opcode == 0) {
          damage = "zero byte where a record should start";
        } else if (length > left - kRecordPrefixBytes) {
          if (!s_.footer_found) {
            // The file was cut inside this record.
            if (opcode == static_cast<std::uint8_t>(Opcode::kChunk)) {
              if (first) MissingHeader(pos, opcode);
              OnChunk(pos, file_.subspan(pos + kRecordPrefixBytes, left - kRecordPrefixBytes),
                      true);
            } else {
              Loss(pos, RecordName(opcode),
                   "the file ends inside it (" + Str(left - kRecordPrefixBytes) + " of its " +
                       Str(length) + " bytes present)" +
                       (first ? ": no Header, a default one is written" : ""));
            }
            return;
          }
          damage = RecordName(opcode) + " record declares " + Str(length) + " bytes, only " +
                   Str(left - kRecordPrefixBytes) + " are left before the footer";
        }
      }
      if (!damage.empty()) {
        if (first) MissingHeader(pos, 0);
        first = false;
        const auto next = NextVerifiedChunk(pos + 1);
        Loss(pos, "bytes",
             damage + "; skipped " + Str((next ? *next : end_) - pos) + " bytes" +
                 (next ? ", resumed at the verified Chunk at byte " + Str(*next)
                       : ", no verified Chunk after it"));
        in_loose_ = false;
        if (!next) return;
        pos = *next;
        continue;
      }
      const auto content =
          file_.subspan(pos + kRecordPrefixBytes, static_cast<std::size_t>(length));
      const auto op = static_cast<Opcode>(opcode);
      if (first && op != Opcode::kHeader) MissingHeader(pos, opcode);
      if (op != Opcode::kMessage) in_loose_ = false;
      try {
        switch (op) {
          case Opcode::kHeader: {
            if (!first) {
              Loss(pos, "Header", "a second Header record: ignored");
              break;
            }
            Cursor c(content, pos + kRecordPrefixBytes, "Header record");
            s_.header.profile = c.String();
            s_.header.library = c.String();
            s_.header_found = true;
            break;
          }
          case Opcode::kSchema:
            OnSchema(pos, content);
            break;
          case Opcode::kChannel:
            OnChannel(pos, content);
            break;
          case Opcode::kMessage:
            OnLooseMessage(pos, content);
            break;
          case Opcode::kChunk:
            OnChunk(pos, content, false);
            break;
          case Opcode::kMetadata: {
            Cursor c(content, pos + kRecordPrefixBytes, "Metadata record");
            Metadata m;
            m.name = c.String();
            m.metadata = c.StringMap();
            s_.items.emplace_back(std::move(m));
            break;
          }
          case Opcode::kAttachment:
            ++s_.attachments_skipped;
            Loss(pos, "Attachment", "attachments are not carried over (" + Str(length) + " bytes)");
            break;
          case Opcode::kDataEnd: {
            s_.data_end_found = true;
            Cursor c(content, pos + kRecordPrefixBytes, "Data End record");
            const std::uint32_t stored = c.U32();
            const std::uint32_t computed = stored == 0 ? 0 : Crc32(file_.first(pos));
            if (computed != stored) {
              s_.notes.push_back(RecoveryLoss{
                  pos, "Data End",
                  "data section CRC mismatch (stored " + Hex32(stored) + ", bytes give " +
                      Hex32(computed) +
                      "): some byte outside the chunks' own CRCs changed (a Message Index, "
                      "Schema, Channel or Metadata record, or a chunk header); the indexes are "
                      "rebuilt"});
            }
            if (!s_.footer_found) {
              Loss(pos + kRecordPrefixBytes + length, "Footer",
                   "the file ends at byte " + Str(file_.size()) +
                       ", after Data End but without the summary's end and the footer: the "
                       "summary is rebuilt");
            }
            return;
          }
          case Opcode::kFooter:
            Loss(pos, "Footer", "a Footer before any Data End: the data section ends here");
            return;
          default:
            break;  // Message Index (rebuilt), summary records, unknown opcodes
        }
      } catch (const McapError& e) {
        Loss(pos, RecordName(opcode), std::string("malformed, skipped: ") + e.what());
      }
      first = false;
      pos += kRecordPrefixBytes + static_cast<std::size_t>(length);
    }
    if (!s_.footer_found) {
      Loss(pos, "Data End",
           "the file ends at byte " + Str(pos) + " without Data End, summary or footer");
    } else {
      Loss(pos, "Data End", "no Data End record before the footer");
    }
  }

  void MissingHeader(std::size_t pos, std::uint8_t opcode) {
    if (s_.header_found || header_reported_) return;
    header_reported_ = true;
    Loss(pos, "Header",
         (opcode != 0 ? "the first record is a " + RecordName(opcode) + ", not a Header"
                      : std::string("no readable Header record")) +
             ": a default Header is written");
  }

  std::optional<std::size_t> NextVerifiedChunk(std::size_t from) {
    for (std::size_t q = from; q < end_; ++q) {
      if (IsVerifiedChunk(file_, q, end_, scratch_)) return q;
    }
    return std::nullopt;
  }

  void OnSchema(std::size_t pos, std::span<const std::byte> content) {
    Cursor c(content, pos + kRecordPrefixBytes, "Schema record");
    Schema s;
    s.id = c.U16();
    s.name = c.String();
    s.encoding = c.String();
    const auto d = c.Bytes32();
    s.data.assign(d.begin(), d.end());
    if (s.id == 0) return;
    const auto [it, inserted] = s_.schemas.try_emplace(s.id, s);
    if (!inserted && !(it->second == s)) {
      Loss(pos, "Schema", "differs from an earlier Schema with id " + Str(s.id) + ": ignored");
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
    const auto [it, inserted] = s_.channels.try_emplace(ch.id, ch);
    if (!inserted && !(it->second == ch)) {
      Loss(pos, "Channel", "differs from an earlier Channel with id " + Str(ch.id) + ": ignored");
    }
  }

  void OnLooseMessage(std::size_t pos, std::span<const std::byte> content) {
    const auto m = ParseMessage(content);
    if (!m) {
      Loss(pos, "Message", "shorter than a Message record's fixed fields: dropped");
      return;
    }
    if (!in_loose_) {
      SalvagedChunk c;
      c.offset = pos;
      c.loose = true;
      c.whole = true;
      s_.items.emplace_back(std::move(c));
      in_loose_ = true;
    }
    auto& c = std::get<SalvagedChunk>(s_.items.back());
    c.messages.push_back(Message{m->channel_id, m->sequence, m->log_time, m->publish_time,
                                 std::vector<std::byte>(m->data.begin(), m->data.end())});
  }

  // `cut`: the file ends inside this chunk; `content` is what is left of it.
  void OnChunk(std::size_t pos, std::span<const std::byte> content, bool cut) {
    const std::string where = "Chunk";
    const auto h = ParseChunkHeader(content);
    if (!h) {
      ++s_.chunks_lost;
      Loss(pos, where,
           cut ? "the file ends in its header (" + Str(content.size()) +
                     " bytes of it present): all its messages are lost"
               : "malformed header: dropped with all its messages");
      return;
    }
    SalvagedChunk c;
    c.offset = pos;
    c.record_bytes = kRecordPrefixBytes + content.size();
    c.header = *h;
    const std::string name = h->compression.empty() ? "uncompressed" : h->compression;
    const auto present = std::min<std::uint64_t>(h->records_size, content.size() - h->records_at);
    const auto records = content.subspan(h->records_at, static_cast<std::size_t>(present));
    if (h->uncompressed_size > kMaxChunkBytes) {
      ++s_.chunks_lost;
      Loss(pos, where,
           "declares " + Str(h->uncompressed_size) + " uncompressed bytes, over the " +
               Str(kMaxChunkBytes) + " limit: dropped");
      return;
    }
    std::vector<std::byte>& data = scratch_;
    bool full = false;
    if (!cut) {
      if (present != h->records_size) {
        ++s_.chunks_lost;
        Loss(pos, where,
             "its records field declares " + Str(h->records_size) + " bytes, the record holds " +
                 Str(present) + ": dropped");
        return;
      }
      try {
        Decompress(h->compression, records, static_cast<std::size_t>(h->uncompressed_size), pos,
                   data);
      } catch (const McapError& e) {
        ++s_.chunks_lost;
        Loss(pos, where, std::string(e.what()) + ": dropped with all its messages");
        return;
      }
      full = true;
    } else {
      DecompressPrefix(h->compression, records, static_cast<std::size_t>(h->uncompressed_size),
                       data);
      full = data.size() == h->uncompressed_size;
    }
    if (full && h->uncompressed_crc != 0 && Crc32(data) != h->uncompressed_crc) {
      std::vector<Message> counted;
      std::map<std::uint16_t, Schema> schemas;
      std::map<std::uint16_t, Channel> channels;
      ParseChunkRecords(data, counted, schemas, channels);
      ++s_.chunks_lost;
      Loss(pos, where,
           "CRC mismatch (stored " + Hex32(h->uncompressed_crc) + ", records give " +
               Hex32(Crc32(data)) + "): dropped with its " + Str(counted.size()) +
               " Message records, whose bytes cannot be trusted");
      return;
    }
    const std::size_t read = ParseChunkRecords(data, c.messages, s_.schemas, s_.channels);
    c.uncompressed_bytes_read = read;
    c.whole = full && read == data.size();
    if (c.whole && cut) {
      Loss(pos, where,
           "the file ends " + Str(content.size()) + " bytes into its " +
               Str(kRecordPrefixBytes + h->records_at + h->records_size) + "-byte record (" + name +
               "), but all its records could be decoded and match its CRC: kept whole (" +
               Str(c.messages.size()) + " messages)");
    }
    if (full && read < data.size()) {
      Loss(pos, where,
           "record at uncompressed offset " + Str(read) +
               " overruns the chunk or is malformed: kept the " + Str(c.messages.size()) +
               " messages before it, the last " + Str(data.size() - read) + " bytes are lost");
    } else if (!full) {
      Loss(pos, where,
           "the file ends " + Str(content.size()) + " bytes into its " +
               Str(kRecordPrefixBytes + h->records_at + h->records_size) + "-byte record (" + name +
               "): " + Str(data.size()) + " of its " + Str(h->uncompressed_size) +
               " uncompressed bytes " +
               (h->compression.empty() ? "are there" : "could be decoded") + ", kept the " +
               Str(c.messages.size()) + " whole messages in them; the rest (" +
               Str(h->uncompressed_size - read) +
               " bytes, message count unknown: its Message Index is gone) is lost" +
               (h->compression.empty()
                    ? ""
                    : " (a " + h->compression + " block can only be decoded whole)"));
    }
    if (c.messages.empty()) {
      ++s_.chunks_lost;
      return;
    }
    if (c.whole) {
      ++s_.chunks_whole;
    } else {
      ++s_.chunks_partial;
    }
    s_.items.emplace_back(std::move(c));
  }

  // Schemas and channels repeated in the summary, for those whose data-section record was lost.
  // A summary whose CRC verifies also wins over a data-section copy that differs from it (those
  // records have no CRC of their own: a flipped byte there would rename a topic).
  void ReadSummaryCopies(std::size_t footer) {
    const std::uint64_t summary_start = LoadLe64(file_, footer + kRecordPrefixBytes);
    if (summary_start == 0 || summary_start >= footer) return;
    const std::size_t crc_end = footer + kRecordPrefixBytes + 8 + 8;
    std::uint32_t stored = 0;  // the Footer's summary_crc, just after its two offsets
    for (std::size_t i = 0; i < 4; ++i) {
      stored |= std::to_integer<std::uint32_t>(file_[crc_end + i]) << (8 * i);
    }
    const bool verified =
        stored != 0 &&
        Crc32(file_.subspan(static_cast<std::size_t>(summary_start),
                            crc_end - static_cast<std::size_t>(summary_start))) == stored;
    const auto adopt = [&](auto& map, auto record, std::size_t at, const char* what) {
      const auto [it, inserted] = map.try_emplace(record.id, record);
      if (!inserted && verified && !(it->second == record)) {
        s_.notes.push_back(RecoveryLoss{
            at, what,
            std::string("the data section's ") + what + " " + Str(record.id) +
                " differs from this copy in the summary, whose CRC verifies: the summary's is "
                "written"});
        it->second = std::move(record);
      }
    };
    std::size_t pos = static_cast<std::size_t>(summary_start);
    while (pos < footer) {
      const std::size_t left = footer - pos;
      if (left < kRecordPrefixBytes) return;
      const auto opcode = static_cast<Opcode>(file_[pos]);
      const std::uint64_t length = LoadLe64(file_, pos + 1);
      if (length > left - kRecordPrefixBytes) return;
      const auto content =
          file_.subspan(pos + kRecordPrefixBytes, static_cast<std::size_t>(length));
      try {
        if (opcode == Opcode::kSchema) {
          Cursor c(content, pos + kRecordPrefixBytes, "Schema record");
          Schema s;
          s.id = c.U16();
          s.name = c.String();
          s.encoding = c.String();
          const auto d = c.Bytes32();
          s.data.assign(d.begin(), d.end());
          if (s.id != 0) adopt(s_.schemas, std::move(s), pos, "Schema");
        } else if (opcode == Opcode::kChannel) {
          Cursor c(content, pos + kRecordPrefixBytes, "Channel record");
          Channel ch;
          ch.id = c.U16();
          ch.schema_id = c.U16();
          ch.topic = c.String();
          ch.message_encoding = c.String();
          ch.metadata = c.StringMap();
          adopt(s_.channels, std::move(ch), pos, "Channel");
        }
      } catch (const McapError&) {
        return;
      }
      pos += kRecordPrefixBytes + static_cast<std::size_t>(length);
    }
  }

  std::span<const std::byte> file_;
  std::size_t end_ = 0;
  Salvage s_;
  bool in_loose_ = false;
  bool header_reported_ = false;
  std::vector<std::byte> scratch_;
};

}  // namespace

std::optional<ChunkHeader> ParseChunkHeader(std::span<const std::byte> content) {
  try {
    Cursor c(content, 0, "Chunk record");
    ChunkHeader h;
    h.message_start_time = c.U64();
    h.message_end_time = c.U64();
    h.uncompressed_size = c.U64();
    h.uncompressed_crc = c.U32();
    h.compression = c.String();
    h.records_size = c.U64();
    h.records_at = c.position();
    return h;
  } catch (const McapError&) {
    return std::nullopt;
  }
}

std::optional<MessageView> ParseMessage(std::span<const std::byte> content) {
  constexpr std::size_t kFixed = 2 + 4 + 8 + 8;
  if (content.size() < kFixed) return std::nullopt;
  Cursor c(content, 0, "Message record");
  MessageView m;
  m.channel_id = c.U16();
  m.sequence = c.U32();
  m.log_time = c.U64();
  m.publish_time = c.U64();
  m.data = content.subspan(kFixed);
  return m;
}

Salvage SalvageFile(std::span<const std::byte> file) { return Scanner(file).Run(); }

}  // namespace wmr::mcap::detail
