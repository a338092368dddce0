#pragma once

// The supervision of a run's processes, polled: Poll(now) starts the processes of the plan in
// order (waiting for a serial emulator's pty link before the next), watches them, decides how
// the run ends (the ender finished, a process failed, the watchdog, an interruption), then stops
// the rest: SIGTERM, SIGKILL after the grace. A process that dies or is stopped (SIGSTOP) is a
// fault, said at once and recorded (faults()); a dead one is restarted when its component's
// restart policy says so (on-failure, up to max_restarts, after the back-off), otherwise the run
// fails. The clock is the caller's (`now`) and the children are behind ProcessHost, so a test
// drives it with a manual clock and fake children.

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
  // The signal that stopped it (SIGSTOP, ...) as of the last Poll; 0 while it runs.
  virtual int StoppedBy(std::size_t index) = 0;
  virtual void Signal(std::size_t index, int signal) = 0;
  // Whether the path a process creates (wmr-board-sim's --pty-link) exists.
  virtual bool Exists(const std::filesystem::path& path) = 0;
  // The last `n` lines of its log.
  virtual std::vector<std::string> LogTail(std::size_t index, std::size_t n) = 0;
};

// ProcessHost on real processes (app::ChildProcess: own process group, stdout and stderr to
// the plan's log, SIGTERM from the kernel if the launcher dies: die_with_parent). Kills and reaps
// anything left when it is destroyed. Construct and use it on the main thread.
class ChildProcessHost final : public ProcessHost {
 public:
  explicit ChildProcessHost(std::size_t count) : children_(count) {}
  int Start(std::size_t index, const PlannedProcess& process) override;
  std::optional<app::ExitStatus> Poll(std::size_t index) override;
  int StoppedBy(std::size_t index) override;
  void Signal(std::size_t index, int signal) override;
  bool Exists(const std::filesystem::path& path) override;
  std::vector<std::string> LogTail(std::size_t index, std::size_t n) override;

 private:
  std::vector<std::unique_ptr<app::ChildProcess>> children_;
};

// What the launcher knows of a component it did not start (kind external), from the process's
// wmr/health: the samples it published and its health writer's liveliness.
struct ExternalStatus {
  enum class State {
    kUnseen,   // no health sample of it yet
    kAlive,    // its health arrived and its writer is alive
    kStopped,  // it published STOPPING: it ended cleanly (an exit 0)
    kFailed,   // it published FAULT (an exit 1)
    kLost,     // its health writer's liveliness was lost, or the writer went away, unannounced
  };
  State state{State::kUnseen};
  std::string detail{};  // the last health message, or how it was lost
};
// "unseen", "alive", "stopped", "failed", "lost" (summary.json processes.<p>.state).
std::string_view ToString(ExternalStatus::State state) noexcept;

// Where the supervisor asks about external components (the launcher's Collector). Called from
// the supervisor's thread; must not block.
class ExternalMonitor {
 public:
  virtual ~ExternalMonitor() = default;
  // The process that publishes wmr/health as `health_name` (Health.process).
  virtual ExternalStatus Status(const std::string& health_name) = 0;
};

enum class End { kPlantFinished, kFailed, kWatchdog, kInterrupted };
// summary.json runner.end: "plant-finished", "process-failed", "watchdog", "interrupted".
std::string_view ToString(End end) noexcept;

// What became of one planned process (its last attempt, when it was restarted).
struct ProcessOutcome {
  bool started{false};
  std::optional<app::ExitStatus> status;  // once reaped
  bool killed_after_grace{false};         // SIGKILLed: it outlived SIGTERM by the grace
  int pid{0};
  unsigned restarts{0};         // how many times it was restarted (its last attempt's number)
  std::filesystem::path log{};  // the last attempt's (PlannedProcess::log for attempt 0)
  std::filesystem::path stats_file{};  // the last attempt's
  // Kind external: when its health was first seen (session seconds), what was last known of it.
  std::optional<double> external_seen_s{};
  ExternalStatus external{};
};

// A process that died before the session ended (anything but the ender's clean exit, or a death
// while the run was being stopped), or was stopped by a signal (SIGSTOP, SIGTSTP, ...).
struct Fault {
  enum class Kind { kDied, kStopped };
  // What the launcher did: restarted it; had a restart due when the session ended first; ended
  // the session (the ender, policy never, or max_restarts used up); waited (a stopped process).
  enum class Action { kRestarted, kRestartCancelled, kEndedSession, kWaited };
  using Clock = std::chrono::steady_clock;

