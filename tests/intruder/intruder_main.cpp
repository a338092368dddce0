// wmr-intruder: a participant that tries to steer robot 1 by writing plausible wmr/command
// samples (TORQUE, +-0.3 N m, seq from --seq-start) at --rate Hz for --duration s. It joins like
// any wmr-hil process (the profiles file and, with --security, a PKI identity), so the tests of
// tests/integration/security_intruders.py can try each way in: no certificate, a certificate of
// another CA, a valid certificate without write permission, forged permissions. It prints one
// JSON line: what it could create, its GUID prefix, how many readers ever matched its writer,
// how many samples it wrote.
//
// Exit codes: 0 wrote for the whole duration; 1 the participant could not be created (its
// security refused locally, the message says why); 2 bad usage; 10 the participant was created
// but Fast DDS refused the wmr/command writer (access control: no publish permission); it then
// stays in the domain for --duration before it exits.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include "wmr/app/cli_checks.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"

namespace wmr {
namespace {

struct Options {
  std::uint32_t domain = 0;
  std::string profiles;
  std::string security_dir;
  std::string security_identity = "intruder";
  std::string pacing = "realtime";
  std::uint16_t robot_id = 1;
  double rate_hz = 400.0;
  double duration_s = 4.0;
  std::uint64_t seq_start = 1'000'000;
  double torque_nm = 0.3;
};

void Report(const std::string& stage, const std::string& guid, std::int64_t matched,
            std::uint64_t written, const std::string& error) {
  std::ostringstream s;
  s << "{\"stage\": \"" << stage << "\", \"guid_prefix\": \"" << guid
    << "\", \"readers_matched_total\": " << matched << ", \"written\": " << written
    << ", \"error\": \"";
  for (char c : error) {
    if (c == '"' || c == '\\') s << '\\';
    s << (c == '\n' ? ' ' : c);
  }
  s << "\"}";
  std::cout << s.str() << std::endl;
}

int Run(const Options& o) {
  dds::ParticipantOptions po;
  po.profiles_file = o.profiles;
  po.domain_id = o.domain;
  po.security_dir = o.security_dir;
  po.security_identity = o.security_identity;
  std::unique_ptr<dds::ParticipantFactory> factory;
  std::unique_ptr<dds::Node> node;
  try {
    factory = std::make_unique<dds::ParticipantFactory>(po);
    node = std::make_unique<dds::Node>(*factory);
  } catch (const std::exception& e) {
    Report("participant-refused", "", 0, 0, e.what());
    return 1;
  }
  std::ostringstream guid;
  guid << node->participant().guid().guidPrefix;
  dds::Writer<msg::Command> writer;
  try {
    writer = node->CreateWriter<msg::Command>(o.pacing == "lockstep" ? dds::QosVariant::kLockstep
                                                                     : dds::QosVariant::kDefault);
  } catch (const std::exception& e) {
    // Stay in the domain for the duration all the same, as an intruder would: a participant
    // with a valid certificate authenticates, and still has nothing to write with.
    std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
    Report("writer-refused", guid.str(), 0, 0, e.what());
    return 10;
  }
  msg::Command c;
  c.robot_id(o.robot_id);
  c.mode(msg::TORQUE);
  std::uint64_t written = 0;
  const auto period = std::chrono::duration<double>(1.0 / o.rate_hz);
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o.duration_s)) {
    // Plausible: alternating turns of the full torque, seq running ahead of any real one.
    const double sign = (written / 50) % 2 == 0 ? 1.0 : -1.0;
    c.seq(o.seq_start + written);
    c.stamp_ns(dds::MonotonicNowNs());
    c.tau_rw_nm(sign * o.torque_nm);
    c.tau_lw_nm(-sign * o.torque_nm);
    if (writer.Write(c)) ++written;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  Report("wrote", guid.str(), static_cast<std::int64_t>(writer.status().counts().matches_total),
         written, "");
  return 0;
}

}  // namespace
}  // namespace wmr

int main(int argc, char** argv) {
  CLI::App cli{
      "wmr-intruder: tries to steer a robot by writing wmr/command (a test tool).\n"
      "Exit codes: 0 wrote, 1 participant refused, 2 usage, 10 writer refused."};
  wmr::Options o;
  std::string log_level = "warn";
  cli.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  cli.add_option("--profiles", o.profiles, "Fast DDS XML profiles file (default: loopback)");
  wmr::app::AddSecurityOptions(cli, o.security_dir, o.security_identity);
  cli.add_option("--pacing", o.pacing, "QoS profiles of the writer")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  cli.add_option("--robot-id", o.robot_id, "the robot to steer");
  cli.add_option("--rate", o.rate_hz, "samples per second")->check(wmr::app::NumberIn(1, 10000));
  cli.add_option("--duration", o.duration_s, "seconds of writing")
      ->check(wmr::app::PositiveUpTo(86400));
  cli.add_option("--seq-start", o.seq_start, "seq of the first command");
  cli.add_option("--torque", o.torque_nm, "wheel torque magnitude [N m]");
  cli.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  wmr::app::InitLog("wmr-intruder", wmr::app::ParseLogLevel(log_level));
  const int rc = wmr::Run(o);
  wmr::dds::ExitProcess(rc);
}
