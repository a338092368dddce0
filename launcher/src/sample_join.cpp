#include "wmr/launcher/sample_join.hpp"

#include <algorithm>
#include <unordered_map>

namespace wmr::launcher {

metrics::SampleRow MakeRow(const msg::GroundTruth& g, const msg::ControllerState* cs) {
  metrics::SampleRow r;
  r.t = g.t_s();
  r.x = g.x_m();
  r.y = g.y_m();
  r.phi = g.phi_rad();
  r.xw = g.xw_m();
  r.yw = g.yw_m();
  r.l = g.l_m();
  r.v = g.v_m_s();
  r.w = g.w_rad_s();
  r.w_rw = g.w_rw_rad_s();
  r.w_lw = g.w_lw_rad_s();
  r.e1 = g.e1_m();
  r.e2 = g.e2_m();
  r.e3 = g.e3_rad();
  r.s1 = cs != nullptr ? cs->s1() : 0.0;
  r.s2 = cs != nullptr ? cs->s2() : 0.0;
  r.tau_r = g.tau_rw_nm();
  r.tau_l = g.tau_lw_nm();
  r.ldot = g.ldot_m_s();
  r.v_weld = g.v_weld_m_s();
  return r;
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
    out.rows.push_back(MakeRow(*g, cs));
    if (g->seq() <= last_seq) ++out.ground_truth_received;
  }
  for (; expected <= last_seq; ++expected) {
    ++out.ground_truth_missing;
    if (out.missing_seqs.size() < kMissingListed) out.missing_seqs.push_back(expected);
  }
  return out;
}

}  // namespace wmr::launcher
