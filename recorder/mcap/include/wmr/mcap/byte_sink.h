#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace wmr::mcap {

// Where an McapWriter puts its bytes, in order. Write may buffer; Flush must make everything
// written so far durable (for a file: on the storage device), so that a process killed after
// Flush returns leaves those bytes readable. Implementations report failures by throwing
// (std::system_error for I/O).
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void Write(std::span<const std::byte> bytes) = 0;
  virtual void Flush() = 0;
};

// Keeps every byte in memory, and where each Flush happened: the prefix up to a flush offset is
// what a crash right after that flush would leave on disk. For tests and in-memory tools.
class MemorySink final : public ByteSink {
 public:
  void Write(std::span<const std::byte> bytes) override;
  void Flush() override;

  const std::vector<std::byte>& bytes() const noexcept { return bytes_; }
  // Size of bytes() at each Flush, in call order.
  const std::vector<std::size_t>& flush_offsets() const noexcept { return flush_offsets_; }

 private:
  std::vector<std::byte> bytes_;
  std::vector<std::size_t> flush_offsets_;
};

}  // namespace wmr::mcap
