#pragma once

// The supervision of a run's processes, polled: Poll(now) starts the processes of the plan in
// order (waiting for a serial emulator's pty link before the next), watches them, decides how
// the run ends (the ender finished, a process failed, the watchdog, an interruption), then stops
// the rest: SIGTERM, SIGKILL after the grace. The clock is the caller's (`now`) and the children
// are behind ProcessHost, so a test drives it with a manual clock and fake children.

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/app/child_process.hpp"
#include "wmr/launcher/plan.hpp"

namespace wmr::launcher {

// The processes of a run, by their index in Plan::processes.
class ProcessHost {
 public:
  virtual ~ProcessHost() = default;
  // Starts process `index` of the plan; returns its pid. Throws std::runtime_error.
  virtual int Start(std::size_t index, const PlannedProcess& process) = 0;
  // Its status once it has ended (reaped); nullopt while it runs.
  virtual std::optional<app::ExitStatus> Poll(std::size_t index) = 0;
  virtual void Signal(std::size_t index, int signal) = 0;
  // Whether the path a process creates (wmr-board-sim's --pty-link) exists.
  virtual bool Exists(const std::filesystem::path& path) = 0;
  // The last `n` lines of its log.
  virtual std::vector<std::string> LogTail(std::size_t index, std::size_t n) = 0;
};

// ProcessHost on real processes (app::ChildProcess: own process group, stdout and stderr to
// the plan's log). Kills and reaps anything left when it is destroyed.
class ChildProcessHost final : public ProcessHost {
 public:
  explicit ChildProcessHost(std::size_t count) : children_(count) {}
  int Start(std::size_t index, const PlannedProcess& process) override;
  std::optional<app::ExitStatus> Poll(std::size_t index) override;
  void Signal(std::size_t index, int signal) override;
  bool Exists(const std::filesystem::path& path) override;
  std::vector<std::string> LogTail(std::size_t index, std::size_t n) override;

 private:
  std::vector<std::unique_ptr<app::ChildProcess>> children_;
};

enum class End { kPlantFinished, kFailed, kWatchdog, kInterrupted };
// summary.json runner.end: "plant-finished", "process-failed", "watchdog", "interrupted".
std::string_view ToString(End end) noexcept;

// What became of one planned process.
struct ProcessOutcome {
  bool started{false};
  std::optional<app::ExitStatus> status;  // once reaped
  bool killed_after_grace{false};         // SIGKILLed: it outlived SIGTERM by the grace
};

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::seconds kStopGrace{3};  // SIGTERM -> SIGKILL
  static constexpr std::size_t kLogTailLines = 5;

  // `start`: when the run began (the watchdog counts from it). `say` gets the console lines
  // (without the "wmr-hil: " prefix); with `quiet` only failures.
  Supervisor(const Plan& plan, ProcessHost& host, Clock::time_point start,
             std::function<void(const std::string&)> say, bool quiet,
             Clock::duration stop_grace = kStopGrace);

  // A SIGINT/SIGTERM reached the launcher: stop everything, the run ends kInterrupted.
  void Interrupt(int signal);
  // One step; returns done().
  bool Poll(Clock::time_point now);
  // Every started process has been reaped.
  bool done() const noexcept { return phase_ == Phase::kDone; }

  End end() const noexcept { return end_; }
  const std::string& failure() const noexcept { return failure_; }  // empty: plant finished
  const std::vector<ProcessOutcome>& outcomes() const noexcept { return outcomes_; }

 private:
  enum class Phase { kStarting, kRunning, kStopping, kDone };
  void StartNext(Clock::time_point now);
  void Watch(Clock::time_point now);
  void BeginStop(End end, std::string failure, Clock::time_point now);
  void PollStopping(Clock::time_point now);
  bool Reap(std::size_t i);  // polls i; true if it has ended
  std::string Tail(std::size_t i);
  std::string Meaning(const app::ExitStatus& status) const;

  const Plan& plan_;
  ProcessHost& host_;
  std::function<void(const std::string&)> say_;
  bool quiet_;
  Clock::duration stop_grace_;
  Clock::time_point watchdog_at_;
  Phase phase_{Phase::kStarting};
  std::size_t next_{0};                          // the next process to start
  std::optional<Clock::time_point> port_until_;  // waiting for process next_ - 1's port
  int interrupt_{0};
  Clock::time_point kill_at_{};
  bool kill_sent_{false};
  End end_{End::kFailed};
  std::string failure_;
  std::vector<ProcessOutcome> outcomes_;
};

}  // namespace wmr::launcher
