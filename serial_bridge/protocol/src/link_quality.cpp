#include "wmr/serial/link_quality.h"

#include <stdexcept>
#include <string>

namespace wmr::serial {

LinkQualityWindow::LinkQualityWindow(const LinkQualityParams& params) : p_(params) {
  if (!(p_.max_rejected_ratio >= 0.0 && p_.max_rejected_ratio <= 1.0)) {
    throw std::invalid_argument("link quality: max_rejected_ratio must be in [0, 1], got " +
                                std::to_string(p_.max_rejected_ratio));
  }
  if (p_.buckets < 1) {
    throw std::invalid_argument("link quality: buckets must be >= 1, got " +
                                std::to_string(p_.buckets));
  }
  if (p_.window_ns <= 0 || p_.window_ns < p_.buckets) {
    throw std::invalid_argument("link quality: window_ns must be >= buckets > 0, got " +
                                std::to_string(p_.window_ns));
  }
  bucket_ns_ = p_.window_ns / p_.buckets;
  ring_.resize(static_cast<std::size_t>(p_.buckets));
}

void LinkQualityWindow::Add(std::int64_t now_ns, std::uint64_t accepted, std::uint64_t rejected) {
  if (now_ns < last_ns_) now_ns = last_ns_;
  last_ns_ = now_ns;
  const std::int64_t index = now_ns / bucket_ns_;
  Bucket& b = ring_[static_cast<std::size_t>(index % p_.buckets)];
  if (b.index != index) b = Bucket{index, 0, 0};
  b.accepted += accepted;
  b.rejected += rejected;
}

LinkQuality LinkQualityWindow::Evaluate(std::int64_t now_ns) const {
  const std::int64_t index = now_ns / bucket_ns_;
  LinkQuality q;
  for (const Bucket& b : ring_) {
    if (b.index < 0 || b.index > index || b.index <= index - p_.buckets) continue;
    q.frames += b.accepted + b.rejected;
    q.rejected += b.rejected;
  }
  if (q.frames > 0) q.ratio = static_cast<double>(q.rejected) / static_cast<double>(q.frames);
  q.bad = q.frames >= p_.min_frames && q.ratio > p_.max_rejected_ratio;
  return q;
}

void LinkQualityWindow::Reset() {
  for (Bucket& b : ring_) b = Bucket{};
  last_ns_ = 0;
}

}  // namespace wmr::serial
