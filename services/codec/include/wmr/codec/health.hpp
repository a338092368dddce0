#pragma once
// A process's wmr/health sample from its figures: the one place the Health fields are filled
// (every process reports through dds::HealthReporter, which calls this). Translation only.

#include <cstdint>
#include <string_view>

#include "wmr/msg/wmr.h"

namespace wmr::codec {

/// What a process knows about its own loop; a process fills what it has and leaves the rest 0.
struct HealthFigures {
  std::uint64_t cycles{0};           ///< loop cycles (or updates, or messages written)
  std::uint64_t deadline_misses{0};  ///< DDS offered + requested deadline missed
  std::uint64_t late_samples{0};     ///< samples late for, or lost to, the cycle that needed them
  std::uint64_t overruns{0};         ///< loop cycles past their deadline
  std::uint64_t liveliness_lost{0};  ///< peers' liveliness lost
  double jitter_p50_us{0.0};         ///< median wake-up lateness
  double jitter_max_us{0.0};         ///< largest wake-up lateness
};

/// The sample; `message` longer than the field's 255 bytes is cut, at a UTF-8 character
/// boundary, and ends in "...".
msg::Health ToHealthMsg(std::string_view process, std::uint16_t robot_id, std::int64_t stamp_ns,
                        msg::ProcessState state, const HealthFigures& figures,
                        std::string_view message);

}  // namespace wmr::codec
