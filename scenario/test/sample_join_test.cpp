// The ground truth / controller state join: every SampleRow field from the IDL member it
// must come from, rows in seq order, gaps and missing controller states counted.

#include "wmr/scoring/sample_join.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <sstream>
#include <variant>

namespace wmr::scoring {
namespace {

// Every member a different value, so a swapped field shows.
msg::GroundTruth Truth(std::uint64_t k) {
  msg::GroundTruth g;
  const double b = 100.0 * static_cast<double>(k);
  g.robot_id(1);
  g.seq(k);
  g.t_s(b + 0.01);
  g.x_m(b + 1);
  g.y_m(b + 2);
  g.phi_rad(b + 3);
  g.xw_m(b + 4);
  g.yw_m(b + 5);
  g.xr_m(b + 60);
  g.yr_m(b + 61);
  g.phir_rad(b + 62);
  g.l_m(b + 6);
  g.v_m_s(b + 7);
  g.w_rad_s(b + 8);
  g.w_rw_rad_s(b + 9);
  g.w_lw_rad_s(b + 10);
  g.e1_m(b + 11);
  g.e2_m(b + 12);
  g.e3_rad(b + 13);
  g.tau_rw_nm(b + 16);
  g.tau_lw_nm(b + 17);
  g.ldot_m_s(b + 18);
  g.v_weld_m_s(b + 19);
  g.f1(b + 70);
  g.f2(b + 71);
  return g;
}

msg::ControllerState State(std::uint64_t k) {
  msg::ControllerState c;
  c.robot_id(1);
  c.seq(k);
  c.s1(100.0 * static_cast<double>(k) + 14);
  c.s2(100.0 * static_cast<double>(k) + 15);
  c.u1(-1);
  c.u2(-2);
  return c;
}

TEST(SampleJoinTest, EveryFieldComesFromItsMember) {
  const msg::GroundTruth g = Truth(2);
  const msg::ControllerState c = State(2);
  const metrics::SampleRow r = RowFromMsg(g, &c);
  // In samples.csv column order; 200 + the column's number (t is 200.01).
  const double got[] = {r.x,  r.y,  r.phi, r.xw, r.yw, r.l,     r.v,     r.w,    r.w_rw,  r.w_lw,
                        r.e1, r.e2, r.e3,  r.s1, r.s2, r.tau_r, r.tau_l, r.ldot, r.v_weld};
  for (int i = 0; i < 19; ++i) EXPECT_EQ(got[i], 200.0 + (i + 1)) << "column " << i + 1;
  EXPECT_EQ(r.t, 200.01);
  const metrics::SampleRow without = RowFromMsg(g, nullptr);
  EXPECT_EQ(without.s1, 0.0);
  EXPECT_EQ(without.s2, 0.0);
  EXPECT_EQ(without.x, r.x);
}

TEST(SampleJoinTest, JoinsBySeqWhateverTheArrivalOrder) {
  std::vector<msg::GroundTruth> truth{Truth(2), Truth(0), Truth(1), Truth(3)};
  std::vector<msg::ControllerState> states{State(3), State(1), State(0), State(2)};
  const JoinResult j = JoinSamples(truth, states, 3);
  ASSERT_EQ(j.rows.size(), 4U);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(j.rows[k].x, 100.0 * static_cast<double>(k) + 1);
    EXPECT_EQ(j.rows[k].s1, 100.0 * static_cast<double>(k) + 14);
  }
  EXPECT_EQ(j.ground_truth_received, 4U);
  EXPECT_EQ(j.ground_truth_missing, 0U);
  EXPECT_EQ(j.controller_state_missing, 0U);
}

TEST(SampleJoinTest, CountsGapsDuplicatesAndMissingStates) {
  // Expected seq 0..5: 1 and 5 never arrive, 3 arrives twice, no state for 4.
  std::vector<msg::GroundTruth> truth{Truth(0), Truth(2), Truth(3), Truth(3), Truth(4)};
  std::vector<msg::ControllerState> states{State(0), State(2), State(3)};
  const JoinResult j = JoinSamples(truth, states, 5);
  ASSERT_EQ(j.rows.size(), 4U);
  EXPECT_EQ(j.ground_truth_received, 4U);
  EXPECT_EQ(j.ground_truth_missing, 2U);
  EXPECT_EQ(j.missing_seqs, (std::vector<std::uint64_t>{1, 5}));
  EXPECT_EQ(j.ground_truth_duplicates, 1U);
  EXPECT_EQ(j.controller_state_missing, 1U);
  EXPECT_EQ(j.rows[3].s1, 0.0);
  EXPECT_EQ(j.rows[3].x, 401.0);
}

// Found by the recording fuzz target (recorder/fuzz): gaps were counted one seq at a time, so a
// recording whose ground truth held a seq near 2^64 hung wmr-export --summary and wmr-plot (and
// seq 2^64 - 1 wrapped the next expected seq to 0: an endless loop).
TEST(SampleJoinTest, HugeSeqsAreCountedNotIterated) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  std::vector<msg::GroundTruth> truth{Truth(0), Truth(kMax - 1), Truth(kMax), Truth(kMax)};
  JoinResult j = JoinSamples(truth, {State(0)}, kMax);  // the highest seq, as wmr-export uses
  EXPECT_EQ(j.rows.size(), 3U);
  EXPECT_EQ(j.ground_truth_received, 3U);
  EXPECT_EQ(j.ground_truth_duplicates, 1U);
  EXPECT_EQ(j.ground_truth_missing, kMax - 2);  // 1 .. 2^64 - 3
  ASSERT_EQ(j.missing_seqs.size(), 20U);
  EXPECT_EQ(j.missing_seqs.front(), 1U);
  EXPECT_EQ(j.missing_seqs.back(), 20U);
  // Samples past the plant's last cycle are rows but neither received nor a gap.
  j = JoinSamples({Truth(0), Truth(1u << 31), Truth(kMax)}, {}, 3);
  EXPECT_EQ(j.rows.size(), 3U);
  EXPECT_EQ(j.ground_truth_received, 1U);
  EXPECT_EQ(j.ground_truth_missing, 3U);
  EXPECT_EQ(j.missing_seqs, (std::vector<std::uint64_t>{1, 2, 3}));
  // No sample at all of 0..2^64 - 1: the count saturates.
  j = JoinSamples({}, {}, kMax);
  EXPECT_EQ(j.ground_truth_missing, kMax);
  EXPECT_EQ(j.missing_seqs.size(), 20U);
}

