#include "wmr/launcher/supervisor.hpp"

#include <signal.h>

#include <cmath>
#include <cstdio>
#include <system_error>

#include "wmr/app/exit_code.hpp"

namespace wmr::launcher {
namespace fs = std::filesystem;

int ChildProcessHost::Start(std::size_t index, const PlannedProcess& p) {
  app::ChildOptions o;
  o.stdout_file = p.log;
  o.stderr_file = p.log;
  o.own_process_group = true;  // a Ctrl-C at the terminal reaches the launcher only
  // ... and so a SIGKILL of the launcher would not: the kernel sends SIGTERM instead.
  o.die_with_parent = true;
  children_.at(index) = std::make_unique<app::ChildProcess>(p.name, p.argv, o);
  return children_[index]->pid();
}

std::optional<app::ExitStatus> ChildProcessHost::Poll(std::size_t index) {
  auto& c = children_.at(index);
  return c ? c->Poll() : std::nullopt;
}

int ChildProcessHost::StoppedBy(std::size_t index) {
  auto& c = children_.at(index);
  return c ? c->stopped_by() : 0;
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

std::string_view ToString(Fault::Action a) noexcept {
  switch (a) {
    case Fault::Action::kRestarted:
      return "restarted";
    case Fault::Action::kRestartCancelled:
      return "restart-cancelled";
    case Fault::Action::kEndedSession:
      return "ended-session";
    case Fault::Action::kWaited:
      return "waited";
  }
  return "?";
}

std::string_view ToString(ExternalStatus::State s) noexcept {
  switch (s) {
    case ExternalStatus::State::kUnseen:
      return "unseen";
    case ExternalStatus::State::kAlive:
      return "alive";
    case ExternalStatus::State::kStopped:
      return "stopped";
    case ExternalStatus::State::kFailed:
      return "failed";
    case ExternalStatus::State::kLost:
      return "lost";
  }
  return "?";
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
      start_(start),
      watchdog_at_(start + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(plan.watchdog_s))),
      outcomes_(plan.processes.size()),
      restart_(plan.processes.size()),
      stopped_(plan.processes.size()),
      seen_running_(plan.processes.size(), start) {}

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

std::string Supervisor::Who(std::size_t i) const {
  const PlannedProcess& p = plan_.processes[i];
  if (p.external) return p.name + " (kind external, wmr/health '" + p.health_name + "')";
  return p.name + " (pid " + std::to_string(outcomes_[i].pid) + ", " + p.argv[0] + ")";
}

std::optional<app::ExitStatus> Supervisor::PollExternal(std::size_t i) {
  ProcessOutcome& o = outcomes_[i];
  if (external_ == nullptr) return std::nullopt;
  o.external = external_->Status(plan_.processes[i].health_name);
  switch (o.external.state) {
    case ExternalStatus::State::kStopped:
      return app::ExitStatus{false, app::ToInt(app::ExitCode::kOk)};
    case ExternalStatus::State::kFailed:
      return app::ExitStatus{false, app::ToInt(app::ExitCode::kError)};
    case ExternalStatus::State::kLost:
      return app::ExitStatus{false, app::ToInt(app::ExitCode::kPeerLost)};
    case ExternalStatus::State::kUnseen:
    case ExternalStatus::State::kAlive:
      break;
  }
  return std::nullopt;
}

std::string Supervisor::Tail(std::size_t i) {
  if (plan_.processes[i].external) {
    return "no log here: kind external runs on its own host (see its log there)";
  }
  std::string out = "last lines of " + plan_.processes[i].log.string() + ":";
  const auto lines = host_.LogTail(i, kLogTailLines);
  if (lines.empty()) out += " (empty)";
  for (const auto& l : lines) out += "\n    " + l;
  return out;
}

double Supervisor::SessionSeconds(Clock::time_point now) const {
  return std::chrono::duration<double>(now - start_).count();
}

std::string Supervisor::When(const Fault& f) const {
  char t[32];
  std::snprintf(t, sizeof t, "%.2f", f.session_s);
  return std::string("at t=") + t + " s" +
         (f.plant_cycle ? " (plant cycle " + std::to_string(*f.plant_cycle) + ")" : "");
}

Fault& Supervisor::NewFault(Fault::Kind kind, std::size_t i, Clock::time_point now) {
  const ProcessOutcome& o = outcomes_[i];
  Fault f;
  f.kind = kind;
  f.process = i;
  f.attempt = o.restarts;
  f.pid = o.pid;
  f.at = now;
  f.since = seen_running_[i];
  f.session_s = SessionSeconds(now);
  f.plant_cycle = plant_cycle_;
  f.log = o.log;
  f.stats_file = o.stats_file;
  for (std::size_t j = 0; j < outcomes_.size(); ++j) {
    if (j != i && outcomes_[j].started && !outcomes_[j].status) f.running.push_back(j);
  }
  faults_.push_back(std::move(f));
  return faults_.back();
}

bool Supervisor::Reap(std::size_t i) {
  ProcessOutcome& o = outcomes_[i];
  if (!o.started) return true;
  if (plan_.processes[i].external) {
    if (!o.status) o.status = PollExternal(i);
    return o.status.has_value();
  }
  if (!o.status) o.status = host_.Poll(i);
  return o.status.has_value();
}

bool Supervisor::EndersFinished() const {
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (!plan_.processes[i].ends_session) continue;
    const ProcessOutcome& o = outcomes_[i];
    if (!o.started || !o.status || !o.status->ok()) return false;
  }
  return true;
}

void Supervisor::StartNext(Clock::time_point now) {
  if (external_until_) {
    // The previous process is external: the next starts once its health is seen.
    const std::size_t k = next_ - 1;
    const PlannedProcess& p = plan_.processes[k];
    ProcessOutcome& o = outcomes_[k];
    if (external_ != nullptr) o.external = external_->Status(p.health_name);
    if (o.external.state == ExternalStatus::State::kUnseen) {
      if (now < *external_until_) return;
      o.status = app::ExitStatus{false, app::ToInt(app::ExitCode::kMissingPeer)};
      BeginStop(End::kFailed,
                Who(k) + " never appeared: no wmr/health sample with process '" + p.health_name +
                    "' and robot_id " + std::to_string(plan_.session.robot_id) + " on domain " +
                    std::to_string(plan_.session.domain_id) + " within " +
                    FormatDouble(plan_.session.startup_timeout_s) +
                    " s (startup_timeout_s). The launcher does not start a component of kind "
                    "external: is it running on its host, on this domain and robot_id, with a "
                    "profiles file that discovers this host's participants (dds_profiles; "
                    "docs/TWO-HOSTS.md), and is its health_name right?",
                now);
      return;
    }
    external_until_.reset();
    o.external_seen_s = SessionSeconds(now);
    if (!quiet_) {
      say_(Who(k) + ": its health is there after " +
           FormatDouble(std::round(*o.external_seen_s * 100) / 100) +
           " s; starting the next process");
    }
  }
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
    if (p.external) {
      outcomes_[k].started = true;
      seen_running_[k] = now;
      external_until_ = now + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(plan_.session.startup_timeout_s));
      if (!quiet_) {
        say_("waiting for " + Who(k) + ": not started here (up to " +
             FormatDouble(plan_.session.startup_timeout_s) + " s, startup_timeout_s)");
      }
      return;
    }
    int pid = 0;
    try {
      pid = host_.Start(k, p);
    } catch (const std::exception& e) {
      BeginStop(End::kFailed, e.what(), now);
      return;
    }
    outcomes_[k].started = true;
    seen_running_[k] = now;
    outcomes_[k].pid = pid;
    outcomes_[k].log = p.log;
    outcomes_[k].stats_file = p.stats_file;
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
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (!outcomes_[i].started) continue;
    if (restart_[i]) {
      if (now >= restart_[i]->at && !Restart(i, now)) return;
      continue;
    }
    if (!Reap(i)) {
      if (!plan_.processes[i].external) WatchStopped(i, now);
      if (!stopped_[i]) seen_running_[i] = now;
      continue;
    }
    if (stopped_[i]) {  // it ended while stopped
      faults_[*stopped_[i]].continued_s = SessionSeconds(now);
      stopped_[i].reset();
    }
    const app::ExitStatus& st = *outcomes_[i].status;
    const bool ender = plan_.processes[i].ends_session;  // a fleet has one per robot
    if (ender && st.ok()) {
      if (EndersFinished()) {
        BeginStop(End::kPlantFinished, "", now);
        return;
      }
      continue;
    }
    // A clean exit of another process before the ender finished is not a fault (it is done).
    if ((ender || !st.ok()) && !OnDeath(i, now)) return;
  }
  if (now >= watchdog_at_) {
    std::string failure = "watchdog: the session ran past its wall-clock bound of " +
                          FormatDouble(plan_.watchdog_s) + " s (startup_timeout_s + duration_s x " +
                          (plan_.session.pacing == Pacing::kLockstep ? "2" : "1.5") +
                          " + 30, or watchdog_s): stopping every process";
    for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
      if (!Reap(i)) {
        failure += "\n  " + plan_.processes[i].name +
                   (plan_.processes[i].external ? " (external) still alive" : " still running") +
                   "; " + Tail(i);
      }
    }
    BeginStop(End::kWatchdog, failure, now);
  }
}

