#include "pty.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <system_error>

namespace wmr::serial {
namespace {

[[noreturn]] void Throw(const char* what) {
  throw std::system_error(errno, std::generic_category(), what);
}

}  // namespace

Pty::Pty(const std::string& link_path) : link_path_(link_path) {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master_ < 0) Throw("posix_openpt");
  if (grantpt(master_) != 0 || unlockpt(master_) != 0) Throw("grantpt/unlockpt");
  const char* name = ptsname(master_);
  if (name == nullptr) Throw("ptsname");
  slave_path_ = name;
  slave_ = open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave_ < 0) Throw("open pty slave");
  termios t{};
  if (tcgetattr(slave_, &t) != 0) Throw("tcgetattr");
  cfmakeraw(&t);
  cfsetispeed(&t, B115200);
  cfsetospeed(&t, B115200);
  if (tcsetattr(slave_, TCSANOW, &t) != 0) Throw("tcsetattr");
  const int flags = fcntl(master_, F_GETFL);
  if (flags < 0 || fcntl(master_, F_SETFL, flags | O_NONBLOCK) != 0) Throw("fcntl O_NONBLOCK");
  if (!link_path_.empty()) {
    const std::string tmp = link_path_ + ".tmp";
    unlink(tmp.c_str());
    if (symlink(slave_path_.c_str(), tmp.c_str()) != 0) Throw("symlink");
    if (rename(tmp.c_str(), link_path_.c_str()) != 0) Throw("rename symlink");
  }
}

Pty::~Pty() {
  if (!link_path_.empty()) {
    // Remove the link only if it still names our slave (a successor may have replaced it).
    char target[256];
    const ssize_t n = readlink(link_path_.c_str(), target, sizeof target - 1);
    if (n > 0) {
      target[n] = '\0';
      if (slave_path_ == target) unlink(link_path_.c_str());
    }
  }
  if (slave_ >= 0) close(slave_);
  if (master_ >= 0) close(master_);
}

}  // namespace wmr::serial
