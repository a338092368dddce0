#include "wmr/app/stop_signal.hpp"

#include <pthread.h>
#include <signal.h>

namespace wmr::app {
namespace {

sigset_t StopSet(bool take_user1) {
  sigset_t set;
  sigemptyset(&set);
  if (take_user1) sigaddset(&set, SIGUSR1);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);  // used by the destructor to wake the signal thread
  return set;
}

}  // namespace

StopSignal::StopSignal(bool take_user1) : take_user1_(take_user1) {
  const sigset_t set = StopSet(take_user1_);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this] {
    const sigset_t wait_set = StopSet(take_user1_);
    for (;;) {
      int sig = 0;
      if (sigwait(&wait_set, &sig) != 0) continue;
      if (sig == SIGUSR2) return;
      if (sig == SIGUSR1) {
        std::function<void()> callback;
        {
          std::lock_guard lock(mutex_);
          callback = user1_callback_;
        }
        if (callback) callback();
        continue;
      }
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

void StopSignal::OnUser1(std::function<void()> callback) {
  std::lock_guard lock(mutex_);
  user1_callback_ = std::move(callback);
}

}  // namespace wmr::app
