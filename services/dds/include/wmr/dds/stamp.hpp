#pragma once

#include <time.h>

#include <cstdint>

namespace wmr::dds {

// CLOCK_MONOTONIC in nanoseconds: the clock of every stamp_ns field (see idl/wmr.idl). Comparable
// between processes of one host only. Real-time safe (a vDSO call, no allocation).
inline std::int64_t MonotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace wmr::dds
