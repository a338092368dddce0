#pragma once
// SIGINT and SIGTERM as a stop request, without a signal handler: the constructor blocks both
// signals in the calling thread (so in every thread created after it: construct it first thing
// in main, before any DDS entity) and a dedicated thread takes them with sigwait().

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace wmr::app {

class StopSignal {
 public:
  /// `take_user1`: SIGUSR1 is blocked and taken too, and runs the OnUser1 callback (each time)
  /// instead of ending the process (wmr-record: snapshot or split on request).
  explicit StopSignal(bool take_user1 = false);
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  bool requested() const noexcept { return requested_.load(); }
  /// The signal that asked to stop (0 if none, or if Request() was called).
  int signal_number() const noexcept { return signal_.load(); }
  /// Stops as if a signal had arrived (for the process's own reasons, and tests).
  void Request();
  /// Waits up to `timeout`; true if a stop was requested (and its callback has run).
  bool WaitFor(std::chrono::nanoseconds timeout);
  /// Called once, on the signal thread, when a stop is requested.
  void OnStop(std::function<void()> callback);
  /// Called on the signal thread for each SIGUSR1 (only with take_user1).
  void OnUser1(std::function<void()> callback);

 private:
  std::atomic<bool> requested_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  bool settled_{false};  // the callback has run; guarded by mutex_
  std::condition_variable cv_;
  std::function<void()> callback_;
  std::function<void()> user1_callback_;
  bool take_user1_;
  std::thread thread_;
};

}  // namespace wmr::app