  Kind kind{Kind::kDied};
  std::size_t process{0};  // Plan::processes index
  unsigned attempt{0};     // the attempt that failed: 0 as first started, n its n-th restart
  int pid{0};
  app::ExitStatus status{};  // kDied: how it ended
  int stop_signal{0};        // kStopped: the signal that stopped it
  Clock::time_point at{};    // when the launcher saw it
  // The launcher's last poll that found the process running before that (its start if none):
  // the fault happened in (since, at], however late a loaded host let the launcher look.
  Clock::time_point since{};
  double session_s{0};                       // `at`, in seconds since the run's start
  std::optional<std::uint64_t> plant_cycle;  // the plant's last cycle the launcher had then
  std::filesystem::path log{};               // the failed attempt's
  std::filesystem::path stats_file{};        // the failed attempt's
  std::vector<std::size_t> running{};        // the other processes running at that moment
  Action action{Action::kEndedSession};
  std::string detail{};  // what the launcher did, in words ("restart 1 of 3 after 0.5 s", ...)
  std::optional<double> restarted_s;  // kRestarted: when, in session time
  int restarted_pid{0};
  std::optional<double> continued_s;  // kStopped: when it was seen running (or ended) again
};
std::string_view ToString(Fault::Action action) noexcept;  // "restarted", "restart-cancelled", ...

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

  // Where external components' health is seen (plans with a kind external need one; without
  // one such a component is never seen). Not owned; must outlive the supervisor.
  void WatchExternal(ExternalMonitor* monitor) { external_ = monitor; }
  // A SIGINT/SIGTERM reached the launcher: stop everything, the run ends kInterrupted.
  void Interrupt(int signal);
  // The plant's last cycle the caller knows of (the newest ground-truth seq): stamped on the
  // faults seen from the next Poll on.
  void SetPlantCycle(std::optional<std::uint64_t> cycle) { plant_cycle_ = cycle; }
  // One step; returns done().
  bool Poll(Clock::time_point now);
  // Every started process has been reaped.
  bool done() const noexcept { return phase_ == Phase::kDone; }

  End end() const noexcept { return end_; }
  const std::string& failure() const noexcept { return failure_; }  // empty: plant finished
  const std::vector<ProcessOutcome>& outcomes() const noexcept { return outcomes_; }
  const std::vector<Fault>& faults() const noexcept { return faults_; }

 private:
  enum class Phase { kStarting, kRunning, kStopping, kDone };
  void StartNext(Clock::time_point now);
  void Watch(Clock::time_point now);
  // Process i has ended (not the ender's clean exit): a fault, restarted or ending the run.
  // False when the run stops.
  bool OnDeath(std::size_t i, Clock::time_point now);
  // Every process that owns robot time (one plant, or a fleet's plants) has exited cleanly.
  bool EndersFinished() const;
  bool Restart(std::size_t i, Clock::time_point now);  // false when the run stops
  void WatchStopped(std::size_t i, Clock::time_point now);
  Fault& NewFault(Fault::Kind kind, std::size_t i, Clock::time_point now);
  std::string When(const Fault& fault) const;  // "at t=5.23 s (plant cycle 512)"
  double SessionSeconds(Clock::time_point now) const;
  void BeginStop(End end, std::string failure, Clock::time_point now);
  void PollStopping(Clock::time_point now);
  bool Reap(std::size_t i);  // polls i; true if it has ended
  std::string Tail(std::size_t i);
  std::string Meaning(const app::ExitStatus& status) const;
  // An external process's state as an exit status: nullopt while alive or unseen.
  std::optional<app::ExitStatus> PollExternal(std::size_t i);
  std::string Who(std::size_t i) const;  // "controller (pid 12, /x/wmr-controller)"

  const Plan& plan_;
  ProcessHost& host_;
  std::function<void(const std::string&)> say_;
  bool quiet_;
  Clock::duration stop_grace_;
  Clock::time_point start_;
  Clock::time_point watchdog_at_;
  Phase phase_{Phase::kStarting};
  std::size_t next_{0};                              // the next process to start
  std::optional<Clock::time_point> port_until_;      // waiting for process next_ - 1's port
  std::optional<Clock::time_point> external_until_;  // waiting for external next_ - 1's health
  ExternalMonitor* external_{nullptr};
  int interrupt_{0};
  Clock::time_point kill_at_{};
  bool kill_sent_{false};
  End end_{End::kFailed};
  std::string failure_;
  std::vector<ProcessOutcome> outcomes_;
  std::vector<Fault> faults_;
  std::optional<std::uint64_t> plant_cycle_;
  struct PendingRestart {
    Clock::time_point at;
    std::size_t fault;  // faults_ index
  };
  std::vector<std::optional<PendingRestart>> restart_;  // by process
  std::vector<std::optional<std::size_t>> stopped_;     // by process: its open kStopped fault
  std::vector<Clock::time_point> seen_running_;         // by process: Fault::since
};

}  // namespace wmr::launcher