bool Supervisor::OnDeath(std::size_t i, Clock::time_point now) {
  const PlannedProcess& p = plan_.processes[i];
  ProcessOutcome& o = outcomes_[i];
  const app::ExitStatus st = *o.status;
  const bool is_ender = p.ends_session;
  const RestartPolicy& policy = p.restart;
  Fault& f = NewFault(Fault::Kind::kDied, i, now);
  f.status = st;
  const std::string who = Who(i);
  if (!is_ender && policy.when == RestartPolicy::When::kOnFailure &&
      o.restarts < policy.max_restarts) {
    const std::uint32_t n = o.restarts + 1;
    const double wait_s = policy.BackoffBefore(n);
    f.action = Fault::Action::kRestarted;
    f.detail = "restart " + std::to_string(n) + " of " + std::to_string(policy.max_restarts) +
               " after " + FormatDouble(wait_s) + " s (restart: on-failure)";
    restart_[i] = PendingRestart{
        now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s)),
        faults_.size() - 1};
    say_(who + " died " + When(f) + ": " + Meaning(st) + "; " + f.detail + "; " + Tail(i));
    return true;
  }
  const std::string& ender = plan_.processes[plan_.ender].component;
  std::string failure;
  if (p.external) {
    const bool lost = o.external.state == ExternalStatus::State::kLost;
    failure = Who(i) + " " + (lost ? "was lost" : "reported FAULT") +
              (is_ender ? "" : " before the " + ender + " finished") + " " + When(f) + ": " +
              (o.external.detail.empty() ? Meaning(st) : o.external.detail);
  } else {
    failure = p.name + " (" + p.argv[0] + ") " +
              (is_ender ? "failed" : "ended before the " + ender + " finished") + ": " +
              Meaning(st);
  }
  if (is_ender && plan_.session.controller.kind == "none") {
    failure += "; the controller is kind: none, so nothing answered wmr/sensor";
  }
  f.action = Fault::Action::kEndedSession;
  if (is_ender) {
    f.detail = "stopped every process: the " + ender +
               " owns robot time and is never restarted, so the session ends";
  } else if (p.external) {
    f.detail = "stopped every process: kind external is not restarted by the launcher";
  } else if (policy.when == RestartPolicy::When::kNever) {
    f.detail = "stopped every process: restart: never";
  } else {
    f.detail =
        "stopped every process: max_restarts (" + std::to_string(policy.max_restarts) + ") used up";
    failure += "; restarted " + std::to_string(o.restarts) + " times already (max_restarts " +
               std::to_string(policy.max_restarts) + ")";
  }
  BeginStop(End::kFailed, failure + "; " + Tail(i), now);
  return false;
}

