// wmr-serial-truth-observer: a test tool that subscribes wmr/ground_truth and, at exit (SIGTERM
// or --duration), writes the final errors and the largest errors after --settle seconds of
// simulated time as JSON. Used by tests/serial/hil_controller.py.
//
// With --scenario FILE it also checks wmr/controller_state against the floating-point
// controllable-torch law of that scenario: each state is matched by seq to the wmr/sensor sample
// it answers, the float law is run on that sample (errors from its raw potentiometer counts,
// Eq. (40)), and the largest |s1 - s1_float|, |s2 - s2_float| are written ("controller_state").
// wmr/command is checked the same way ("command"): the wheel-speed set-points and torch rate the
// bridge published for the board against the float law's, so the fixed-point law is judged by an
// observer outside the board and the bridge, on what actually reached the robot's topic.
// And "sensor_errors": the errors Eq. (40) gives from each wmr/sensor sample's raw potentiometer
// counts (largest after --settle), computed here rather than taken from the robot that sends them
// (tests/serial/hil_robot.py scores the emulated robot on them).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <unordered_map>

#include "wmr/app/cli_checks.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/codec/codec.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/scenario/scenario.hpp"

namespace {

// Float law vs the published wmr/controller_state, matched by seq.
class StateChecker {
 public:
  StateChecker(const wmr::scenario::Scenario& s, double settle_s)
      : pot_(s.plant.sensor.potentiometer),
        robot_(wmr::scenario::ControllerSliceOf(s).nominal_robot),
        law_(Params(s), robot_),
        settle_s_(settle_s) {}

  void OnSensor(const wmr::msg::SensorSample& s) {
    wmr::model::Measurement m = wmr::codec::ToMeasurement(s);
    m.errors = wmr::model::ErrorsFromPotentiometers(m.raw, pot_);
    ++sensors_;
    if (s.t_s() >= settle_s_) {
      ++sensors_after_settle_;
      sensor_e_[0] = std::max(sensor_e_[0], AbsOrInf(m.errors.e1_m));
      sensor_e_[1] = std::max(sensor_e_[1], AbsOrInf(m.errors.e2_m));
      sensor_e_[2] = std::max(sensor_e_[2], AbsOrInf(m.errors.e3_rad));
    }
    last_t_s_ = s.t_s();
    const wmr::control::ControllerOutput out = law_.Update(m, memory_);
    float_[s.seq()] = out;
    Match();
    MatchCommands();
  }
  void OnCommand(const wmr::msg::Command& c) {
    ++commands_;
    pending_commands_.push_back(c);
    MatchCommands();
  }
  nlohmann::json SensorJson() const {
    return {{"samples", sensors_},
            {"samples_after_settle", sensors_after_settle_},
            {"last_t_s", last_t_s_},
            {"max_abs_after_settle",
             {{"e1_m", sensor_e_[0]}, {"e2_m", sensor_e_[1]}, {"e3_rad", sensor_e_[2]}}}};
  }
  nlohmann::json CommandJson() const {
    return {{"commands", commands_},
            {"matched", commands_matched_},
            {"unmatched", pending_commands_.size()},
            {"safe", commands_safe_},
            {"wrong_mode", commands_wrong_mode_},
            {"wheel_speed_sp_max_abs_diff_rad_s", d_wheel_},
            {"torch_rate_max_abs_diff_m_s", d_torch_},
            {"wheel_speed_sp_max_abs_rad_s", max_wheel_},
            {"torch_rate_max_abs_m_s", max_torch_}};
  }
  void OnState(const wmr::msg::ControllerState& st) {
    ++states_;
    pending_.push_back(st);
    Match();
  }
  nlohmann::json Json() const {
    return {{"states", states_},
            {"matched", matched_},
            {"unmatched", pending_.size()},
            {"s1_max_abs_diff_m_s", d_s1_},
            {"s2_max_abs_diff_rad_s", d_s2_},
            {"s1_max_abs_m_s", max_s1_},
            {"s2_max_abs_rad_s", max_s2_},
            {"non_finite", non_finite_}};
  }

