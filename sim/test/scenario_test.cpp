// The paper's scenarios, run in-process, checked on their summaries.

#include "wmr/scoring/rows.hpp"
#include "wmr/sim/run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace wmr::sim {
namespace {

const std::string kScenarios = std::string(WMR_SOURCE_DIR) + "/scenarios/";

using scenario::LoadScenario;
using scenario::Scenario;

struct Outcome {
  Scenario scenario;
  RunResult result;
  metrics::Summary summary;
};

Outcome RunFile(const std::string& name, const std::vector<std::string>& overrides = {}) {
  Outcome o{LoadScenario(kScenarios + name, overrides), {}, {}};
  o.result = Run(o.scenario);
  o.summary = metrics::Summarize(o.result.rows, scoring::SummaryOptionsFor(o.scenario.plant));
  return o;
}

// Longest run of consecutive samples at each of which the wheel speed changes sign.
int LongestAlternation(const std::vector<metrics::SampleRow>& rows, double t_end) {
  int best = 0;
  int run = 0;
  for (std::size_t i = 1; i < rows.size() && rows[i].t < t_end; ++i) {
    const bool flip =
        (rows[i].w_rw > 0) != (rows[i - 1].w_rw > 0) && rows[i].w_rw != 0 && rows[i - 1].w_rw != 0;
    run = flip ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

TEST(PaperScenario, ControllableTorchSmoothedConvergesInUnder3s) {
  const Outcome o = RunFile("paper-controllable-sat.yaml");
  ASSERT_EQ(o.result.rows.size(), 14001u);
  ASSERT_TRUE(o.summary.convergence_time_s) << "never converged";
  EXPECT_LT(*o.summary.convergence_time_s, 3.0);
  ASSERT_TRUE(o.summary.welding_speed_rms_error_mm_s);
  EXPECT_LT(*o.summary.welding_speed_rms_error_mm_s, 1.0);
  // No wheel reverses after convergence: the smoothed law is implementable on the motors.
  EXPECT_EQ(*o.summary.sign_changes_right_after, 0);
  EXPECT_EQ(*o.summary.sign_changes_left_after, 0);
  // Corners cause small error changes only.
  for (const auto& j : o.summary.joints) {
    EXPECT_LT(j.max_abs_error.e1_mm, 0.5);
    EXPECT_LT(j.max_abs_error.e2_mm, 0.5);
  }
}

TEST(PaperScenario, ControllableTorchWithSignChattersAtTheSamplingRate) {
  const Outcome o = RunFile("paper-controllable-sgn.yaml");
  // The paper's Fig. 15: the wheels change direction from one 10 ms sample to the next.
  EXPECT_GT(o.summary.sign_changes_right_first + o.summary.sign_changes_left_first, 100);
  EXPECT_GE(LongestAlternation(o.result.rows, 5.0), 5);
  // The same law with sat does not.
  const Outcome smooth = RunFile("paper-controllable-sat.yaml");
  EXPECT_LT(LongestAlternation(smooth.result.rows, 5.0), 2);
}

TEST(PaperScenario, ChatteringComesFromTheDisturbanceAndSwitching) {
  // Without disturbance the sgn law still switches, but much of the chattering is driven by the
  // disturbance the boundary layer absorbs; record that the sat law stays clean either way.
  const Outcome o = RunFile("paper-controllable-sat.yaml", {"disturbance.enabled=false"});
  ASSERT_TRUE(o.summary.convergence_time_s);
  EXPECT_EQ(*o.summary.sign_changes_right_after, 0);
}

// The printed fixed-torch law (21), (29): e1 and e3 converge, e2 stays where it is. This is the
// measured behaviour written down in controller/README.md, against the paper's claim of
// convergence in about 15 s.
TEST(PaperScenario, FixedTorchLeavesE2Unconverged) {
  const Outcome o = RunFile("paper-fixed-sat.yaml");
  EXPECT_FALSE(o.summary.convergence_time_s);
  EXPECT_LT(o.summary.final_error.e1_mm, 0.5);
  EXPECT_LT(o.summary.final_error.e3_deg, 0.5);
  EXPECT_GT(o.summary.final_error.e2_mm, 5.0);  // started at 7.07 mm
}

TEST(PaperScenario, CorrectedFixedTorchLawConvergesAllThreeErrors) {
  const Outcome o = RunFile("fixed-e2-sat.yaml");
  ASSERT_TRUE(o.summary.convergence_time_s);
  EXPECT_LT(*o.summary.convergence_time_s, 20.0);
  EXPECT_LT(o.summary.final_error.e1_mm, 0.5);
  EXPECT_LT(o.summary.final_error.e2_mm, 0.5);
  EXPECT_LT(o.summary.final_error.e3_deg, 0.5);
  EXPECT_EQ(*o.summary.sign_changes_right_after, 0);
}

// With the potentiometers of (40) the controller cannot see e1 (it is tied to e3), so the
// along-track offset stays; the seam itself (e2, e3) is still tracked.
TEST(PaperScenario, PotentiometerSensorTracksTheSeamButNotTheAlongTrackError) {
  const Outcome o = RunFile("paper-controllable-sat-potentiometer.yaml");
  EXPECT_LT(o.summary.final_error.e2_mm, 0.5);
  EXPECT_LT(o.summary.final_error.e3_deg, 0.5);
  EXPECT_GT(o.summary.final_error.e1_mm, 5.0);
}

TEST(Runner, SameSeedSameRunToTheLastBit) {
  const Outcome a = RunFile("paper-controllable-sat.yaml", {"duration_s=5"});
  const Outcome b = RunFile("paper-controllable-sat.yaml", {"duration_s=5"});
  const Outcome c = RunFile("paper-controllable-sat.yaml", {"duration_s=5", "disturbance.seed=2"});
  ASSERT_EQ(a.result.rows.size(), b.result.rows.size());
  for (std::size_t i = 0; i < a.result.rows.size(); ++i) {
    ASSERT_EQ(a.result.rows[i].x, b.result.rows[i].x);
    ASSERT_EQ(a.result.rows[i].tau_r, b.result.rows[i].tau_r);
  }
  EXPECT_NE(a.result.rows.back().x, c.result.rows.back().x);
}

TEST(Runner, PrintedVariantIsSelectable) {
  const Outcome printed =
      RunFile("paper-controllable-sat.yaml", {"duration_s=5", "controller.printed_variant=true"});
  const Outcome fixed = RunFile("paper-controllable-sat.yaml", {"duration_s=5"});
  EXPECT_NE(printed.result.rows.back().e1, fixed.result.rows.back().e1);
}

// A nominal model that differs from the plant's is the controller's, and changes the run (the
// plant is the same); absent, the controller uses the plant's own parameters (the runs above).
TEST(Runner, ControllerNominalRobotIsTheControllersModel) {
  const std::string mass_off =
      "controller.nominal_robot={b_m: 0.105, r_m: 0.025, d_m: 0.01, m_c_kg: 20.0, m_w_kg: 0.3, "
      "I_c_kg_m2: 0.2081, I_w_kg_m2: 3.75e-4, I_m_kg_m2: 4.96e-4}";
  const Outcome own = RunFile("paper-controllable-sat.yaml", {"duration_s=5"});
  const Outcome off = RunFile("paper-controllable-sat.yaml", {"duration_s=5", mass_off});
  ASSERT_TRUE(off.scenario.controller_nominal_robot.has_value());
  EXPECT_EQ(off.scenario.controller_nominal_robot->m_c_kg, 20.0);
  EXPECT_EQ(off.scenario.plant.plant.robot.m_c_kg, own.scenario.plant.plant.robot.m_c_kg);
  EXPECT_NE(off.result.rows.back().tau_r, own.result.rows.back().tau_r);
}

}  // namespace
}  // namespace wmr::sim
