#include "wmr/mcap/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <system_error>

namespace wmr::mcap {
namespace {

// Writes are gathered up to this many bytes before a write(2).
constexpr std::size_t kBufferBytes = std::size_t{256} << 10;

[[noreturn]] void ThrowErrno(const char* call, const std::string& path) {
  throw std::system_error(errno, std::generic_category(), std::string(call) + " " + path);
}

}  // namespace

FileSink::FileSink(const std::filesystem::path& path) : path_(path.string()) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    ThrowErrno("open", path_);
  }
  buffer_.reserve(kBufferBytes);
}

FileSink::~FileSink() {
  try {
    WriteOut(buffer_);
  } catch (...) {
    // Reported by Flush() to callers that ask; a destructor has no one to tell.
  }
  ::close(fd_);
}

void FileSink::Write(std::span<const std::byte> bytes) {
  if (buffer_.size() + bytes.size() > kBufferBytes) {
    WriteOut(buffer_);
    buffer_.clear();
  }
  if (bytes.size() >= kBufferBytes) {
    WriteOut(bytes);  // large chunks go straight through, without a copy
  } else {
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  }
}

void FileSink::Flush() {
  WriteOut(buffer_);
  buffer_.clear();
  if (::fdatasync(fd_) != 0) {
    ThrowErrno("fdatasync", path_);
  }
}

void FileSink::WriteOut(std::span<const std::byte> bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      ThrowErrno("write", path_);
    }
    bytes = bytes.subspan(static_cast<std::size_t>(n));
  }
}

std::vector<std::byte> LoadFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    ThrowErrno("open", name);
  }
  std::vector<std::byte> bytes;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) {
    bytes.reserve(static_cast<std::size_t>(st.st_size));
  }
  std::byte block[64 * 1024];
  for (;;) {
    const ssize_t n = ::read(fd, block, sizeof block);
    if (n < 0) {
      if (errno == EINTR) {
        continue;
      }
      const int saved = errno;
      ::close(fd);
      errno = saved;
      ThrowErrno("read", name);
    }
    if (n == 0) {
      break;
    }
    bytes.insert(bytes.end(), block, block + n);
  }
  ::close(fd);
  return bytes;
}

}  // namespace wmr::mcap
