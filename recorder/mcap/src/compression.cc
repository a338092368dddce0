#include "compression.h"

#include <lz4frame.h>
#include <zstd.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "wmr/mcap/reader.h"

namespace wmr::mcap {

std::string_view CompressionName(Compression compression) noexcept {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "";
}

namespace detail {
namespace {

[[noreturn]] void ChunkError(std::uint64_t chunk_offset, const std::string& problem) {
  throw McapError("chunk at byte " + std::to_string(chunk_offset) + ": " + problem);
}

struct ZstdDecompressionContextDeleter {
  void operator()(ZSTD_DCtx* ctx) const noexcept { ZSTD_freeDCtx(ctx); }
};

// One decompression context per thread, reused: creating one per chunk costs more than
// decompressing a small chunk.
ZSTD_DCtx* ThreadZstdContext() {
  thread_local std::unique_ptr<ZSTD_DCtx, ZstdDecompressionContextDeleter> ctx(ZSTD_createDCtx());
  if (!ctx) {
    throw std::bad_alloc();
  }
  return ctx.get();
}

struct Lz4DecompressionContextDeleter {
  void operator()(LZ4F_dctx* ctx) const noexcept { LZ4F_freeDecompressionContext(ctx); }
};

// The most bytes the zstd frames in `in` can decompress to, read from their block headers (RFC
// 8878, 3.1.1): a raw or RLE block makes its stated size, a compressed block at most 128 KiB, a
// skippable frame nothing. Empty if the frames do not parse. A pass over headers only: it lets a
// chunk be refused before its declared size is allocated, since a frame header can claim up to the
// reader's limit from a few bytes (a 2 KB file made the reader allocate 512 MiB).
std::optional<std::uint64_t> ZstdOutputBound(std::span<const std::byte> in) {
  constexpr std::uint64_t kMaxBlock = 128 * 1024;
  const auto byte = [&](std::size_t i) { return std::to_integer<std::uint32_t>(in[i]); };
  const auto le32 = [&](std::size_t i) {
    return byte(i) | byte(i + 1) << 8 | byte(i + 2) << 16 | byte(i + 3) << 24;
  };
  std::uint64_t bound = 0;
  std::size_t pos = 0;
  while (pos < in.size()) {
    if (in.size() - pos < 8) return std::nullopt;
    const std::uint32_t magic = le32(pos);
    if ((magic & 0xFFFFFFF0U) == 0x184D2A50U) {  // skippable frame: magic, size, data
      const std::uint64_t size = le32(pos + 4);
      if (size > in.size() - pos - 8) return std::nullopt;
      pos += 8 + static_cast<std::size_t>(size);
      continue;
    }
    if (magic != 0xFD2FB528U) return std::nullopt;
    const std::uint32_t descriptor = byte(pos + 4);
    const bool single_segment = (descriptor & 0x20U) != 0;
    constexpr std::size_t kDictionaryIdBytes[] = {0, 1, 2, 4};
    constexpr std::size_t kContentSizeBytes[] = {0, 2, 4, 8};
    const std::size_t fcs_flag = descriptor >> 6;
    const std::size_t header = 4 + 1 + (single_segment ? 0 : 1) +
                               kDictionaryIdBytes[descriptor & 3U] +
                               (fcs_flag == 0 && single_segment ? 1 : kContentSizeBytes[fcs_flag]);
    pos += header;
    for (bool last = false; !last;) {
      if (pos + 3 > in.size()) return std::nullopt;
      const std::uint32_t block = byte(pos) | byte(pos + 1) << 8 | byte(pos + 2) << 16;
      last = (block & 1U) != 0;
      const std::uint32_t type = (block >> 1) & 3U;
      const std::uint64_t size = block >> 3;
      pos += 3;
      const std::uint64_t stored = type == 1 ? 1 : type == 2 || type == 0 ? size : 0;
      if (type == 3 || stored > in.size() - pos) return std::nullopt;  // reserved, or cut off
      bound += type == 2 ? kMaxBlock : size;
      pos += static_cast<std::size_t>(stored);
    }
    if ((descriptor & 0x04U) != 0) pos += 4;  // content checksum
    if (pos > in.size()) return std::nullopt;
  }
  return bound;
}

}  // namespace

void Compress(Compression compression, int zstd_level, std::span<const std::byte> in,
              std::vector<std::byte>& out) {
  switch (compression) {
    case Compression::kNone:
      out.assign(in.begin(), in.end());
      return;
    case Compression::kZstd: {
      out.resize(ZSTD_compressBound(in.size()));
      // One-shot compression records the content size in the frame header.
      const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), zstd_level);
      if (ZSTD_isError(n)) {
        throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      }
      out.resize(n);
      return;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = in.size();
      prefs.frameInfo.contentChecksumFlag = LZ4F_noContentChecksum;  // the chunk CRC covers it
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      const std::size_t n =
          LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) {
        throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      }
      out.resize(n);
      return;
    }
  }
  throw std::invalid_argument("unknown Compression value");
}

