#pragma once

// How a periodic loop waits: the injectable pacing policy of PeriodicExecutor. All times are on
// one monotonic time line in nanoseconds; SleepUntil takes an ABSOLUTE deadline, so a loop built
// on it never drifts (next += period; SleepUntil(next)).

#include <chrono>
#include <functional>

namespace wmr::loop {

using Nanoseconds = std::chrono::nanoseconds;

class Pacer {
 public:
  virtual ~Pacer() = default;
  // The current time. Real-time safe.
  virtual Nanoseconds Now() = 0;
  // Returns once Now() >= deadline (at once if it already is). Real-time safe.
  virtual void SleepUntil(Nanoseconds deadline) = 0;
};

// CLOCK_MONOTONIC and clock_nanosleep(TIMER_ABSTIME), resumed after signals (EINTR).
class WallClockPacer final : public Pacer {
 public:
  Nanoseconds Now() override;
  void SleepUntil(Nanoseconds deadline) override;
};

// Never waits: time is virtual and jumps to each deadline, so the loop runs back to back, never
// overruns, and its simulated time advances by exactly one period per cycle. Work done in a
// cycle takes no (virtual) time. For batch runs and lockstep simulation.
class AsFastAsPossiblePacer final : public Pacer {
 public:
  explicit AsFastAsPossiblePacer(Nanoseconds start = Nanoseconds{0}) : now_(start) {}
  Nanoseconds Now() override { return now_; }
  void SleepUntil(Nanoseconds deadline) override {
    if (deadline > now_) now_ = deadline;
  }

 private:
  Nanoseconds now_;
};

// A clock the test steps by hand: Advance() stands for work that takes time (call it from the
// cycle body); SleepUntil jumps to the deadline plus the lateness that `wake_lateness` returns for
// it (a host stall), and records every deadline it was asked for.
class ManualClock final : public Pacer {
 public:
  explicit ManualClock(Nanoseconds start = Nanoseconds{0}) : now_(start) {}
  Nanoseconds Now() override { return now_; }
  void SleepUntil(Nanoseconds deadline) override {
    ++sleeps_;
    last_deadline_ = deadline;
    if (deadline > now_) now_ = deadline;
    if (wake_lateness) now_ += wake_lateness(deadline);
  }
  void Advance(Nanoseconds dt) { now_ += dt; }
  long sleeps() const { return sleeps_; }
  Nanoseconds last_deadline() const { return last_deadline_; }

  std::function<Nanoseconds(Nanoseconds deadline)> wake_lateness;

 private:
  Nanoseconds now_;
  Nanoseconds last_deadline_{0};
  long sleeps_ = 0;
};

}  // namespace wmr::loop
