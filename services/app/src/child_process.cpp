#include "wmr/app/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "wmr/app/exit_code.hpp"

extern char** environ;

namespace wmr::app {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPollInterval = std::chrono::milliseconds(5);

int OpenOutput(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error("cannot open " + file.string() + ": " + std::strerror(errno));
  }
  return fd;
}

// The file argv[0] names: itself when it has a '/' or PATH is not searched; else the first
// executable PATH entry; empty if none.
std::string Resolve(const std::string& program, bool search_path) {
  if (!search_path || program.find('/') != std::string::npos) return program;
  const char* path = std::getenv("PATH");
  std::string p = path != nullptr ? path : "/usr/bin:/bin";
  for (std::size_t start = 0;;) {
    const std::size_t colon = p.find(':', start);
    const std::string dir = p.substr(start, colon == std::string::npos ? colon : colon - start);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string::npos) return {};
    start = colon + 1;
  }
}

// The environment the child gets, built before fork (the child may only make
// async-signal-safe calls).
std::vector<std::string> ChildEnvironment(const ChildOptions& o) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    const std::string key = entry.substr(0, entry.find('='));
    bool drop = false;
    for (const auto& u : o.unset_env) drop = drop || u == key;
    for (const auto& [k, v] : o.set_env) drop = drop || k == key;
    if (!drop) env.push_back(entry);
  }
  for (const auto& [k, v] : o.set_env) env.push_back(k + "=" + v);
  // WMR_PARENT_PID names the parent of the process that holds it: never inherited, so a child
  // started without die_with_parent does not take its grandparent's pid for its parent's.
  std::erase_if(env, [](const std::string& e) {
    return e.starts_with(std::string(kParentPidVariable) + "=");
  });
  if (o.die_with_parent) {
    env.push_back(std::string(kParentPidVariable) + "=" + std::to_string(::getpid()));
  }
  return env;
}

}  // namespace

bool ParentDied(const char* variable, pid_t parent_now) noexcept {
  if (variable == nullptr) return false;
  char* end = nullptr;
  errno = 0;
  const long pid = std::strtol(variable, &end, 10);
  if (end == variable || *end != '\0' || errno != 0 || pid <= 1) return false;
  return static_cast<long>(parent_now) != pid;
}

bool ParentDied() noexcept {
  // The variable as this process was started (read once: a later setenv does not change whose
  // child it is).
  static const std::string variable = [] {
    const char* v = std::getenv(kParentPidVariable);
    return v != nullptr ? std::string(v) : std::string();
  }();
  return !variable.empty() && ParentDied(variable.c_str(), ::getppid());
}

std::chrono::milliseconds StopAckWait(std::chrono::milliseconds wanted) noexcept {
  return ParentDied() ? std::chrono::milliseconds{0} : wanted;
}

std::string SignalName(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  return abbrev != nullptr ? std::string("SIG") + abbrev : "signal " + std::to_string(signal);
}

