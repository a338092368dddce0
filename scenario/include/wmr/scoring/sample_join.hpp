#pragma once

// Translation only (no participant): the ground truth and controller state a session received,
// joined by seq into the rows of samples.csv, exactly as wmr-sim writes them: each sample goes
// back to the plant's types (plant::TruthFromMsg) and through the one row builder,
// scoring::MakeRow.

#include <cstdint>
#include <functional>
#include <map>
#include <utility>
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
  // StreamingJoin only: ground truth that arrived after its place in the table had been passed
  // (counted missing then); not in the rows.
  std::uint64_t ground_truth_late{0};
};

// Joins by seq. `last_seq` is the plant's last cycle (N = duration / period): ground truth is
// expected for every seq 0..N; samples of other robots must have been filtered out already.
JoinResult JoinSamples(const std::vector<msg::GroundTruth>& truth,
                       const std::vector<msg::ControllerState>& states, std::uint64_t last_seq);

// The same join as samples arrive, in memory bounded by `window` seqs whatever the run's length:
// each row goes to `sink` in ascending seq order as soon as it is known, so a launcher can write
// samples.csv during a day-long session instead of holding every sample. A ground-truth sample
// waits for its controller state until that arrives, or a later state does (the states come in
// seq order: its own is lost), or the ground truth is `window` seqs ahead; a gap in the ground
// truth is counted missing once the ground truth is `window` seqs past it. When every sample
// arrives within `window` seqs of its place, the rows and the counts are JoinSamples' exactly.
// Later ones: a ground truth behind the table is a duplicate (its seq was written) or late
// (counted missing when passed, `ground_truth_late`); a state behind it is dropped (its row was
// written with s1 = s2 = 0 and counted in controller_state_missing). Pure; not thread-safe.
class StreamingJoin {
 public:
  using Sink = std::function<void(const metrics::SampleRow&)>;
  StreamingJoin(std::uint64_t last_seq, std::uint64_t window, Sink sink);
  void AddTruth(const msg::GroundTruth& g);
  void AddState(const msg::ControllerState& c);
  // Writes every row still waiting, counts the seqs up to last_seq never received, and returns
  // the counts (`rows` empty: they went to the sink). Call once, at the end.
  JoinResult Finish();
  std::uint64_t rows_written() const { return rows_written_; }
  std::size_t pending() const { return truth_.size() + states_.size(); }

 private:
  void Emit(bool finishing);
  void WriteRow(const msg::GroundTruth& g, const msg::ControllerState* cs);
  bool WasCountedMissing(std::uint64_t seq) const;

  std::uint64_t last_seq_;
  std::uint64_t window_;
  Sink sink_;
  JoinResult counts_;
  std::map<std::uint64_t, msg::GroundTruth> truth_;       // seq >= next_, waiting
  std::map<std::uint64_t, msg::ControllerState> states_;  // seq >= next_, waiting
  std::uint64_t next_{0};  // every seq below has been written or counted missing
  bool done_all_{false};   // seq 2^64 - 1 was passed: nothing is ahead
  bool have_truth_{false};
  std::uint64_t newest_truth_{0};
  bool have_state_{false};
  std::uint64_t newest_state_{0};
  std::uint64_t rows_written_{0};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> missing_ranges_;  // the first 4096
};

}  // namespace wmr::scoring