bool Supervisor::Restart(std::size_t i, Clock::time_point now) {
  ProcessOutcome& o = outcomes_[i];
  Fault& f = faults_[restart_[i]->fault];
  restart_[i].reset();
  const unsigned attempt = o.restarts + 1;
  const PlannedProcess p = RestartOf(plan_, i, attempt);
  int pid = 0;
  try {
    pid = host_.Start(i, p);
  } catch (const std::exception& e) {
    f.action = Fault::Action::kEndedSession;
    f.detail += "; the restart failed (" + std::string(e.what()) + "): stopped every process";
    BeginStop(End::kFailed,
              p.name + ": restart " + std::to_string(attempt) + " failed: " + e.what(), now);
    return false;
  }
  o.status.reset();
  o.killed_after_grace = false;
  seen_running_[i] = now;
  o.pid = pid;
  o.restarts = attempt;
  o.log = p.log;
  o.stats_file = p.stats_file;
  f.restarted_s = SessionSeconds(now);
  f.restarted_pid = pid;
  say_("restarted " + p.name + " (pid " + std::to_string(pid) + ", restart " +
       std::to_string(attempt) + " of " + std::to_string(p.restart.max_restarts) + ") at t=" +
       FormatDouble(std::round(*f.restarted_s * 100) / 100) + " s; its log: " + p.log.string());
  return true;
}

