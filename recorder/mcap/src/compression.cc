#include "compression.h"

#include <lz4frame.h>
#include <zstd.h>

#include <memory>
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

}  // namespace detail
}  // namespace wmr::mcap
