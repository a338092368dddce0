#include "wmr/app/stop_signal.hpp"

#include <pthread.h>
#include <signal.h>

namespace wmr::app {
namespace {

sigset_t StopSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);  // used by the destructor to wake the signal thread
  return set;
}

}  // namespace

StopSignal::StopSignal() {
  const sigset_t set = StopSet();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] {
    const sigset_t wait_set = StopSet();
    for (;;) {
      int sig = 0;
      if (sigwait(&wait_set, &sig) != 0) continue;
      if (sig == SIGUSR2) return;
      signal_ = sig;
      Request();
    }
  });
}

StopSignal::~StopSignal() {
  pthread_kill(thread_.native_handle(), SIGUSR2);
  thread_.join();
}

void StopSignal::Request() {
  if (requested_.exchange(true)) return;
  std::function<void()> callback;
  {
    std::lock_guard lock(mutex_);
    callback = callback_;
  }
  if (callback) callback();
  // Waiters wake only after the callback has run, so they see its effects.
  {
    std::lock_guard lock(mutex_);
    settled_ = true;
  }
  cv_.notify_all();
}

bool StopSignal::WaitFor(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  return cv_.wait_for(lock, timeout, [this] { return settled_; });
}

void StopSignal::OnStop(std::function<void()> callback) {
  std::lock_guard lock(mutex_);
  callback_ = std::move(callback);
}

}  // namespace wmr::app
