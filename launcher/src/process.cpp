#include "wmr/launcher/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace wmr::launcher {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPollInterval = std::chrono::milliseconds(10);

}  // namespace

std::string SignalName(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  return abbrev != nullptr ? std::string("SIG") + abbrev : "signal " + std::to_string(signal);
}

std::string ExitStatus::Describe() const {
  return signaled ? "signal " + SignalName(code) : "exit code " + std::to_string(code);
}

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv,
                           const std::filesystem::path& log)
    : name_(std::move(name)), argv_(std::move(argv)), log_(log) {
  if (argv_.empty()) throw std::invalid_argument("ChildProcess: argv is empty");
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw std::runtime_error("cannot open " + log.string() + ": " + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  // Own process group; default signal dispositions and an empty mask, whatever the launcher set.
  sigset_t all;
  sigset_t none;
  sigfillset(&all);
  sigemptyset(&none);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::vector<char*> args;
  for (auto& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  const int rc = posix_spawn(&pid_, argv_[0].c_str(), &actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fd);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start " + name_ + " (" + argv_[0] + "): " + std::strerror(rc));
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
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    if (WIFEXITED(st)) {
      status_ = ExitStatus{false, WEXITSTATUS(st)};
    } else if (WIFSIGNALED(st)) {
      status_ = ExitStatus{true, WTERMSIG(st)};
    }
  } else if (r < 0 && errno == ECHILD) {
    status_ = ExitStatus{false, -1};  // reaped elsewhere: should not happen
  }
  return status_;
}

void ChildProcess::Signal(int signal) {
  if (pid_ <= 0 || Poll()) return;
  // The group first (it has the child's pid as its id); the child itself if the group is gone.
  if (::kill(-pid_, signal) != 0) ::kill(pid_, signal);
}

bool ChildProcess::Stop(std::chrono::milliseconds grace) {
  StopAll({this}, grace);
  return killed_;
}

void StopAll(std::vector<ChildProcess*> children, std::chrono::milliseconds grace) {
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

}  // namespace wmr::launcher
