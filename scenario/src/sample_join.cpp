#include "wmr/scoring/sample_join.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <unordered_map>

#include "wmr/plant/truth_codec.hpp"
#include "wmr/scoring/rows.hpp"

namespace wmr::scoring {

metrics::SampleRow RowFromMsg(const msg::GroundTruth& g, const msg::ControllerState* cs) {
  const plant::TruthSample t = plant::TruthFromMsg(g);
  return MakeRow(t.truth, cs != nullptr ? cs->s1() : 0.0, cs != nullptr ? cs->s2() : 0.0,
                 t.applied);
}

namespace {

constexpr std::size_t kMissingListed = 20;

// Counts the seqs first..last (inclusive, first <= last) as missing and lists the first few: in
// constant time, since a recording's seqs can be anything up to 2^64 - 1 (counting them one by one
// hung wmr-export --summary on a file whose ground truth held a seq near 2^64; the count
// saturates at 2^64 - 1).
void CountMissing(std::uint64_t first, std::uint64_t last, JoinResult& out) {
  const std::uint64_t gap = last - first;  // one less than the number of seqs
  const std::uint64_t room = std::numeric_limits<std::uint64_t>::max() - out.ground_truth_missing;
  out.ground_truth_missing += gap < room ? gap + 1 : room;
  for (std::uint64_t s = first; out.missing_seqs.size() < kMissingListed; ++s) {
    out.missing_seqs.push_back(s);
    if (s == last) break;
  }
}

}  // namespace

JoinResult JoinSamples(const std::vector<msg::GroundTruth>& truth,
                       const std::vector<msg::ControllerState>& states, std::uint64_t last_seq) {
  JoinResult out;
  std::vector<const msg::GroundTruth*> sorted;
  sorted.reserve(truth.size());
  for (const auto& g : truth) sorted.push_back(&g);
  // Stable: of two samples with one seq, the first received wins.
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto* a, const auto* b) { return a->seq() < b->seq(); });
  std::unordered_map<std::uint64_t, const msg::ControllerState*> by_seq;
  by_seq.reserve(states.size());
  for (const auto& cs : states) by_seq.try_emplace(cs.seq(), &cs);

  // The seqs 0..expected - 1 are accounted for; `expected` empty once seq 2^64 - 1 is.
  std::optional<std::uint64_t> expected = 0;
  bool have_last = false;
  std::uint64_t last = 0;
  for (const auto* g : sorted) {
    const std::uint64_t seq = g->seq();
    if (have_last && seq == last) {
      ++out.ground_truth_duplicates;
      continue;
    }
    have_last = true;
    last = seq;
    if (expected && seq > *expected && *expected <= last_seq) {
      CountMissing(*expected, std::min(seq - 1, last_seq), out);
    }
    expected = seq == std::numeric_limits<std::uint64_t>::max()
                   ? std::nullopt
                   : std::optional<std::uint64_t>(seq + 1);
    const auto it = by_seq.find(seq);
    const msg::ControllerState* cs = it == by_seq.end() ? nullptr : it->second;
    if (cs == nullptr) ++out.controller_state_missing;
    out.rows.push_back(RowFromMsg(*g, cs));
    if (seq <= last_seq) ++out.ground_truth_received;
  }
  if (expected && *expected <= last_seq) CountMissing(*expected, last_seq, out);
  return out;
}

StreamingJoin::StreamingJoin(std::uint64_t last_seq, std::uint64_t window, Sink sink)
    : last_seq_(last_seq), window_(std::max<std::uint64_t>(window, 1)), sink_(std::move(sink)) {}

bool StreamingJoin::WasCountedMissing(std::uint64_t seq) const {
  for (const auto& [a, b] : missing_ranges_) {
    if (seq >= a && seq <= b) return true;
  }
  return false;
}

void StreamingJoin::AddTruth(const msg::GroundTruth& g) {
  const std::uint64_t seq = g.seq();
  if (done_all_ || seq < next_) {
    if (!done_all_ && WasCountedMissing(seq)) {
      ++counts_.ground_truth_late;
    } else {
      ++counts_.ground_truth_duplicates;
    }
    return;
  }
  if (!truth_.try_emplace(seq, g).second) {
    ++counts_.ground_truth_duplicates;  // the first received wins
    return;
  }
  if (!have_truth_ || seq > newest_truth_) newest_truth_ = seq;
  have_truth_ = true;
  Emit(false);
}

void StreamingJoin::AddState(const msg::ControllerState& c) {
  const std::uint64_t seq = c.seq();
  if (done_all_ || seq < next_) return;
  states_.try_emplace(seq, c);
  if (!have_state_ || seq > newest_state_) newest_state_ = seq;
  have_state_ = true;
  // States with no ground truth coming (a real robot publishes none) must not pile up.
  while (states_.size() > 2 * window_) states_.erase(states_.begin());
  Emit(false);
}

void StreamingJoin::WriteRow(const msg::GroundTruth& g, const msg::ControllerState* cs) {
  if (cs == nullptr) ++counts_.controller_state_missing;
  if (g.seq() <= last_seq_) ++counts_.ground_truth_received;
  ++rows_written_;
  sink_(RowFromMsg(g, cs));
}

void StreamingJoin::Emit(bool finishing) {
  while (!truth_.empty()) {
    auto head = truth_.begin();
    const std::uint64_t seq = head->first;
    const bool far_behind = newest_truth_ - seq >= window_;
    if (seq > next_) {
      // A gap before the head: passed once the ground truth is far enough ahead.
      if (!finishing && !far_behind) return;
      if (next_ <= last_seq_) {
        const std::uint64_t to = std::min(seq - 1, last_seq_);
        CountMissing(next_, to, counts_);
        if (missing_ranges_.size() < 4096) missing_ranges_.emplace_back(next_, to);
      }
      next_ = seq;
    }
    const auto state = states_.find(seq);
    const bool state_here = state != states_.end();
    const bool state_passed = have_state_ && newest_state_ > seq;
    if (!finishing && !state_here && !state_passed && !far_behind) return;
    WriteRow(head->second, state_here ? &state->second : nullptr);
    truth_.erase(head);
    while (!states_.empty() && states_.begin()->first <= seq) states_.erase(states_.begin());
    if (seq == std::numeric_limits<std::uint64_t>::max()) {
      done_all_ = true;
      truth_.clear();
      states_.clear();
      return;
    }
    next_ = seq + 1;
  }
}

JoinResult StreamingJoin::Finish() {
  Emit(true);
  if (!done_all_ && next_ <= last_seq_) CountMissing(next_, last_seq_, counts_);
  states_.clear();
  JoinResult r = std::move(counts_);
  counts_ = JoinResult{};
  return r;
}

}  // namespace wmr::scoring
