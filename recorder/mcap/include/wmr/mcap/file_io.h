#pragma once

// The only file I/O of wmr::mcap: a ByteSink over a POSIX file descriptor, and loading a file for
// the reader. Both report failures with std::system_error (errno and the path in what()).

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "wmr/mcap/byte_sink.h"

namespace wmr::mcap {

// Writes a file through a user-space buffer. Flush() writes the buffer out and calls fdatasync,
// so the bytes written before it survive a crash of the process or of the machine.
// Not copyable: it owns the descriptor.
class FileSink final : public ByteSink {
 public:
  // Creates or truncates `path` (mode 0644). Throws std::system_error.
  explicit FileSink(const std::filesystem::path& path);
  // Writes out what is buffered (no fdatasync) and closes; errors are swallowed, since a
  // destructor cannot report them: call Flush() first to know.
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;

  void Write(std::span<const std::byte> bytes) override;
  void Flush() override;

 private:
  void WriteOut(std::span<const std::byte> bytes);

  int fd_ = -1;
  std::string path_;
  std::vector<std::byte> buffer_;
};

// Reads a whole file into memory. Throws std::system_error.
std::vector<std::byte> LoadFile(const std::filesystem::path& path);

}  // namespace wmr::mcap
