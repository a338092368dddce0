#pragma once

// Translation only (no participant): the ground truth and controller state a session received,
// joined by seq into the rows of samples.csv, exactly as wmr-sim writes them: each sample goes
// back to the plant's types (plant::TruthFromMsg) and through the one row builder,
// scoring::MakeRow.

#include <cstdint>
#include <vector>

#include "wmr/metrics/samples.hpp"
#include "wmr/msg/wmr.h"

namespace wmr::scoring {

// One row of samples.csv from the plant's ground truth of cycle k (state at t_k, the command
// applied over [t_k, t_k + period)) and the controller's state computed from sensor sample k.
// `state` null: s1 = s2 = 0.
metrics::SampleRow RowFromMsg(const msg::GroundTruth& truth, const msg::ControllerState* state);

struct JoinResult {
  std::vector<metrics::SampleRow> rows;    // by ascending ground-truth seq, one per seq
  std::uint64_t ground_truth_received{0};  // distinct seqs in 0..last_seq
  std::uint64_t ground_truth_missing{0};   // seqs in 0..last_seq never received
  std::uint64_t ground_truth_duplicates{0};
  std::uint64_t controller_state_missing{0};  // rows whose s1, s2 had no ControllerState
  std::vector<std::uint64_t> missing_seqs;    // the first few missing ground-truth seqs
};

// Joins by seq. `last_seq` is the plant's last cycle (N = duration / period): ground truth is
// expected for every seq 0..N; samples of other robots must have been filtered out already.
JoinResult JoinSamples(const std::vector<msg::GroundTruth>& truth,
                       const std::vector<msg::ControllerState>& states, std::uint64_t last_seq);

}  // namespace wmr::scoring
