#include "wmr/loop/lockstep.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace wmr::loop {

const char* ToString(AnswerStatus status) {
  switch (status) {
    case AnswerStatus::kAnswered:
      return "answered";
    case AnswerStatus::kTimedOut:
      return "timed out";
    case AnswerStatus::kStopped:
      return "stopped";
  }
  return "?";
}

LockstepWaiter::LockstepWaiter(Pacer& clock, WaitForAnswer wait_for_answer, LockstepOptions options)
    : clock_(clock), wait_for_answer_(std::move(wait_for_answer)), options_(std::move(options)) {
  if (options_.reply_timeout <= Nanoseconds{0}) {
    throw std::invalid_argument("LockstepWaiter: reply_timeout must be > 0, got " +
                                std::to_string(options_.reply_timeout.count()) + " ns");
  }
  if (options_.wait_slice <= Nanoseconds{0}) {
    throw std::invalid_argument("LockstepWaiter: wait_slice must be > 0, got " +
                                std::to_string(options_.wait_slice.count()) + " ns");
  }
  if (!wait_for_answer_) throw std::invalid_argument("LockstepWaiter: no wait_for_answer");
}

AnswerStatus LockstepWaiter::Await(std::uint64_t k) {
  const Nanoseconds start = clock_.Now();
  const Nanoseconds deadline = start + options_.reply_timeout;
  for (;;) {
    const Nanoseconds now = clock_.Now();
    last_wait_ = now - start;
    if (options_.stop_requested && options_.stop_requested()) return AnswerStatus::kStopped;
    if (now >= deadline) return AnswerStatus::kTimedOut;
    if (wait_for_answer_(k, std::min(deadline - now, options_.wait_slice))) {
      last_wait_ = clock_.Now() - start;
      return AnswerStatus::kAnswered;
    }
  }
}

}  // namespace wmr::loop