 private:
  static wmr::control::ControllerParams Params(const wmr::scenario::Scenario& s) {
    wmr::control::ControllerParams p = s.controller;
    p.law = wmr::control::Law::kControllableTorch;
    p.output = wmr::model::CommandMode::kWheelSpeed;
    p.printed_variant = false;
    p.control_period_s = s.control_period_s;
    return p;
  }
  void Match() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      const auto f = float_.find(it->seq());
      if (f == float_.end()) {
        ++it;
        continue;
      }
      if (!std::isfinite(it->s1()) || !std::isfinite(it->s2())) ++non_finite_;
      d_s1_ = std::max(d_s1_, std::abs(it->s1() - f->second.s1));
      d_s2_ = std::max(d_s2_, std::abs(it->s2() - f->second.s2));
      max_s1_ = std::max(max_s1_, std::abs(it->s1()));
      max_s2_ = std::max(max_s2_, std::abs(it->s2()));
      ++matched_;
      it = pending_.erase(it);
    }
  }
  // A command the bridge published as the safe state (wheels stopped, torch held) answers no law
  // output; it is counted, not compared. NaN differences count as the largest (std::max would
  // drop them), so a non-finite set-point fails the check.
  static double AbsOrInf(double v) {
    return std::isnan(v) ? std::numeric_limits<double>::infinity() : std::abs(v);
  }
  static double AbsDiff(double a, double b) { return AbsOrInf(a - b); }
  void MatchCommands() {
    for (auto it = pending_commands_.begin(); it != pending_commands_.end();) {
      const auto f = float_.find(it->seq());
      if (f == float_.end()) {
        ++it;
        continue;
      }
      const wmr::model::Command c = wmr::codec::ToCommand(*it);
      const wmr::model::Command& want = f->second.command;
      if (c.mode != wmr::model::CommandMode::kWheelSpeed) {
        ++commands_wrong_mode_;
      } else if (c.wheel_speed_sp_rad_s.isZero(0.0) && c.torch_rate_m_s == 0.0) {
        ++commands_safe_;
      } else {
        for (int i = 0; i < 2; ++i) {
          d_wheel_ =
              std::max(d_wheel_, AbsDiff(c.wheel_speed_sp_rad_s(i), want.wheel_speed_sp_rad_s(i)));
          max_wheel_ = std::max(max_wheel_, std::abs(c.wheel_speed_sp_rad_s(i)));
        }
        d_torch_ = std::max(d_torch_, AbsDiff(c.torch_rate_m_s, want.torch_rate_m_s));
        max_torch_ = std::max(max_torch_, std::abs(c.torch_rate_m_s));
        ++commands_matched_;
      }
      it = pending_commands_.erase(it);
    }
  }

  wmr::model::PotentiometerParams pot_;
  wmr::model::RobotModel robot_;
  wmr::control::SlidingModeController law_;
  wmr::control::ControllerMemory memory_;
  std::unordered_map<std::uint64_t, wmr::control::ControllerOutput> float_;
  std::vector<wmr::msg::ControllerState> pending_;
  std::vector<wmr::msg::Command> pending_commands_;
  std::uint64_t commands_ = 0, commands_matched_ = 0, commands_safe_ = 0, commands_wrong_mode_ = 0;
  double d_wheel_ = 0, d_torch_ = 0, max_wheel_ = 0, max_torch_ = 0;
  double settle_s_;
  std::uint64_t sensors_ = 0, sensors_after_settle_ = 0;
  double sensor_e_[3] = {0, 0, 0};
  double last_t_s_ = 0;
  std::uint64_t states_ = 0, matched_ = 0, non_finite_ = 0;
  double d_s1_ = 0, d_s2_ = 0, max_s1_ = 0, max_s2_ = 0;
};

struct ObserverOptions {
  std::uint32_t domain = 0;
  std::string out;
  std::string pacing = "realtime";
  double settle_s = 5.0;
  std::string scenario;
};

