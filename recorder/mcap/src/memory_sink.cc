#include "wmr/mcap/byte_sink.h"

namespace wmr::mcap {

void MemorySink::Write(std::span<const std::byte> bytes) {
  bytes_.insert(bytes_.end(), bytes.begin(), bytes.end());
}

void MemorySink::Flush() { flush_offsets_.push_back(bytes_.size()); }

}  // namespace wmr::mcap