void Supervisor::WatchStopped(std::size_t i, Clock::time_point now) {
  const int sig = host_.StoppedBy(i);
  const PlannedProcess& p = plan_.processes[i];
  if (sig != 0 && !stopped_[i]) {
    Fault& f = NewFault(Fault::Kind::kStopped, i, now);
    f.stop_signal = sig;
    f.action = Fault::Action::kWaited;
    f.detail = "waited: a stopped process is not restarted (it may be continued)";
    stopped_[i] = faults_.size() - 1;
    say_(p.name + " (pid " + std::to_string(outcomes_[i].pid) + ") stopped by " +
         app::SignalName(sig) + " " + When(f) + "; " + f.detail);
  } else if (sig == 0 && stopped_[i]) {
    Fault& f = faults_[*stopped_[i]];
    stopped_[i].reset();
    f.continued_s = SessionSeconds(now);
    char d[32];
    std::snprintf(d, sizeof d, "%.2f", *f.continued_s - f.session_s);
    say_(p.name + " (pid " + std::to_string(outcomes_[i].pid) + ") runs again, " + d +
         " s after it was seen stopped");
  }
}

void Supervisor::BeginStop(End end, std::string failure, Clock::time_point now) {
  end_ = end;
  failure_ = std::move(failure);
  if (!failure_.empty()) say_(failure_);
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (!restart_[i]) continue;
    Fault& f = faults_[restart_[i]->fault];
    f.action = Fault::Action::kRestartCancelled;
    f.detail += ", not done: the session ended first";
    restart_[i].reset();
  }
  // Every process still running (the controller runs until told): SIGTERM to all at once; a
  // stopped one is continued first, or it could not act on the SIGTERM.
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (plan_.processes[i].external || Reap(i)) continue;  // not ours to stop
    if (host_.StoppedBy(i) != 0) host_.Signal(i, SIGCONT);
    host_.Signal(i, SIGTERM);
  }
  kill_at_ = now + stop_grace_;
  phase_ = Phase::kStopping;
}

void Supervisor::PollStopping(Clock::time_point now) {
  bool running = false;
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (!plan_.processes[i].external) running = !Reap(i) || running;
  }
  if (!running) {
    phase_ = Phase::kDone;
    return;
  }
  if (kill_sent_ || now < kill_at_) return;
  kill_sent_ = true;
  const auto grace_s = std::chrono::duration_cast<std::chrono::seconds>(stop_grace_).count();
  for (std::size_t i = 0; i < plan_.processes.size(); ++i) {
    if (plan_.processes[i].external || Reap(i)) continue;
    outcomes_[i].killed_after_grace = true;
    host_.Signal(i, SIGKILL);
    say_(plan_.processes[i].name + " did not stop within " + std::to_string(grace_s) +
         " s of SIGTERM: killed (SIGKILL)");
  }
}

}  // namespace wmr::launcher