void Decompress(std::string_view compression, std::span<const std::byte> in,
                std::size_t uncompressed_size, std::uint64_t chunk_offset,
                std::vector<std::byte>& out) {
  if (compression.empty()) {
    if (in.size() != uncompressed_size) {
      ChunkError(chunk_offset, "uncompressed chunk holds " + std::to_string(in.size()) +
                                   " bytes but declares " + std::to_string(uncompressed_size));
    }
    out.assign(in.begin(), in.end());
    return;
  }
  if (compression == "zstd") {
    // Check the frame's own size before allocating what a corrupted field might claim.
    const unsigned long long frame_size = ZSTD_getFrameContentSize(in.data(), in.size());
    if (frame_size == ZSTD_CONTENTSIZE_ERROR) {
      ChunkError(chunk_offset, "records are not a zstd frame");
    }
    if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size != uncompressed_size) {
      ChunkError(chunk_offset, "zstd frame holds " + std::to_string(frame_size) +
                                   " bytes but the chunk declares " +
                                   std::to_string(uncompressed_size));
    }
    const std::optional<std::uint64_t> bound = ZstdOutputBound(in);
    if (!bound) ChunkError(chunk_offset, "records are not complete zstd frames");
    if (uncompressed_size > *bound) {
      ChunkError(chunk_offset, "the chunk declares " + std::to_string(uncompressed_size) +
                                   " bytes, its zstd blocks make at most " +
                                   std::to_string(*bound));
    }
    out.resize(uncompressed_size);
    const std::size_t n =
        ZSTD_decompressDCtx(ThreadZstdContext(), out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) {
      ChunkError(chunk_offset, std::string("zstd: ") + ZSTD_getErrorName(n));
    }
    if (n != uncompressed_size) {
      ChunkError(chunk_offset, "zstd frame decompressed to " + std::to_string(n) +
                                   " bytes, chunk declares " + std::to_string(uncompressed_size));
    }
    return;
  }
  if (compression == "lz4") {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
      throw std::bad_alloc();
    }
    std::unique_ptr<LZ4F_dctx, Lz4DecompressionContextDeleter> ctx(raw);
    out.resize(uncompressed_size);
    std::size_t in_pos = 0;
    std::size_t out_pos = 0;
    std::size_t hint = 1;
    while (hint != 0) {
      std::size_t in_n = in.size() - in_pos;
      std::size_t out_n = out.size() - out_pos;
      if (in_n == 0) {
        ChunkError(chunk_offset, "lz4 frame ends early");
      }
      hint = LZ4F_decompress(ctx.get(), out.data() + out_pos, &out_n, in.data() + in_pos, &in_n,
                             nullptr);
      if (LZ4F_isError(hint)) {
        ChunkError(chunk_offset, std::string("lz4: ") + LZ4F_getErrorName(hint));
      }
      if (in_n == 0 && out_n == 0 && hint != 0) {
        // No progress: the output is full but the frame holds more.
        ChunkError(chunk_offset, "lz4 frame holds more than the declared " +
                                     std::to_string(uncompressed_size) + " bytes");
      }
      in_pos += in_n;
      out_pos += out_n;
    }
    if (out_pos != uncompressed_size || in_pos != in.size()) {
      ChunkError(chunk_offset, "lz4 frame decompressed to " + std::to_string(out_pos) +
                                   " bytes from " + std::to_string(in_pos) + " of " +
                                   std::to_string(in.size()) + ", chunk declares " +
                                   std::to_string(uncompressed_size));
    }
    return;
  }
  ChunkError(chunk_offset, "unsupported compression \"" + std::string(compression) + "\"");
}

bool DecompressPrefix(std::string_view compression, std::span<const std::byte> in,
                      std::size_t max_bytes, std::vector<std::byte>& out) {
  constexpr std::size_t kStep = 128 * 1024;
  out.clear();
  if (compression.empty()) {
    const std::size_t n = std::min(in.size(), max_bytes);
    out.assign(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(n));
    return n == in.size();
  }
  // Grows `out` by one step (never past max_bytes); false when it is already full.
  std::size_t produced = 0;
  const auto grow = [&]() {
    if (out.size() >= max_bytes) return false;
    out.resize(std::min(max_bytes, out.size() + kStep));
    return true;
  };
  bool finished = false;
  if (compression == "zstd") {
    ZSTD_DCtx* ctx = ThreadZstdContext();
    ZSTD_DCtx_reset(ctx, ZSTD_reset_session_only);
    ZSTD_inBuffer input{in.data(), in.size(), 0};
    while (true) {
      if (produced == out.size() && !grow()) break;
      ZSTD_outBuffer output{out.data(), out.size(), produced};
      const std::size_t taken = input.pos;
      const std::size_t hint = ZSTD_decompressStream(ctx, &output, &input);
      const bool progress = output.pos > produced || input.pos > taken;
      produced = output.pos;
      if (ZSTD_isError(hint)) break;
      if (hint == 0) {
        finished = true;
        break;
      }
      // Nothing taken, nothing made, room left: this prefix holds no more whole block.
      if (!progress && produced < out.size()) break;
    }
  } else if (compression == "lz4") {
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
      throw std::bad_alloc();
    }
    std::unique_ptr<LZ4F_dctx, Lz4DecompressionContextDeleter> ctx(raw);
    std::size_t in_pos = 0;
    while (true) {
      if (produced == out.size() && !grow()) break;
      std::size_t in_n = in.size() - in_pos;
      std::size_t out_n = out.size() - produced;
      const std::size_t hint = LZ4F_decompress(ctx.get(), out.data() + produced, &out_n,
                                               in.data() + in_pos, &in_n, nullptr);
      if (LZ4F_isError(hint)) break;
      in_pos += in_n;
      produced += out_n;
      if (hint == 0) {
        finished = true;
        break;
      }
      if (in_n == 0 && out_n == 0 && produced < out.size()) break;
    }
  }
  out.resize(produced);
  return finished;
}

}  // namespace detail
}  // namespace wmr::mcap