TEST(SampleJoinTest, RowsWriteAsWmrSimWritesThem) {
  // The CSV goes through metrics::WriteCsv, so it reads back to the very same doubles.
  std::vector<msg::GroundTruth> truth{Truth(0), Truth(1)};
  truth[1].x_m(0.1 + 0.2);  // not a short decimal
  const JoinResult j = JoinSamples(truth, {State(0), State(1)}, 1);
  std::stringstream csv;
  metrics::WriteCsv(csv, j.rows);
  const auto back = metrics::ReadCsv(csv);
  ASSERT_EQ(back.size(), 2U);
  EXPECT_EQ(back[1].x, 0.1 + 0.2);
  EXPECT_EQ(back[1].v_weld, j.rows[1].v_weld);
}

// StreamingJoin against JoinSamples: one arrival order of ground truth and states (a variant per
// sample), through the streaming join with `window`; the rows it wrote and its counts.
using Arrival = std::variant<msg::GroundTruth, msg::ControllerState>;

JoinResult Streamed(const std::vector<Arrival>& arrivals, std::uint64_t last_seq,
                    std::uint64_t window, std::size_t* most_pending = nullptr) {
  std::vector<metrics::SampleRow> rows;
  StreamingJoin join(last_seq, window, [&rows](const metrics::SampleRow& r) { rows.push_back(r); });
  for (const Arrival& a : arrivals) {
    if (const auto* g = std::get_if<msg::GroundTruth>(&a)) {
      join.AddTruth(*g);
    } else {
      join.AddState(std::get<msg::ControllerState>(a));
    }
    if (most_pending != nullptr) *most_pending = std::max(*most_pending, join.pending());
  }
  JoinResult r = join.Finish();
  EXPECT_EQ(join.rows_written(), rows.size());
  r.rows = std::move(rows);
  return r;
}

void ExpectSameJoin(const JoinResult& a, const JoinResult& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].t, b.rows[i].t) << i;
    EXPECT_EQ(a.rows[i].x, b.rows[i].x) << i;
    EXPECT_EQ(a.rows[i].s1, b.rows[i].s1) << i;
  }
  EXPECT_EQ(a.ground_truth_received, b.ground_truth_received);
  EXPECT_EQ(a.ground_truth_missing, b.ground_truth_missing);
  EXPECT_EQ(a.ground_truth_duplicates, b.ground_truth_duplicates);
  EXPECT_EQ(a.controller_state_missing, b.controller_state_missing);
  EXPECT_EQ(a.missing_seqs, b.missing_seqs);
}

