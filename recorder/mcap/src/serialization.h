#pragma once

// Little-endian encoding of the MCAP primitive types (internal to wmr::mcap).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/mcap/reader.h"
#include "wmr/mcap/records.h"

namespace wmr::mcap::detail {

// ---- writing: append to a byte vector ----

template <typename T>
void PutLe(std::vector<std::byte>& out, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<std::byte>((static_cast<std::uint64_t>(value) >> (8 * i)) & 0xFFU));
  }
}
inline void PutU8(std::vector<std::byte>& out, std::uint8_t v) { PutLe(out, v); }
inline void PutU16(std::vector<std::byte>& out, std::uint16_t v) { PutLe(out, v); }
inline void PutU32(std::vector<std::byte>& out, std::uint32_t v) { PutLe(out, v); }
inline void PutU64(std::vector<std::byte>& out, std::uint64_t v) { PutLe(out, v); }

// Overwrites 8 bytes at `at` with v (for length prefixes known only at the end).
inline void PatchU64(std::vector<std::byte>& out, std::size_t at, std::uint64_t v) {
  for (std::size_t i = 0; i < 8; ++i) {
    out[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFU);
  }
}
inline void PatchU32(std::vector<std::byte>& out, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) {
    out[at + i] = static_cast<std::byte>((v >> (8 * i)) & 0xFFU);
  }
}

inline void PutBytes(std::vector<std::byte>& out, std::span<const std::byte> bytes) {
  out.insert(out.end(), bytes.begin(), bytes.end());
}

// uint32 length prefix; throws std::length_error past 4 GiB.
void PutString(std::vector<std::byte>& out, std::string_view s);
void PutBytes32(std::vector<std::byte>& out, std::span<const std::byte> bytes);
void PutStringMap(std::vector<std::byte>& out, const KeyValueMap& map);
void PutU16U64Map(std::vector<std::byte>& out, const std::map<std::uint16_t, std::uint64_t>& map);

// Starts a record: writes the opcode and a length placeholder; returns where the length goes.
inline std::size_t BeginRecord(std::vector<std::byte>& out, Opcode op) {
  PutU8(out, static_cast<std::uint8_t>(op));
  const std::size_t at = out.size();
  PutU64(out, 0);
  return at;
}
inline void EndRecord(std::vector<std::byte>& out, std::size_t length_at) {
  PatchU64(out, length_at, out.size() - length_at - 8);
}

// The spec's name of a record type ("Chunk", "Message Index", ...; "opcode 0x1F" if unknown).
std::string RecordName(std::uint8_t opcode);

// Little-endian uint64 at `at` (the caller checked the bounds).
inline std::uint64_t LoadLe64(std::span<const std::byte> b, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    v |= static_cast<std::uint64_t>(b[at + i]) << (8 * i);
  }
  return v;
}

// "0x1234ABCD"
std::string Hex32(std::uint32_t value);

// ---- reading: a bounds-checked cursor over a span ----

// Every read checks the remaining length first and throws McapError naming `what_` and the
// absolute file offset, so a malformed record can never make the reader leave its span.
class Cursor {
 public:
  Cursor(std::span<const std::byte> bytes, std::uint64_t base_offset, std::string_view what)
      : bytes_(bytes), base_(base_offset), what_(what) {}

  std::size_t remaining() const noexcept { return bytes_.size() - pos_; }
  std::size_t position() const noexcept { return pos_; }
  std::uint64_t offset() const noexcept { return base_ + pos_; }
  bool empty() const noexcept { return pos_ == bytes_.size(); }

  std::uint8_t U8() { return static_cast<std::uint8_t>(Le(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Le(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Le(4)); }
  std::uint64_t U64() { return Le(8); }
  std::span<const std::byte> Bytes(std::uint64_t n);
  std::string String();
  std::span<const std::byte> Bytes32() { return Bytes(U32()); }
  KeyValueMap StringMap();
  std::map<std::uint16_t, std::uint64_t> U16U64Map();
  [[noreturn]] void Fail(std::string_view problem) const;

 private:
  std::uint64_t Le(std::size_t n);

  std::span<const std::byte> bytes_;
  std::size_t pos_ = 0;
  std::uint64_t base_;
  std::string_view what_;
};

}  // namespace wmr::mcap::detail
