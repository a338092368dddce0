#pragma once
// Gaps in a writer's seq, per robot (every wmr-hil type but Health counts seq from 0 per writer
// and robot, without gaps unless the writer skipped). Pure; not thread-safe.

#include <cstdint>
#include <map>

namespace wmr::recorder {

struct SeqCounts {
  std::uint64_t received = 0;
  std::uint64_t gaps = 0;       // seqs skipped between two received samples (missing samples)
  std::uint64_t backwards = 0;  // a seq not above the last one (duplicate, reorder, writer restart)
};

class SeqTracker {
 public:
  // Records one sample of `robot_id` with `seq`.
  void Add(std::uint16_t robot_id, std::uint64_t seq) noexcept;
  const SeqCounts& counts() const noexcept { return counts_; }

 private:
  std::map<std::uint16_t, std::uint64_t> last_;
  SeqCounts counts_;
};

}  // namespace wmr::recorder
