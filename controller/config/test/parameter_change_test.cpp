#include "wmr/control/parameter_change.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/control/controller_config.hpp"

namespace wmr::control {
namespace {

ControllerParams Paper() {
  ControllerParams p = PaperParams(Law::kControllableTorch, Switching::kSaturation);
  p.nu_r_m_s = 0.0075;
  p.control_period_s = 0.01;
  return p;
}

ParameterAssignment Parsed(const std::string& text) {
  ParameterAssignment a;
  const ParameterVerdict v = ParseAssignment(text, a);
  EXPECT_TRUE(v.ok()) << v.message;
  return a;
}

ParameterVerdict Apply(const std::vector<std::string>& texts, ControllerParams& p) {
  std::vector<ParameterAssignment> as;
  for (const auto& t : texts) as.push_back(Parsed(t));
  return ApplyAssignments(p, as, "request 7", p);
}

// The message the scenario reader gives for the same key in a scenario's controller: map,
// without its file name: the one the live change must repeat after its own source.
std::string ScenarioMessage(const std::string& yaml_controller_map) {
  YAML::Node root = YAML::Load(yaml_controller_map);
  try {
    config::MapReader m(root, "scenario.yaml", "controller.");
    ReadControllerParams(m, 0.0075, 0.01);
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    return what.substr(std::string("scenario.yaml").size());
  }
  return "(accepted)";
}

TEST(ParseAssignment, SplitsAndTrims) {
  const ParameterAssignment a = Parsed("  controller.gains.k1 = 2.5 ");
  EXPECT_EQ(a.name, "controller.gains.k1");
  EXPECT_EQ(a.value, "2.5");
  EXPECT_EQ(Parsed("controller.gains.k1=NaN").value, ".nan");
  EXPECT_EQ(Parsed("controller.gains.k1=-inf").value, "-.inf");
  EXPECT_EQ(Parsed("controller.gains.k1=inf").value, ".inf");
  EXPECT_EQ(Parsed("controller.switching=sgn").value, "sgn");
}

TEST(ParseAssignment, MalformedTextIsNamed) {
  for (const char* bad : {"controller.gains.k1", "=2", "controller.gains.k1=", " = "}) {
    ParameterAssignment a;
    const ParameterVerdict v = ParseAssignment(bad, a);
    EXPECT_EQ(v.problem, ParameterProblem::kMalformed) << bad;
    EXPECT_NE(v.message.find(std::string("'") + bad + "'"), std::string::npos) << v.message;
  }
}

TEST(ApplyAssignments, MessagesAreTheScenarioReadersOwn) {
  struct Case {
    std::string assignment;
    std::string scenario_map;
    ParameterProblem problem;
  };
  const Case cases[] = {
      {"controller.gains.k1=-1", "{law: controllable-torch, gains: {k1: -1}}",
       ParameterProblem::kOutOfRange},
      {"controller.gains.k22=abc", "{law: controllable-torch, gains: {k22: abc}}",
       ParameterProblem::kWrongType},
      {"controller.gains.q1=[1, 2]", "{law: controllable-torch, gains: {q1: [1, 2]}}",
       ParameterProblem::kWrongType},
      {"controller.gains.p1=true", "{law: controllable-torch, gains: {p1: true}}",
       ParameterProblem::kWrongType},
      {"controller.gains.k3=nan", "{law: controllable-torch, gains: {k3: .nan}}",
       ParameterProblem::kNotFinite},
      {"controller.gains.k3=.inf", "{law: controllable-torch, gains: {k3: .inf}}",
       ParameterProblem::kNotFinite},
      {"controller.boundary_layer=0", "{law: controllable-torch, boundary_layer: 0}",
       ParameterProblem::kOutOfRange},
      {"controller.switching=smooth", "{law: controllable-torch, switching: smooth}",
       ParameterProblem::kOutOfRange},
  };
  for (const Case& c : cases) {
    ControllerParams p = Paper();
    const ControllerParams before = p;
    const ParameterVerdict v = Apply({c.assignment}, p);
    EXPECT_EQ(v.problem, c.problem) << c.assignment << ": " << v.message;
    const std::string expected = "request 7" + ScenarioMessage(c.scenario_map);
    EXPECT_EQ(v.message, expected);
    EXPECT_EQ(v.name, c.assignment.substr(0, c.assignment.find('=')));
    EXPECT_EQ(std::memcmp(&p.gains, &before.gains, sizeof p.gains), 0) << "changed on refusal";
    EXPECT_EQ(p.boundary_layer, before.boundary_layer);
    EXPECT_EQ(p.switching, before.switching);
  }
}

TEST(ApplyAssignments, OnlyLiveNames) {
  for (const char* name : {"controller.law", "controller.output", "controller.gains.k9",
                           "controller.printed_variant", "plant.seed", "gains.k1"}) {
    ControllerParams p = Paper();
    const ParameterVerdict v = Apply({std::string(name) + "=1"}, p);
    EXPECT_EQ(v.problem, ParameterProblem::kUnknownName) << name;
    EXPECT_EQ(v.name, name);
    EXPECT_NE(v.message.find("not a live parameter"), std::string::npos) << v.message;
  }
}

TEST(ApplyAssignments, AllOrNothingAndOtherFieldsBitIdentical) {
  ControllerParams p = Paper();
  const ControllerParams before = p;
  // The second assignment is bad: the first must not be applied either.
  ParameterVerdict v = Apply({"controller.gains.k1=2.0", "controller.gains.k22=-3"}, p);
  EXPECT_EQ(v.problem, ParameterProblem::kOutOfRange);
  EXPECT_EQ(v.name, "controller.gains.k22");
  EXPECT_EQ(p.gains.k1, before.gains.k1);

  v = Apply(
      {"controller.gains.k1=2.0", "controller.switching=sgn", "controller.boundary_layer=0.05"}, p);
  ASSERT_TRUE(v.ok()) << v.message;
  EXPECT_EQ(p.gains.k1, 2.0);
  EXPECT_EQ(p.switching, Switching::kSign);
  EXPECT_EQ(p.boundary_layer, 0.05);
  ControllerParams expected = before;
  expected.gains.k1 = 2.0;
  EXPECT_EQ(std::memcmp(&p.gains, &expected.gains, sizeof p.gains), 0);
  EXPECT_EQ(p.law, before.law);
  EXPECT_EQ(p.nu_r_m_s, before.nu_r_m_s);
  EXPECT_EQ(p.control_period_s, before.control_period_s);
  // A value that is not a double's shortest form still reads as the scenario reader reads it.
  v = Apply({"controller.gains.q2=0.1"}, p);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(p.gains.q2, 0.1);
}

TEST(ScheduledChange, ParsesAndFormats) {
  const ParameterChange c =
      ParseScheduledChange("3000:controller.gains.k1=2.5, controller.switching = sgn");
  ASSERT_TRUE(c.at_seq);
  EXPECT_EQ(*c.at_seq, 3000u);
  ASSERT_EQ(c.assignments.size(), 2u);
  EXPECT_EQ(c.assignments[1].name, "controller.switching");
  EXPECT_EQ(c.assignments[1].value, "sgn");
  EXPECT_EQ(FormatScheduledChange(c), "3000:controller.gains.k1=2.5,controller.switching=sgn");
  for (const char* bad :
       {"controller.gains.k1=2", "x:controller.gains.k1=2", "-1:controller.gains.k1=2",
        "10:controller.gains.k1", ":controller.gains.k1=2", "10:a=1,"}) {
    EXPECT_THROW(ParseScheduledChange(bad), config::ConfigError) << bad;
  }
}

TEST(ParameterSchedule, HeldUntilItsSeqThenAppliedAtTheBoundary) {
  ParameterSchedule s(Paper());
  ParameterChange c;
  c.request_id = 11;
  c.at_seq = 5;
  c.assignments = {Parsed("controller.gains.k1=3")};
  ChangeOutcome o = s.Submit(c, 3);
  EXPECT_EQ(o.state, ChangeState::kScheduled);
  EXPECT_EQ(o.seq, 5u);
  EXPECT_EQ(s.params().gains.k1, Paper().gains.k1);  // not before its seq
  std::vector<ChangeOutcome> out;
  EXPECT_FALSE(s.DueBefore(4, out));
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(s.DueBefore(5, out));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].request_id, 11u);
  EXPECT_EQ(out[0].state, ChangeState::kApplied);
  EXPECT_EQ(out[0].seq, 5u);
  EXPECT_EQ(s.params().gains.k1, 3.0);
  EXPECT_EQ(s.held(), 0u);
}

