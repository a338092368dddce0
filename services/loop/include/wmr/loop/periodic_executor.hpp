#pragma once

// A fixed-period loop on absolute deadlines (STYLE.md 4): cycle k is due at start + k * period,
// computed as next += period, never as a relative sleep, so neither work nor wake-up lateness
// makes the loop drift. Overruns are counted, cycles whose slot has passed entirely are skipped
// (and reported), warnings are throttled, wake-up lateness is kept in a ring buffer for
// p50/p99/max. Pacing is injected (WallClockPacer, AsFastAsPossiblePacer, ManualClock).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "wmr/loop/pacer.hpp"

namespace wmr::loop {

// What the cycle body gets.
struct CycleInfo {
  std::uint64_t slot = 0;     // index k of the slot this cycle runs in: t = k * period
  std::uint64_t cycle = 0;    // number of cycles run before this one
  Nanoseconds deadline{0};    // the slot's start, start + k * period
  Nanoseconds woke{0};        // when the executor woke up for it
  Nanoseconds lateness{0};    // woke - deadline (>= 0)
  std::uint64_t skipped = 0;  // slots skipped just before this one
  Nanoseconds dt{0};          // time since the previous cycle's slot: (skipped + 1) * period
};

enum class CycleResult { kContinue, kStop };

enum class LoopWarningKind { kOverrun, kSkipped };

// Reported through ExecutorOptions::on_warning, at most once per warning_interval; `suppressed`
// says how many were held back since the last one reported.
struct LoopWarning {
  LoopWarningKind kind{};
  std::uint64_t slot = 0;
  Nanoseconds overrun{0};     // kOverrun: how far the cycle's work ran past the next slot
  std::uint64_t skipped = 0;  // kSkipped: slots skipped this time
  std::uint64_t suppressed = 0;
};
std::string Describe(const LoopWarning& warning);

struct ExecutorOptions {
  Nanoseconds period{std::chrono::milliseconds(10)};
  // Ring buffer of wake-up lateness samples for the percentiles.
  std::size_t lateness_window = 1000;
  Nanoseconds warning_interval{std::chrono::seconds(1)};
  // Called on the loop's thread (throttled); keep it short.
  std::function<void(const LoopWarning&)> on_warning;
  // prctl(PR_SET_TIMERSLACK, 1) on the thread that calls Run(): the kernel then wakes it within
  // ~1 ns of the deadline instead of the default 50 us slack.
  bool minimal_timer_slack = false;
};

struct LatenessStats {
  Nanoseconds p50{0};
  Nanoseconds p99{0};
  Nanoseconds max{0};        // over the window
  Nanoseconds max_total{0};  // since the start
  std::size_t samples = 0;   // in the window
};

struct ExecutorStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped = 0;  // slots skipped in total
  std::uint64_t warnings_suppressed = 0;
  LatenessStats lateness;
};

class PeriodicExecutor {
 public:
  // Throws std::invalid_argument for a period <= 0 or an empty lateness window.
  PeriodicExecutor(Pacer& pacer, ExecutorOptions options);
  PeriodicExecutor(const PeriodicExecutor&) = delete;
  PeriodicExecutor& operator=(const PeriodicExecutor&) = delete;

  // Runs `body` once per period, the first cycle at once (slot 0 = the time Run is called),
  // until it returns kStop, RequestStop() is called, or `max_cycles` cycles have run (0: no
  // limit). Allocates nothing per cycle (a warning formats no string; Describe does).
  void Run(const std::function<CycleResult(const CycleInfo&)>& body, std::uint64_t max_cycles = 0);

  // From any thread (or a signal handler): the loop ends after the current cycle.
  void RequestStop() noexcept { stop_.store(true); }

  // The counters and the lateness percentiles. Call from the body or after Run (same thread):
  // it sorts a copy of the window (allocation-free after the first call).
  ExecutorStats stats() const;

  Nanoseconds period() const noexcept { return options_.period; }

 private:
  void Record(Nanoseconds lateness);
  void Warn(const LoopWarning& warning, Nanoseconds now);

  Pacer& pacer_;
  ExecutorOptions options_;
  std::atomic<bool> stop_{false};
  std::uint64_t cycles_ = 0;
  std::uint64_t overruns_ = 0;
  std::uint64_t skipped_ = 0;
  std::vector<std::int64_t> window_;  // lateness [ns], ring buffer
  std::size_t window_next_ = 0;
  std::size_t window_size_ = 0;
  std::int64_t lateness_max_total_ = 0;
  mutable std::vector<std::int64_t> scratch_;
  bool warned_ = false;
  Nanoseconds last_warning_{0};
  std::uint64_t suppressed_ = 0;
  std::uint64_t suppressed_total_ = 0;
};

}  // namespace wmr::loop
