#include "wmr/recorder/seq_tracker.hpp"

namespace wmr::recorder {

void SeqTracker::Add(std::uint16_t robot_id, std::uint64_t seq) noexcept {
  ++counts_.received;
  const auto [it, first] = last_.try_emplace(robot_id, seq);
  if (first) return;  // the first sample seen: samples before the recorder joined are not gaps
  if (seq > it->second) {
    counts_.gaps += seq - it->second - 1;
  } else {
    ++counts_.backwards;
  }
  it->second = seq;
}

}  // namespace wmr::recorder
