#include "wmr/launcher/supervisor.hpp"

#include <signal.h>

#include <system_error>

#include "wmr/app/exit_code.hpp"

namespace wmr::launcher {
namespace fs = std::filesystem;

int ChildProcessHost::Start(std::size_t index, const PlannedProcess& p) {
  app::ChildOptions o;
  o.stdout_file = p.log;
  o.stderr_file = p.log;
  o.own_process_group = true;  // a Ctrl-C at the terminal reaches the launcher only
  children_.at(index) = std::make_unique<app::ChildProcess>(p.name, p.argv, o);
  return children_[index]->pid();
}

std::optional<app::ExitStatus> ChildProcessHost::Poll(std::size_t index) {
  auto& c = children_.at(index);
  return c ? c->Poll() : std::nullopt;
}

void ChildProcessHost::Signal(std::size_t index, int signal) {
  if (auto& c = children_.at(index)) c->Signal(signal);
}

bool ChildProcessHost::Exists(const fs::path& path) {
  std::error_code ec;
  return fs::exists(path, ec);  // follows the symlink: the pty slave exists
}

std::vector<std::string> ChildProcessHost::LogTail(std::size_t index, std::size_t n) {
  auto& c = children_.at(index);
  return c ? app::TailLines(c->options().stdout_file, n) : std::vector<std::string>{};
}

std::string_view ToString(End e) noexcept {
  switch (e) {
    case End::kPlantFinished:
      return "plant-finished";
    case End::kFailed:
      return "process-failed";
    case End::kWatchdog:
      return "watchdog";
    case End::kInterrupted:
      return "interrupted";
  }
  return "?";
}

Supervisor::Supervisor(const Plan& plan, ProcessHost& host, Clock::time_point start,
                       std::function<void(const std::string&)> say, bool quiet,
                       Clock::duration stop_grace)
    : plan_(plan),
      host_(host),
      say_(std::move(say)),
      quiet_(quiet),
      stop_grace_(stop_grace),
      watchdog_at_(start + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(plan.watchdog_s))),
      outcomes_(plan.processes.size()) {}

void Supervisor::Interrupt(int signal) {
  if (interrupt_ == 0) interrupt_ = signal;
}

bool Supervisor::Poll(Clock::time_point now) {
  if ((phase_ == Phase::kStarting || phase_ == Phase::kRunning) && interrupt_ != 0) {
    BeginStop(End::kInterrupted,
              "interrupted by " + app::SignalName(interrupt_) + ": stopping every process", now);
  }
  if (phase_ == Phase::kStarting) StartNext(now);
  if (phase_ == Phase::kRunning) Watch(now);
  if (phase_ == Phase::kStopping) PollStopping(now);
  return done();
}

std::string Supervisor::Meaning(const app::ExitStatus& st) const {
  return st.Describe(/*with_meaning=*/true);
}

std::string Supervisor::Tail(std::size_t i) {
  std::string out = "last lines of " + plan_.processes[i].log.string() + ":";
  const auto lines = host_.LogTail(i, kLogTailLines);
  if (lines.empty()) out += " (empty)";
  for (const auto& l : lines) out += "\n    " + l;
  return out;
}

bool Supervisor::Reap(std::size_t i) {
  ProcessOutcome& o = outcomes_[i];
  if (!o.started) return true;
  if (!o.status) o.status = host_.Poll(i);
  return o.status.has_value();
}

void Supervisor::StartNext(Clock::time_point now) {
  if (port_until_) {
    // The previous process makes the port the next one opens.
    const std::size_t k = next_ - 1;
    const PlannedProcess& p = plan_.processes[k];
    if (!host_.Exists(p.port)) {
      const bool ended = Reap(k);
      if (!ended && now < *port_until_) return;
      std::string failure = p.name + " (" + p.argv[0] + ") did not create " + p.port.string() +
                            " within " + FormatDouble(plan_.session.startup_timeout_s) +
                            " s (startup_timeout_s)";
      if (ended) failure += ": it ended with " + Meaning(*outcomes_[k].status);
      BeginStop(End::kFailed, failure + "; " + Tail(k), now);
      return;
    }
    port_until_.reset();
    if (!quiet_) say_(p.name + ": " + p.port.string() + " is there; starting the next process");
  }
  while (next_ < plan_.processes.size()) {
    const std::size_t k = next_++;
    const PlannedProcess& p = plan_.processes[k];
    int pid = 0;
    try {
      pid = host_.Start(k, p);
    } catch (const std::exception& e) {
      BeginStop(End::kFailed, e.what(), now);
      return;
    }
    outcomes_[k].started = true;
    if (!quiet_) {
      std::string cmd;
      for (const auto& a : p.argv) cmd += (cmd.empty() ? "" : " ") + a;
      say_("started " + p.name + " (pid " + std::to_string(pid) + "): " + cmd);
    }
    if (p.makes_port) {
      port_until_ = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(plan_.session.startup_timeout_s));
      return;
    }
  }
  phase_ = Phase::kRunning;
}

void Supervisor::Watch(Clock::time_point now) {
  const std::string& ender = plan_.processes[plan_.ender].component;
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (!Reap(i) || !outcomes_[i].started) continue;
    const app::ExitStatus& st = *outcomes_[i].status;
    const bool is_ender = i == plan_.ender;
    if (is_ender && st.ok()) {
      BeginStop(End::kPlantFinished, "", now);
      return;
    }
    if (is_ender || !st.ok()) {
      const PlannedProcess& p = plan_.processes[i];
      std::string failure = p.name + " (" + p.argv[0] + ") " +
                            (is_ender ? "failed" : "ended before the " + ender + " finished") +
                            ": " + Meaning(st);
      if (is_ender && plan_.session.controller.kind == "none") {
        failure += "; the controller is kind: none, so nothing answered wmr/sensor";
      }
      BeginStop(End::kFailed, failure + "; " + Tail(i), now);
      return;
    }
  }
  if (now >= watchdog_at_) {
    std::string failure = "watchdog: the session ran past its wall-clock bound of " +
                          FormatDouble(plan_.watchdog_s) + " s (startup_timeout_s + duration_s x " +
                          (plan_.session.pacing == Pacing::kLockstep ? "2" : "1.5") +
                          " + 30, or watchdog_s): stopping every process";
    for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
      if (!Reap(i)) {
        failure += "\n  " + plan_.processes[i].name + " still running; " + Tail(i);
      }
    }
    BeginStop(End::kWatchdog, failure, now);
  }
}

void Supervisor::BeginStop(End end, std::string failure, Clock::time_point now) {
  end_ = end;
  failure_ = std::move(failure);
  if (!failure_.empty()) say_(failure_);
  // Every process still running (the controller runs until told): SIGTERM to all at once.
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (!Reap(i)) host_.Signal(i, SIGTERM);
  }
  kill_at_ = now + stop_grace_;
  phase_ = Phase::kStopping;
}

void Supervisor::PollStopping(Clock::time_point now) {
  bool running = false;
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) running = !Reap(i) || running;
  if (!running) {
    phase_ = Phase::kDone;
    return;
  }
  if (kill_sent_ || now < kill_at_) return;
  kill_sent_ = true;
  const auto grace_s = std::chrono::duration_cast<std::chrono::seconds>(stop_grace_).count();
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (Reap(i)) continue;
    outcomes_[i].killed_after_grace = true;
    host_.Signal(i, SIGKILL);
    say_(plan_.processes[i].name + " did not stop within " + std::to_string(grace_s) +
         " s of SIGTERM: killed (SIGKILL)");
  }
}

}  // namespace wmr::launcher
