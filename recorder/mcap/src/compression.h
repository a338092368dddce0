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

}  // namespace wmr::mcap::detail