void AddOptions(CLI::App& cli_app, ObserverOptions& o) {
  cli_app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  cli_app.add_option("--out", o.out, "JSON output file")->required();
  cli_app.add_option("--settle", o.settle_s, "score errors from this simulated time on [s]")
      ->check(wmr::app::NonNegativeUpTo(1e6));
  cli_app.add_option("--scenario", o.scenario,
                     "also check wmr/controller_state against this scenario's float law");
  cli_app.add_option("--pacing", o.pacing, "lockstep or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
}

// wmr/ground_truth: the sample and safe-state counts, the last sample, the largest errors after
// --settle.
class TruthScore {
 public:
  explicit TruthScore(double settle_s) : settle_s_(settle_s) {}

  void OnTruth(const wmr::msg::GroundTruth& g) {
    ++samples_;
    if (g.safe_state()) ++safe_;
    if (g.t_s() >= settle_s_) {
      max_e1_ = std::max(max_e1_, std::abs(g.e1_m()));
      max_e2_ = std::max(max_e2_, std::abs(g.e2_m()));
      max_e3_ = std::max(max_e3_, std::abs(g.e3_rad()));
    }
    last_ = g;
  }

  nlohmann::json Json() const {
    return {{"samples", samples_},
            {"safe_state_samples", safe_},
            {"t_s", last_.t_s()},
            {"final",
             {{"e1_m", last_.e1_m()},
              {"e2_m", last_.e2_m()},
              {"e3_rad", last_.e3_rad()},
              {"l_m", last_.l_m()}}},
            {"max_abs_after_settle", {{"e1_m", max_e1_}, {"e2_m", max_e2_}, {"e3_rad", max_e3_}}}};
  }

 private:
  double settle_s_;
  std::uint64_t samples_ = 0, safe_ = 0;
  double max_e1_ = 0, max_e2_ = 0, max_e3_ = 0;
  wmr::msg::GroundTruth last_;
};

// --scenario: the float law's checker and the topics it reads.
struct CheckedTopics {
  CheckedTopics(const ObserverOptions& o, wmr::dds::Node& node, wmr::dds::QosVariant variant)
      : checker(wmr::scenario::LoadScenario(o.scenario), o.settle_s),
        sensor(node.CreateReader<wmr::msg::SensorSample>(variant)),
        state(node.CreateReader<wmr::msg::ControllerState>(variant)),
        command(node.CreateReader<wmr::msg::Command>(variant)) {}

  void TakeAll() {
    wmr::msg::SensorSample ss;
    while (sensor.Take(ss)) checker.OnSensor(ss);
    wmr::msg::ControllerState cs;
    while (state.Take(cs)) checker.OnState(cs);
    wmr::msg::Command c;
    while (command.Take(c)) checker.OnCommand(c);
  }

  StateChecker checker;
  wmr::dds::Reader<wmr::msg::SensorSample> sensor;
  wmr::dds::Reader<wmr::msg::ControllerState> state;
  wmr::dds::Reader<wmr::msg::Command> command;
};

// Reads until stopped; the JSON to write.
nlohmann::json Observe(const ObserverOptions& o, wmr::app::StopSignal& stop) {
  wmr::dds::ParticipantOptions po;
  po.domain_id = o.domain;
  wmr::dds::ParticipantFactory factory(po, [](std::string_view) {});
  wmr::dds::Node node(factory);
  const auto variant =
      o.pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault;
  auto reader = node.CreateReader<wmr::msg::GroundTruth>(variant);
  std::optional<CheckedTopics> checked;
  if (!o.scenario.empty()) checked.emplace(o, node, variant);
  TruthScore truth(o.settle_s);
  wmr::msg::GroundTruth g;
  while (!stop.requested()) {
    // With --scenario the sensor samples (kept last, not all) must be taken as they come.
    reader.WaitForData(std::chrono::milliseconds(checked ? 2 : 100));
    while (reader.Take(g)) truth.OnTruth(g);
    if (checked) checked->TakeAll();
  }
  nlohmann::json j = truth.Json();
  if (checked) {
    j["controller_state"] = checked->checker.Json();
    j["command"] = checked->checker.CommandJson();
    j["sensor_errors"] = checked->checker.SensorJson();
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  namespace app = wmr::app;
  app::StopSignal stop;
  CLI::App cli_app{"wmr-serial-truth-observer: final and settled errors of wmr/ground_truth"};
  ObserverOptions o;
  AddOptions(cli_app, o);
  try {
    cli_app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli_app.exit(e) == 0 ? 0 : 2;
  }
  app::InitLog("wmr-serial-truth-observer", app::LogLevel::kWarn);
  try {
    const nlohmann::json j = Observe(o, stop);
    std::ofstream(o.out) << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("%s", e.what());
    return 1;
  }
  return 0;
}
