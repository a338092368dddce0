#include "serialization.h"

#include <cstdio>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace wmr::mcap::detail {
namespace {

std::uint32_t Length32(std::size_t n, std::string_view what) {
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error(std::string(what) + " longer than 4 GiB cannot be written to MCAP");
  }
  return static_cast<std::uint32_t>(n);
}

}  // namespace

void PutString(std::vector<std::byte>& out, std::string_view s) {
  PutU32(out, Length32(s.size(), "string"));
  PutBytes(out, AsBytes(s));
}

void PutBytes32(std::vector<std::byte>& out, std::span<const std::byte> bytes) {
  PutU32(out, Length32(bytes.size(), "byte field"));
  PutBytes(out, bytes);
}

void PutStringMap(std::vector<std::byte>& out, const KeyValueMap& map) {
  const std::size_t at = out.size();
  PutU32(out, 0);
  for (const auto& [key, value] : map) {
    PutString(out, key);
    PutString(out, value);
  }
  PatchU32(out, at, Length32(out.size() - at - 4, "map"));
}

void PutU16U64Map(std::vector<std::byte>& out, const std::map<std::uint16_t, std::uint64_t>& map) {
  PutU32(out, Length32(map.size() * 10, "map"));
  for (const auto& [key, value] : map) {
    PutU16(out, key);
    PutU64(out, value);
  }
}

std::string RecordName(std::uint8_t opcode) {
  static constexpr const char* kNames[] = {
      "invalid",          "Header",     "Footer",        "Schema",         "Channel",
      "Message",          "Chunk",      "Message Index", "Chunk Index",    "Attachment",
      "Attachment Index", "Statistics", "Metadata",      "Metadata Index", "Summary Offset",
      "Data End"};
  if (opcode < std::size(kNames)) {
    return kNames[opcode];
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "opcode 0x%02X", opcode);
  return buf;
}

std::string Hex32(std::uint32_t value) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", value);
  return buf;
}

void Cursor::Fail(std::string_view problem) const {
  throw McapError("malformed " + std::string(what_) + " at byte " + std::to_string(offset()) +
                  ": " + std::string(problem));
}

std::uint64_t Cursor::Le(std::size_t n) {
  if (remaining() < n) {
    Fail("needs " + std::to_string(n) + " more bytes, record has " + std::to_string(remaining()));
  }
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v |= static_cast<std::uint64_t>(bytes_[pos_ + i]) << (8 * i);
  }
  pos_ += n;
  return v;
}

std::span<const std::byte> Cursor::Bytes(std::uint64_t n) {
  if (remaining() < n) {
    Fail("field of " + std::to_string(n) + " bytes, record has " + std::to_string(remaining()));
  }
  const auto out = bytes_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return out;
}

std::string Cursor::String() {
  const auto b = Bytes32();
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

KeyValueMap Cursor::StringMap() {
  const std::uint32_t length = U32();
  const std::uint64_t at = offset();
  Cursor inner(Bytes(length), at, what_);
  KeyValueMap map;
  while (!inner.empty()) {
    std::string key = inner.String();
    std::string value = inner.String();
    map.insert_or_assign(std::move(key), std::move(value));
  }
  return map;
}

std::map<std::uint16_t, std::uint64_t> Cursor::U16U64Map() {
  const std::uint32_t length = U32();
  const std::uint64_t at = offset();
  Cursor inner(Bytes(length), at, what_);
  std::map<std::uint16_t, std::uint64_t> map;
  while (!inner.empty()) {
    const std::uint16_t key = inner.U16();
    map.insert_or_assign(key, inner.U64());
  }
  return map;
}

}  // namespace wmr::mcap::detail