std::string ExitStatus::Describe(bool with_meaning) const {
  if (signaled) return "signal " + SignalName(code);
  std::string s = "exit code " + std::to_string(code);
  const char* meaning = DescribeExit(code);
  if (with_meaning && meaning != nullptr && code != 0) s += std::string(" (") + meaning + ")";
  return s;
}

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv, ChildOptions options)
    : name_(std::move(name)), argv_(std::move(argv)), options_(std::move(options)) {
  if (argv_.empty()) throw std::invalid_argument("ChildProcess " + name_ + ": argv is empty");
  const std::string program = Resolve(argv_[0], options_.search_path);
  if (program.empty()) {
    throw std::runtime_error("cannot start " + name_ + " (" + argv_[0] + "): not found in PATH");
  }
  // Everything the child needs is prepared here: between fork and exec only async-signal-safe
  // calls (the parent may have DDS threads holding locks).
  int out_fd = -1;
  int err_fd = -1;
  struct Fds {
    int* a;
    int* b;
    ~Fds() {
      if (*a >= 0) ::close(*a);
      if (*b >= 0 && *b != *a) ::close(*b);
    }
  } fds{&out_fd, &err_fd};
  if (!options_.stdout_file.empty()) out_fd = OpenOutput(options_.stdout_file);
  if (!options_.stderr_file.empty()) {
    err_fd =
        options_.stderr_file == options_.stdout_file ? out_fd : OpenOutput(options_.stderr_file);
  }
  const std::vector<std::string> env = ChildEnvironment(options_);
  std::vector<char*> envp;
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  std::vector<char*> args;
  for (auto& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  // The child writes its exec errno here; a successful exec closes it (O_CLOEXEC) unwritten.
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    throw std::runtime_error("cannot start " + name_ + ": pipe: " + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    const int e = errno;
    ::close(report[0]);
    ::close(report[1]);
    throw std::runtime_error("cannot start " + name_ + ": fork: " + std::strerror(e));
  }
  if (pid_ == 0) {
    ::close(report[0]);
    if (options_.own_process_group) ::setpgid(0, 0);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (int s = 1; s < NSIG; ++s) ::sigaction(s, &dfl, nullptr);  // fails harmlessly for some
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (options_.die_with_parent) {
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(ToInt(ExitCode::kError));  // the parent already died
    }
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    if (out_fd >= 0) ::dup2(out_fd, STDOUT_FILENO);
    if (err_fd >= 0) ::dup2(err_fd, STDERR_FILENO);
    ::execve(program.c_str(), args.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] const auto n = ::write(report[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(report[1]);
  // Also set from here: a signal to the group right after the constructor must find it.
  if (options_.own_process_group) ::setpgid(pid_, pid_);
  int exec_errno = 0;
  ssize_t n = 0;
  while ((n = ::read(report[0], &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR) {
  }
  ::close(report[0]);
  if (n > 0) {
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    throw std::runtime_error("cannot start " + name_ + " (" + argv_[0] +
                             "): " + std::strerror(exec_errno));
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) {
    Signal(SIGKILL);
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
    }
  }
}

const std::optional<ExitStatus>& ChildProcess::Poll() {
  if (status_ || pid_ <= 0) return status_;
  // One state change per call: a stop, a continuation, then (perhaps) the end.
  for (;;) {
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG | WUNTRACED | WCONTINUED);
    if (r == pid_) {
      if (WIFEXITED(st)) {
        status_ = ExitStatus{false, WEXITSTATUS(st)};
      } else if (WIFSIGNALED(st)) {
        status_ = ExitStatus{true, WTERMSIG(st)};
      } else if (WIFSTOPPED(st)) {
        stopped_by_ = WSTOPSIG(st);
        continue;
      } else if (WIFCONTINUED(st)) {
        stopped_by_ = 0;
        continue;
      }
      if (status_) stopped_by_ = 0;
    } else if (r < 0 && errno == EINTR) {
      continue;
    } else if (r < 0 && errno == ECHILD) {
      status_ = ExitStatus{false, -1};  // reaped elsewhere: should not happen
    }
    return status_;
  }
}

std::optional<ExitStatus> ChildProcess::Wait(std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!Poll() && Clock::now() < end) std::this_thread::sleep_for(kPollInterval);
  return Poll();
}

void ChildProcess::Signal(int signal) {
  if (pid_ <= 0 || Poll()) return;
  // The group first (it has the child's pid as its id); the child itself if the group is gone.
  if (!options_.own_process_group || ::kill(-pid_, signal) != 0) ::kill(pid_, signal);
}

ExitStatus ChildProcess::Stop(std::chrono::milliseconds grace) {
  ChildProcess* self = this;
  StopAll(std::span<ChildProcess* const>(&self, 1), grace);
  return status_.value_or(ExitStatus{false, -1});
}

void StopAll(std::span<ChildProcess* const> children, std::chrono::milliseconds grace) {
  for (auto* c : children) c->Signal(SIGTERM);
  const auto end = Clock::now() + grace;
  const auto any_running = [&] {
    bool any = false;
    for (auto* c : children) any = c->running() || any;
    return any;
  };
  while (any_running() && Clock::now() < end) std::this_thread::sleep_for(kPollInterval);
  for (auto* c : children) {
    if (!c->running()) continue;
    c->killed_ = true;
    c->Signal(SIGKILL);
    while (c->running()) std::this_thread::sleep_for(kPollInterval);
  }
}

std::vector<std::string> TailLines(const std::filesystem::path& file, std::size_t n) {
  std::ifstream in(file);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (last.size() > n) last.pop_front();
  }
  return {last.begin(), last.end()};
}

}  // namespace wmr::app
