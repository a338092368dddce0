// The link-quality rule of PROTOCOL.md section 3: a host that sees more than 10 % of the frames it
// receives rejected over one second declares the link bad (ESTOP reason 10). Pure: the caller
// passes the monotonic time and the decoder's counter deltas; no clock, no I/O, no allocation
// after construction; real-time safe.
#pragma once

#include <cstdint>
#include <vector>

namespace wmr::serial {

struct LinkQualityParams {
  double max_rejected_ratio = 0.10;        // bad when rejected / frames exceeds this (1: never)
  std::int64_t window_ns = 1'000'000'000;  // the sliding window [ns]
  int buckets = 10;                        // the window's resolution: window_ns / buckets
  std::uint64_t min_frames = 50;           // fewer frames in the window: no verdict (not bad)
};

struct LinkQuality {
  std::uint64_t frames = 0;    // accepted + rejected in the window
  std::uint64_t rejected = 0;  // rejected in the window
  double ratio = 0.0;          // rejected / frames, 0 without frames
  bool bad = false;            // frames >= min_frames and ratio > max_rejected_ratio
};

// Rejected-frame ratio over a sliding window of `buckets` time buckets: the window is the
// current bucket and the buckets - 1 before it, so it spans (buckets - 1) / buckets of window_ns
// up to window_ns of history.
class LinkQualityWindow {
 public:
  // Throws std::invalid_argument naming the parameter: ratio outside [0, 1], window_ns <= 0,
  // buckets < 1 or window_ns not divisible into buckets of >= 1 ns.
  explicit LinkQualityWindow(const LinkQualityParams& params);

  // Frames accepted and rejected since the last call, counted at now_ns (monotonic; a time
  // before the last call is taken as the last call's).
  void Add(std::int64_t now_ns, std::uint64_t accepted, std::uint64_t rejected);
  // The window ending at now_ns.
  LinkQuality Evaluate(std::int64_t now_ns) const;
  // Forgets everything (a new session).
  void Reset();

  const LinkQualityParams& params() const { return p_; }

 private:
  struct Bucket {
    std::int64_t index = -1;  // now_ns / bucket_ns of the bucket's counts, -1 unused
    std::uint64_t accepted = 0, rejected = 0;
  };
  LinkQualityParams p_;
  std::int64_t bucket_ns_;
  std::int64_t last_ns_ = 0;
  std::vector<Bucket> ring_;
};

}  // namespace wmr::serial
