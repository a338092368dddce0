#pragma once

// A child process: started with fork + exec (an exec failure, e.g. a missing executable, is
// reported by the constructor, not by a child exiting 127), optionally in its own process group
// (a Ctrl-C at the terminal then reaches the parent only, and a signal to the group reaches
// anything the child started), stdin from /dev/null, stdout and stderr to files or inherited,
// with default signal dispositions and an empty signal mask whatever the parent set. Set-up code:
// the constructor throws; Poll, Signal are cheap and never throw.
//
// die_with_parent: the kernel sends the child SIGTERM when the parent dies, however it dies
// (SIGKILL, a crash, a CI timeout), so no child outlives its parent as an orphan. The kernel ties
// this to the *thread* that forked (PR_SET_PDEATHSIG fires when that thread ends), so construct
// such a ChildProcess on a thread that lives as long as the process (the main thread). A parent
// that died between the fork and the prctl is caught by the child (its parent is no longer the
// pid that forked it): it exits 1 before exec. The child's SIGTERM handler does the rest: every
// component of the project stops cleanly on SIGTERM (the robot stopped, files finished). Such a
// child also gets WMR_PARENT_PID (kParentPidVariable), so it can tell that its parent died
// (ParentDied) and skip the waits meant for its parent's readers (StopAckWait).

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace wmr::app {

// How a child ended.
struct ExitStatus {
  bool signaled{false};
  int code{0};  // exit code (signaled false) or signal number (signaled true)
  bool ok() const noexcept { return !signaled && code == 0; }
  // The shell's $?: the exit code, or 128 + the signal number.
  int ShellCode() const noexcept { return signaled ? 128 + code : code; }
  // "exit code 3 (a peer never appeared within the startup timeout)", "exit code 9",
  // "signal SIGKILL"; with_meaning false: without the parenthesis.
  std::string Describe(bool with_meaning = false) const;
};
// "SIGTERM" (or "signal 77" for a number without a name).
std::string SignalName(int signal);

struct ChildOptions {
  // Where stdout and stderr go (truncated first); empty: inherited from the parent. The same
  // path for both: one file, both streams interleaved.
  std::filesystem::path stdout_file{};
  std::filesystem::path stderr_file{};
  bool own_process_group{true};  // Signal() then reaches the whole group
  bool search_path{false};       // argv[0] without a '/' is looked up in PATH
  bool die_with_parent{false};   // SIGTERM to the child when the parent dies (PR_SET_PDEATHSIG)
  std::vector<std::string> unset_env{};                        // removed from the environment
  std::vector<std::pair<std::string, std::string>> set_env{};  // set (after unset_env)
};

// A child started with die_with_parent finds its parent's pid in this environment variable.
inline constexpr const char* kParentPidVariable = "WMR_PARENT_PID";

// In a process started with die_with_parent: true once the parent that started it has died
// (WMR_PARENT_PID is set and getppid() is no longer that pid). False in a process started any
// other way (by hand, by a service manager), and in the parent.
bool ParentDied() noexcept;
// ParentDied's rule: `variable` (WMR_PARENT_PID's value, or null) names a pid > 1 that is not
// `parent_now` (getppid()).
bool ParentDied(const char* variable, pid_t parent_now) noexcept;

// How long a stopping process waits for its readers to acknowledge its last samples: `wanted`, or
// nothing once its launcher has died. Then every process of the session was sent SIGTERM at the
// same moment, the launcher's readers are gone (they would be waited for until their lease
// expires) and the recorder is finishing its file: a wait only delays the stop past the bound of
// launcher/README.md ("Faults and restarts": no component outlives its launcher by more than a
// second or two).
std::chrono::milliseconds StopAckWait(std::chrono::milliseconds wanted) noexcept;

class ChildProcess {
 public:
  // Starts argv[0] with argv. Throws std::invalid_argument for an empty argv, std::runtime_error
  // naming the program if a file cannot be opened or the program cannot be executed.
  ChildProcess(std::string name, std::vector<std::string> argv, ChildOptions options = {});
  // Kills (SIGKILL) and reaps a child still running: a ChildProcess never leaks one.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const noexcept { return name_; }
  const std::vector<std::string>& argv() const noexcept { return argv_; }
  const ChildOptions& options() const noexcept { return options_; }
  pid_t pid() const noexcept { return pid_; }

  // Reaps the child if it has ended (non-blocking); the status once it has. Also notes whether it
  // is stopped (SIGSTOP, SIGTSTP, ...: stopped_by()) or was continued since.
  const std::optional<ExitStatus>& Poll();
  // The signal that stopped the child, as of the last Poll(); 0 while it runs (or once ended).
  int stopped_by() const noexcept { return stopped_by_; }
  bool running() { return !Poll().has_value(); }
  const std::optional<ExitStatus>& status() const noexcept { return status_; }
  // Polls until the child ends or `timeout` passes; the status if it ended.
  std::optional<ExitStatus> Wait(std::chrono::milliseconds timeout);

  // Sends `signal` to the child (its group when it has one); a no-op once reaped.
  void Signal(int signal);
  // SIGTERM, then SIGKILL if it is still running after `grace`; blocks until it is reaped.
  ExitStatus Stop(std::chrono::milliseconds grace);
  // Whether Stop or StopAll had to SIGKILL it.
  bool killed_after_grace() const noexcept { return killed_; }

 private:
  friend void StopAll(std::span<ChildProcess* const> children, std::chrono::milliseconds grace);
  std::string name_;
  std::vector<std::string> argv_;
  ChildOptions options_;
  pid_t pid_{-1};
  std::optional<ExitStatus> status_;
  int stopped_by_{0};
  bool killed_{false};
};

// SIGTERM to every running child at once, then SIGKILL to those still running after `grace`.
// Reaps them all.
void StopAll(std::span<ChildProcess* const> children, std::chrono::milliseconds grace);

// The last `n` lines of a text file (fewer if it is shorter; empty if it cannot be read).
std::vector<std::string> TailLines(const std::filesystem::path& file, std::size_t n);

}  // namespace wmr::app