TEST(ParameterSchedule, TooLateAndBadChangesAreRefusedAtOnce) {
  ParameterSchedule s(Paper());
  ParameterChange late;
  late.at_seq = 7;
  late.assignments = {Parsed("controller.gains.k1=3")};
  ChangeOutcome o = s.Submit(late, 7);
  EXPECT_EQ(o.state, ChangeState::kRejected);
  EXPECT_EQ(o.verdict.problem, ParameterProblem::kTooLate);
  ParameterChange bad;
  bad.assignments = {Parsed("controller.gains.k1=nan")};
  o = s.Submit(bad, 7);
  EXPECT_EQ(o.verdict.problem, ParameterProblem::kNotFinite);
  EXPECT_EQ(s.held(), 0u);
}

TEST(ParameterSchedule, DueChangesApplyInSeqThenSubmissionOrder) {
  ParameterSchedule s(Paper());
  ParameterChange a;
  a.request_id = 1;
  a.at_seq = 7;
  a.assignments = {Parsed("controller.gains.k1=3")};
  ParameterChange b;
  b.request_id = 2;
  b.at_seq = 6;
  b.assignments = {Parsed("controller.gains.k1=4")};
  ParameterChange now;
  now.request_id = 3;  // immediate: due at whatever sample comes next
  now.assignments = {Parsed("controller.gains.q1=12")};
  s.Submit(a, std::nullopt);
  s.Submit(b, std::nullopt);
  s.Submit(now, std::nullopt);
  std::vector<ChangeOutcome> out;
  ASSERT_TRUE(s.DueBefore(9, out));  // samples 6..8 never came: all three are due
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].request_id, 2u);
  EXPECT_EQ(out[1].request_id, 1u);
  EXPECT_EQ(out[2].request_id, 3u);
  for (const auto& o : out) EXPECT_EQ(o.seq, 9u);
  EXPECT_EQ(s.params().gains.k1, 3.0);  // b then a
  EXPECT_EQ(s.params().gains.q1, 12.0);
}

