#pragma once

// Lockstep pacing: cycle k runs only once the peer has answered sample k, and a peer that does
// not answer within the reply timeout ends the run. The executor's grid is then virtual time
// (AsFastAsPossiblePacer: t = k * period, no overruns, no skipped slots); the waiting is the
// component's Read, through a LockstepWaiter. How an answer arrives (a DDS reader, a pipe, a
// test) is the caller's callable: this header knows no transport.

#include <cstdint>
#include <functional>

#include "wmr/loop/pacer.hpp"

namespace wmr::loop {

enum class AnswerStatus : std::uint8_t { kAnswered, kTimedOut, kStopped };
const char* ToString(AnswerStatus status);

// wait_for_answer(k, up_to): waits at most `up_to` for the peer's answer to sample k and returns
// true once it is here. It may return false before `up_to` has passed (woken by something
// else); the waiter then calls it again with what is left of the timeout.
using WaitForAnswer = std::function<bool(std::uint64_t k, Nanoseconds up_to)>;

struct LockstepOptions {
  Nanoseconds reply_timeout{0};  // > 0: how long one answer may take
  // The longest single wait_for_answer call, so that a stop request is seen within it.
  Nanoseconds wait_slice{std::chrono::milliseconds(50)};
  std::function<bool()> stop_requested;  // optional; checked before every wait
};

class LockstepWaiter {
 public:
  // `clock` measures the timeout (WallClockPacer in a process, ManualClock in a test). Throws
  // std::invalid_argument for a reply_timeout or wait_slice <= 0 or an empty wait_for_answer.
  LockstepWaiter(Pacer& clock, WaitForAnswer wait_for_answer, LockstepOptions options);
  LockstepWaiter(const LockstepWaiter&) = delete;
  LockstepWaiter& operator=(const LockstepWaiter&) = delete;

  // Waits for the answer to sample k: kAnswered as soon as wait_for_answer says so; kTimedOut
  // once reply_timeout has passed on the clock without it; kStopped when stop_requested() says
  // so first. Real-time safe if the callables are.
  AnswerStatus Await(std::uint64_t k);

  // How long the last Await took on the clock.
  Nanoseconds last_wait() const { return last_wait_; }
  Nanoseconds reply_timeout() const { return options_.reply_timeout; }

 private:
  Pacer& clock_;
  WaitForAnswer wait_for_answer_;
  LockstepOptions options_;
  Nanoseconds last_wait_{0};
};

}  // namespace wmr::loop
