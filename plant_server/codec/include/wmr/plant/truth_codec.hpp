#pragma once
// The plant's truth as a wmr/ground_truth sample. Translation only: no participant, no clock.

#include <cstdint>

#include "wmr/msg/wmr.h"
#include "wmr/plant/plant_simulator.hpp"

namespace wmr::plant {

/// Cycle k's truth (state at t_k) with what was applied over [t_k, t_k + period).
msg::GroundTruth ToGroundTruthMsg(const GroundTruth& truth, const StepReport& applied,
                                  std::uint16_t robot_id, std::int64_t stamp_ns, bool safe_state,
                                  std::uint64_t command_seq);

/// What a wmr/ground_truth sample carries, back as the plant's types: the inverse of
/// ToGroundTruthMsg for every field on the wire. Not on the wire, left zero: the wheel angles,
/// the reference's ω_r, arc length and segment.
struct TruthSample {
  GroundTruth truth;
  StepReport applied;
};
TruthSample TruthFromMsg(const msg::GroundTruth& m);

}  // namespace wmr::plant
