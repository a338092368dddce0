#include "wmr/loop/pacer.hpp"

#include <time.h>

#include <cerrno>

namespace wmr::loop {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

timespec ToTimespec(Nanoseconds t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.count() / kNsPerS);
  ts.tv_nsec = static_cast<long>(t.count() % kNsPerS);
  return ts;
}

}  // namespace

Nanoseconds WallClockPacer::Now() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Nanoseconds{static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec};
}

void WallClockPacer::SleepUntil(Nanoseconds deadline) {
  const timespec ts = ToTimespec(deadline);
  // Absolute: a signal that interrupts the sleep does not shift the deadline when we resume.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace wmr::loop
