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

// CLOCK_REALTIME in nanoseconds: the clock Fast DDS stamps a sample's reception and source times
// with (SampleInfo::reception_timestamp, source_timestamp), so latencies against those stamps are
// taken on it. Jumps when the wall clock is set; never for control. Real-time safe.
inline std::int64_t RealtimeNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace wmr::dds
