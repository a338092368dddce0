#pragma once

// Child processes of a session: started with posix_spawn, each in its own process group (so a
// Ctrl-C at the terminal reaches the launcher only, and a signal to the group reaches anything
// the child started), stdout and stderr to a log file (truncated first), stdin from /dev/null.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace wmr::launcher {

// How a child ended.
struct ExitStatus {
  bool signaled{false};
  int code{0};  // exit code (signaled false) or signal number (signaled true)
  bool ok() const noexcept { return !signaled && code == 0; }
  std::string Describe() const;  // "exit code 3" or "signal SIGKILL"
};
std::string SignalName(int signal);

class ChildProcess {
 public:
  // Starts argv[0] (a path) with argv. Throws std::runtime_error if the log cannot be opened or
  // the program cannot be started (posix_spawn reports exec failures).
  ChildProcess(std::string name, std::vector<std::string> argv, const std::filesystem::path& log);
  // Kills (SIGKILL to the group) and reaps a child still running: a ChildProcess never leaks one.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const noexcept { return name_; }
  const std::vector<std::string>& argv() const noexcept { return argv_; }
  const std::filesystem::path& log() const noexcept { return log_; }
  pid_t pid() const noexcept { return pid_; }

  // Reaps the child if it has ended (non-blocking); the status once it has.
  const std::optional<ExitStatus>& Poll();
  bool running() { return !Poll().has_value(); }
  const std::optional<ExitStatus>& status() const noexcept { return status_; }

  // Sends `signal` to the child's process group (no-op once reaped).
  void Signal(int signal);
  // SIGTERM, then SIGKILL if it is still running after `grace`. Returns true if it had to be
  // killed. Blocks until the child is reaped.
  bool Stop(std::chrono::milliseconds grace);
  bool killed_after_grace() const noexcept { return killed_; }

 private:
  friend void StopAll(std::vector<ChildProcess*> children, std::chrono::milliseconds grace);
  std::string name_;
  std::vector<std::string> argv_;
  std::filesystem::path log_;
  pid_t pid_{-1};
  std::optional<ExitStatus> status_;
  bool killed_{false};
};

// Stops every running child: SIGTERM to all at once, then SIGKILL to those still running after
// `grace`. Reaps them all.
void StopAll(std::vector<ChildProcess*> children, std::chrono::milliseconds grace);

// The last `n` lines of a text file (fewer if it is shorter; empty if it cannot be read).
std::vector<std::string> TailLines(const std::filesystem::path& file, std::size_t n);

}  // namespace wmr::launcher