// The controller run through a schedule: outputs before the change's seq are the unchanged
// controller's, bit for bit, and from it on those of a controller built with the new gains
// from the start.
TEST(ParameterSchedule, ChangesTheControllerExactlyFromItsSeq) {
  const model::RobotModel robot{model::RobotParams{}};
  const ControllerParams initial = Paper();
  ControllerParams changed = initial;
  changed.gains.k1 = 4.0;
  changed.gains.q1 = 3.0;
  const SlidingModeController before(initial, robot);
  const SlidingModeController after(changed, robot);

  ParameterSchedule schedule(initial);
  ParameterChange c = ParseScheduledChange("20:controller.gains.k1=4,controller.gains.q1=3");
  ASSERT_EQ(schedule.Submit(c, std::nullopt).state, ChangeState::kScheduled);
  SlidingModeController live(schedule.params(), robot);
  ControllerMemory mem_live, mem_ref;
  std::vector<ChangeOutcome> outcomes;
  for (std::uint64_t k = 0; k < 40; ++k) {
    model::Measurement m;
    m.seq = k;
    m.t_s = 0.01 * static_cast<double>(k);
    m.errors = {0.004 * std::cos(0.1 * k), 0.007 - 1e-4 * k, 0.05 * std::sin(0.2 * k)};
    m.w_rw_rad_s = 0.3 + 0.01 * k;
    m.w_lw_rad_s = 0.28;
    m.l_m = 0.12;
    m.omega_r_rad_s = 0.02;
    if (schedule.DueBefore(k, outcomes)) live = SlidingModeController(schedule.params(), robot);
    const ControllerOutput got = live.Update(m, mem_live);
    const ControllerOutput want = (k < 20 ? before : after).Update(m, mem_ref);
    EXPECT_EQ(got.u1, want.u1) << "seq " << k;
    EXPECT_EQ(got.command.tau_nm[0], want.command.tau_nm[0]) << "seq " << k;
    EXPECT_EQ(got.command.torch_rate_m_s, want.command.torch_rate_m_s) << "seq " << k;
  }
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].seq, 20u);
  // The change is not a no-op: the two controllers differ on the same sample.
  model::Measurement m;
  m.errors = {0.004, 0.007, 0.05};
  m.w_rw_rad_s = 0.3;
  m.w_lw_rad_s = 0.28;
  m.l_m = 0.12;
  ControllerMemory a, b;
  EXPECT_NE(before.Update(m, a).u1, after.Update(m, b).u1);
}

}  // namespace
}  // namespace wmr::control
