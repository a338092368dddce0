// wmr-serial-truth-observer: a test tool that subscribes wmr/ground_truth and, at exit (SIGTERM
// or --duration), writes the final errors and the largest errors after --settle seconds of
// simulated time as JSON. Used by tests/serial/hil_controller.py.
//
// With --scenario FILE it also checks wmr/controller_state against the floating-point
// controllable-torch law of that scenario: each state is matched by seq to the wmr/sensor sample
// it answers, the float law is run on that sample (errors from its raw potentiometer counts,
// Eq. (40)), and the largest |s1 - s1_float|, |s2 - s2_float| are written ("controller_state").

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <unordered_map>

#include "wmr/app/log.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/codec/codec.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/sim/scenario.hpp"

namespace {

// Float law vs the published wmr/controller_state, matched by seq.
class StateChecker {
 public:
  explicit StateChecker(const wmr::sim::Scenario& s)
      : pot_(s.plant.sensor.potentiometer), robot_(s.plant.plant.robot), law_(Params(s), robot_) {}

  void OnSensor(const wmr::msg::SensorSample& s) {
    wmr::model::Measurement m = wmr::codec::ToMeasurement(s);
    m.errors = wmr::model::ErrorsFromPotentiometers(m.raw, pot_);
    const wmr::control::ControllerOutput out = law_.Update(m, memory_);
    float_[s.seq()] = {out.s1, out.s2};
    Match();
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
  static wmr::control::ControllerParams Params(const wmr::sim::Scenario& s) {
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
      d_s1_ = std::max(d_s1_, std::abs(it->s1() - f->second.first));
      d_s2_ = std::max(d_s2_, std::abs(it->s2() - f->second.second));
      max_s1_ = std::max(max_s1_, std::abs(it->s1()));
      max_s2_ = std::max(max_s2_, std::abs(it->s2()));
      ++matched_;
      it = pending_.erase(it);
    }
  }

  wmr::model::PotentiometerParams pot_;
  wmr::model::RobotModel robot_;
  wmr::control::SlidingModeController law_;
  wmr::control::ControllerMemory memory_;
  std::unordered_map<std::uint64_t, std::pair<double, double>> float_;
  std::vector<wmr::msg::ControllerState> pending_;
  std::uint64_t states_ = 0, matched_ = 0, non_finite_ = 0;
  double d_s1_ = 0, d_s2_ = 0, max_s1_ = 0, max_s2_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  using wmr::app::StopSignal;
  namespace app = wmr::app;
  namespace msg = wmr::msg;
  StopSignal stop;
  CLI::App cli_app{"wmr-serial-truth-observer: final and settled errors of wmr/ground_truth"};
  std::uint32_t domain = 0;
  std::string out;
  std::string pacing = "realtime";
  double settle_s = 5.0;
  std::string scenario;
  cli_app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  cli_app.add_option("--out", out, "JSON output file")->required();
  cli_app.add_option("--settle", settle_s, "score errors from this simulated time on [s]");
  cli_app.add_option("--scenario", scenario,
                     "also check wmr/controller_state against this scenario's float law");
  cli_app.add_option("--pacing", pacing, "lockstep or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  try {
    cli_app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli_app.exit(e) == 0 ? 0 : 2;
  }
  app::InitLog("wmr-serial-truth-observer", app::LogLevel::kWarn);
  try {
    wmr::dds::ParticipantOptions po;
    po.domain_id = domain;
    wmr::dds::ParticipantFactory factory(po, [](std::string_view) {});
    wmr::dds::Node node(factory);
    auto reader = node.CreateReader<msg::GroundTruth>(
        pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault);
    const auto variant =
        pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault;
    std::optional<StateChecker> checker;
    wmr::dds::Reader<msg::SensorSample> sensor;
    wmr::dds::Reader<msg::ControllerState> state;
    if (!scenario.empty()) {
      checker.emplace(wmr::sim::LoadScenario(scenario));
      sensor = node.CreateReader<msg::SensorSample>(variant);
      state = node.CreateReader<msg::ControllerState>(variant);
    }
    std::uint64_t samples = 0, safe = 0;
    double max_e1 = 0, max_e2 = 0, max_e3 = 0;
    msg::GroundTruth g, last;
    while (!stop.requested()) {
      // With --scenario the sensor samples (kept last, not all) must be taken as they come.
      reader.WaitForData(std::chrono::milliseconds(checker ? 2 : 100));
      while (reader.Take(g)) {
        ++samples;
        if (g.safe_state()) ++safe;
        if (g.t_s() >= settle_s) {
          max_e1 = std::max(max_e1, std::abs(g.e1_m()));
          max_e2 = std::max(max_e2, std::abs(g.e2_m()));
          max_e3 = std::max(max_e3, std::abs(g.e3_rad()));
        }
        last = g;
      }
      if (checker) {
        msg::SensorSample ss;
        while (sensor.Take(ss)) checker->OnSensor(ss);
        msg::ControllerState cs;
        while (state.Take(cs)) checker->OnState(cs);
      }
    }
    nlohmann::json j = {
        {"samples", samples},
        {"safe_state_samples", safe},
        {"t_s", last.t_s()},
        {"final",
         {{"e1_m", last.e1_m()},
          {"e2_m", last.e2_m()},
          {"e3_rad", last.e3_rad()},
          {"l_m", last.l_m()}}},
        {"max_abs_after_settle", {{"e1_m", max_e1}, {"e2_m", max_e2}, {"e3_rad", max_e3}}}};
    if (checker) j["controller_state"] = checker->Json();
    std::ofstream(out) << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("%s", e.what());
    return 1;
  }
  return 0;
}
