// A pseudo-terminal standing in for the board's serial port: the emulator holds the master, the
// bridge opens the slave by its path (or by a symlink to it).
#pragma once

#include <string>

namespace wmr::serial {

class Pty {
 public:
  // Opens a pty in raw mode (no echo, no line discipline) and, if link_path is not empty, points
  // the symlink link_path at its slave (atomically: a reader never sees a missing link while it
  // is replaced). Throws std::system_error.
  explicit Pty(const std::string& link_path);
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  int master_fd() const { return master_; }
  const std::string& slave_path() const { return slave_path_; }

 private:
  int master_ = -1;
  int slave_ = -1;  // kept open so that the master never sees a hang-up when the bridge closes
  std::string slave_path_;
  std::string link_path_;
};

}  // namespace wmr::serial
