#include "wmr/scoring/sample_join.hpp"

#include <algorithm>
#include <unordered_map>

#include "wmr/plant/truth_codec.hpp"
#include "wmr/scoring/rows.hpp"

namespace wmr::scoring {

metrics::SampleRow RowFromMsg(const msg::GroundTruth& g, const msg::ControllerState* cs) {
  const plant::TruthSample t = plant::TruthFromMsg(g);
  return MakeRow(t.truth, cs != nullptr ? cs->s1() : 0.0, cs != nullptr ? cs->s2() : 0.0,
                 t.applied);
}

JoinResult JoinSamples(const std::vector<msg::GroundTruth>& truth,
                       const std::vector<msg::ControllerState>& states, std::uint64_t last_seq) {
  constexpr std::size_t kMissingListed = 20;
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

  std::uint64_t expected = 0;
  bool have_last = false;
  std::uint64_t last = 0;
  for (const auto* g : sorted) {
    if (have_last && g->seq() == last) {
      ++out.ground_truth_duplicates;
      continue;
    }
    have_last = true;
    last = g->seq();
    for (; expected < g->seq() && expected <= last_seq; ++expected) {
      ++out.ground_truth_missing;
      if (out.missing_seqs.size() < kMissingListed) out.missing_seqs.push_back(expected);
    }
    expected = g->seq() + 1;
    const auto it = by_seq.find(g->seq());
    const msg::ControllerState* cs = it == by_seq.end() ? nullptr : it->second;
    if (cs == nullptr) ++out.controller_state_missing;
    out.rows.push_back(RowFromMsg(*g, cs));
    if (g->seq() <= last_seq) ++out.ground_truth_received;
  }
  for (; expected <= last_seq; ++expected) {
    ++out.ground_truth_missing;
    if (out.missing_seqs.size() < kMissingListed) out.missing_seqs.push_back(expected);
  }
  return out;
}

}  // namespace wmr::scoring
