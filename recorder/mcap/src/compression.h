#pragma once

// Chunk compression (internal to wmr::mcap): zstd frames and LZ4 frames, as the MCAP spec's
// "zstd" and "lz4" name them.

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "wmr/mcap/records.h"

namespace wmr::mcap::detail {

// Replaces `out` with the compressed `in`. Compression::kNone copies. Throws std::runtime_error
// if the library fails (it does not for valid input).
void Compress(Compression compression, int zstd_level, std::span<const std::byte> in,
              std::vector<std::byte>& out);

// Replaces `out` with exactly `uncompressed_size` bytes decompressed from `in`, which must be one
// complete frame of `compression` ("", "zstd" or "lz4"). Throws McapError (naming the chunk at
// `chunk_offset`) for an unknown compression, a corrupt frame or a size mismatch.
void Decompress(std::string_view compression, std::span<const std::byte> in,
                std::size_t uncompressed_size, std::uint64_t chunk_offset,
                std::vector<std::byte>& out);

// Decompresses as much of `in` as can be decoded: `in` may be a frame of `compression` cut anywhere
// (a recorder killed mid-write). Replaces `out` with the bytes of every block that is whole in
// `in`, at most `max_bytes` of them, and returns true only when the frame's end was reached. A
// corrupt block ends the output early (everything before it is kept). Output grows as it is
// decoded, so a corrupted size field does not make it allocate. An unknown compression gives
// nothing.
bool DecompressPrefix(std::string_view compression, std::span<const std::byte> in,
                      std::size_t max_bytes, std::vector<std::byte>& out);

}  // namespace wmr::mcap::detail