TEST(StreamingJoinTest, SameAsTheBatchJoinWhenSamplesArriveWithinTheWindow) {
  // 3000 seqs, some lost (every 97th ground truth, every 13th state), one ground truth twice;
  // each sample arrives at most 20 seqs from its place, states in seq order (one writer).
  std::mt19937 rng(11);
  std::vector<std::pair<double, Arrival>> timed;
  std::vector<msg::GroundTruth> truth;
  std::vector<msg::ControllerState> states;
  for (std::uint64_t k = 0; k < 3000; ++k) {
    if (k % 97 != 5) {
      const double at = static_cast<double>(k) + std::uniform_real_distribution<>(0, 20)(rng);
      timed.emplace_back(at, Truth(k));
      truth.push_back(Truth(k));
      if (k == 1234) {
        timed.emplace_back(at + 3, Truth(k));
        truth.push_back(Truth(k));
      }
    }
    if (k % 13 != 7) {
      timed.emplace_back(static_cast<double>(k) + 0.5, State(k));
      states.push_back(State(k));
    }
  }
  std::stable_sort(timed.begin(), timed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  // The batch join sees the samples in arrival order too (duplicates: the first wins).
  truth.clear();
  states.clear();
  std::vector<Arrival> arrivals;
  for (const auto& [at, a] : timed) {
    arrivals.push_back(a);
    if (const auto* g = std::get_if<msg::GroundTruth>(&a)) truth.push_back(*g);
    if (const auto* c = std::get_if<msg::ControllerState>(&a)) states.push_back(*c);
  }
  std::size_t most_pending = 0;
  const JoinResult streamed = Streamed(arrivals, 3005, 64, &most_pending);
  ExpectSameJoin(streamed, JoinSamples(truth, states, 3005));
  EXPECT_EQ(streamed.ground_truth_late, 0U);
  EXPECT_EQ(streamed.ground_truth_duplicates, 1U);
  EXPECT_EQ(streamed.ground_truth_missing, 31U + 6U);  // 31 lost, 3000..3005 never written
  EXPECT_LT(most_pending, 200U);                       // bounded by the window, not by the run
}

TEST(StreamingJoinTest, TheBatchCasesGiveTheBatchCounts) {
  // CountsGapsDuplicatesAndMissingStates and HugeSeqsAreCountedNotIterated, streamed.
  ExpectSameJoin(
      Streamed({Truth(0), State(0), Truth(2), State(2), Truth(3), Truth(3), State(3), Truth(4)}, 5,
               8),
      JoinSamples({Truth(0), Truth(2), Truth(3), Truth(3), Truth(4)},
                  {State(0), State(2), State(3)}, 5));
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  ExpectSameJoin(
      Streamed({Truth(0), State(0), Truth(kMax - 1), Truth(kMax), Truth(kMax)}, kMax, 8),
      JoinSamples({Truth(0), Truth(kMax - 1), Truth(kMax), Truth(kMax)}, {State(0)}, kMax));
  ExpectSameJoin(Streamed({Truth(0), Truth(1u << 31), Truth(kMax)}, 3, 8),
                 JoinSamples({Truth(0), Truth(1u << 31), Truth(kMax)}, {}, 3));
  ExpectSameJoin(Streamed({}, kMax, 8), JoinSamples({}, {}, kMax));
}

TEST(StreamingJoinTest, LateSamplesAreCountedNotReordered) {
  // Window 4: ground truth 2 arrives after 9 (its gap was passed at 6): late, not a row; a
  // state for an already written row is dropped; rows stay in seq order.
  std::vector<metrics::SampleRow> rows;
  StreamingJoin join(9, 4, [&rows](const metrics::SampleRow& r) { rows.push_back(r); });
  for (std::uint64_t k : {0, 1, 3, 4, 5, 6, 7, 8, 9}) join.AddTruth(Truth(k));
  join.AddTruth(Truth(2));
  join.AddTruth(Truth(1));
  join.AddState(State(0));  // too late: row 0 went out without it
  const JoinResult r = join.Finish();
  ASSERT_EQ(rows.size(), 9U);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_LT(rows[i - 1].t, rows[i].t);
  EXPECT_EQ(r.ground_truth_late, 1U);
  EXPECT_EQ(r.ground_truth_duplicates, 1U);
  EXPECT_EQ(r.ground_truth_missing, 1U);
  EXPECT_EQ(r.missing_seqs, (std::vector<std::uint64_t>{2}));
  EXPECT_EQ(r.controller_state_missing, 9U);
  EXPECT_EQ(rows[0].s1, 0.0);
}

TEST(StreamingJoinTest, StatesWithoutGroundTruthDoNotPileUp) {
  // A real robot publishes no ground truth: the states are dropped beyond twice the window.
  StreamingJoin join(100'000, 16, [](const metrics::SampleRow&) { FAIL() << "no row expected"; });
  for (std::uint64_t k = 0; k < 100'000; ++k) join.AddState(State(k));
  EXPECT_LE(join.pending(), 32U);
  const JoinResult r = join.Finish();
  EXPECT_EQ(r.ground_truth_missing, 100'001U);
}

}  // namespace
}  // namespace wmr::scoring
