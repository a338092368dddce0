// wmr-test-command-writer: a second writer of wmr/command, for the tests of the command gate
// (services/gate, tests/integration/command_intruders.py). It joins the domain with the shipped
// loopback profile (or --dds-profiles) and writes commands for --robot-id at --rate-hz for
// --duration seconds, of one --kind:
//   jump         TORQUE +-0.3 N m, seq from 1 000 000 up (issue 13's intruder: no sample answered)
//   answer       answers every wmr/sensor sample it reads with a plausible command that turns the
//                robot off the seam (wheel set-points 2 and 6 rad/s), the sample's own seq
//   nan          the same, with a NaN set-point
//   range        the same, with a torque of 1000 N m
//   robot        the same, for robot_id + 1
//   old          the same, answering the sample 100 before
// At exit it prints {"written": N, "sensor_samples": M} on stdout.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "wmr/app/cli_checks.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"

namespace {

struct Options {
  std::uint32_t domain = 0;
  std::string profiles;
  std::uint16_t robot_id = 1;
  std::string kind = "jump";
  double rate_hz = 1000.0;
  double duration_s = 1.0;
};

wmr::msg::Command Plausible(const Options& o, std::uint64_t seq) {
  wmr::msg::Command c;
  c.robot_id(o.robot_id);
  c.seq(seq);
  c.stamp_ns(wmr::dds::MonotonicNowNs());
  if (o.kind == "jump" || o.kind == "range") {
    const double tau = o.kind == "range" ? 1000.0 : 0.3;
    c.mode(wmr::msg::TORQUE);
    c.tau_rw_nm(seq % 2 == 0 ? tau : -tau);
    c.tau_lw_nm(-c.tau_rw_nm());
    return c;
  }
  c.mode(wmr::msg::WHEEL_SPEED);
  c.w_rw_sp_rad_s(o.kind == "nan" ? std::numeric_limits<double>::quiet_NaN() : 2.0);
  c.w_lw_sp_rad_s(6.0);
  if (o.kind == "robot") c.robot_id(static_cast<std::uint16_t>(o.robot_id + 1));
  if (o.kind == "old") c.seq(seq >= 100 ? seq - 100 : 0);
  return c;
}

int Run(const Options& o, wmr::app::StopSignal& stop) {
  wmr::dds::ParticipantOptions po;
  po.domain_id = o.domain;
  if (!o.profiles.empty()) po.profiles_file = o.profiles;
  wmr::dds::ParticipantFactory factory(po, [](std::string_view) {});
  wmr::dds::Node node(factory);
  auto writer = node.CreateWriter<wmr::msg::Command>(wmr::dds::QosVariant::kDefault);
  auto sensor = node.CreateReader<wmr::msg::SensorSample>(wmr::dds::QosVariant::kDefault);
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o.rate_hz));
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::nanoseconds(static_cast<std::int64_t>(o.duration_s * 1e9));
  std::uint64_t written = 0, samples = 0, jump_seq = 1'000'000;
  auto next = std::chrono::steady_clock::now();
  while (!stop.requested() && std::chrono::steady_clock::now() < end) {
    if (o.kind == "jump") {
      if (writer.Write(Plausible(o, jump_seq++))) ++written;
      next += period;
      stop.WaitFor(std::max(std::chrono::nanoseconds(0),
                            std::chrono::duration_cast<std::chrono::nanoseconds>(
                                next - std::chrono::steady_clock::now())));
      continue;
    }
    sensor.WaitForData(std::chrono::milliseconds(20));
    wmr::msg::SensorSample s;
    while (sensor.Take(s)) {
      ++samples;
      if (writer.Write(Plausible(o, s.seq()))) ++written;
    }
  }
  std::cout << nlohmann::json{{"kind", o.kind}, {"written", written}, {"sensor_samples", samples}}
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  wmr::app::StopSignal stop;
  Options o;
  CLI::App cli{"wmr-test-command-writer: a second wmr/command writer for the command gate's tests"};
  cli.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  cli.add_option("--dds-profiles", o.profiles, "Fast DDS XML profiles (default: the shipped one)");
  cli.add_option("--robot-id", o.robot_id, "robot_id of the commands");
  cli.add_option("--kind", o.kind, "jump, answer, nan, range, robot or old")
      ->check(CLI::IsMember({"jump", "answer", "nan", "range", "robot", "old"}));
  cli.add_option("--rate-hz", o.rate_hz, "jump: commands per second")
      ->check(wmr::app::NumberIn(1, 20000));
  cli.add_option("--duration", o.duration_s, "seconds of writing")
      ->check(wmr::app::PositiveUpTo(86400));
  CLI11_PARSE(cli, argc, argv);
  try {
    return Run(o, stop);
  } catch (const std::exception& e) {
    std::cerr << "wmr-test-command-writer: " << e.what() << "\n";
    return 1;
  }
}
