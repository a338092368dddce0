#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace wmr::mcap {

// CRC-32 as used by MCAP, zlib and Ethernet: reflected polynomial 0xEDB88320, initial value and
// final XOR 0xFFFFFFFF. Pure, real-time safe (no allocation).
//
// Crc32Extend continues a CRC: Crc32Extend(Crc32(a), b) == Crc32(a ++ b), and
// Crc32Extend(0, b) == Crc32(b), so a running CRC over a stream starts from 0.
std::uint32_t Crc32Extend(std::uint32_t crc, std::span<const std::byte> bytes) noexcept;

inline std::uint32_t Crc32(std::span<const std::byte> bytes) noexcept {
  return Crc32Extend(0, bytes);
}

}  // namespace wmr::mcap
