#include "command_line.hpp"

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "dds_peer.hpp"
#include "udp_peer.hpp"
#include "wmr/app/cli_checks.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/app/stop_signal.hpp"

namespace wmr::latency {
namespace {

const std::vector<std::string> kTransports{"udp", "shm", "datasharing", "custom"};
const std::vector<std::string> kReliabilities{"best_effort", "reliable"};
const std::vector<std::string> kDispatches{"listener", "waitset"};

void AddPeerOptions(CLI::App& app, PeerOptions& o, bool dds) {
  if (dds) {
    app.add_option("--transport", o.transport,
                   "udp (config/dds/loopback.xml), shm (shm.xml) or datasharing (datasharing.xml)")
        ->check(CLI::IsMember(kTransports));
    app.add_option("--profiles", o.profiles, "Fast DDS XML profiles file (overrides --transport)");
    app::AddSecurityOptions(app, o.security_dir, o.security_identity);
    app.add_option("--reliability", o.reliability,
                   "best_effort (wmr_<topic>_* profiles) or reliable (wmr_<topic>_lockstep_*)")
        ->check(CLI::IsMember(kReliabilities));
    app.add_option("--dispatch", o.dispatch, "listener or waitset")
        ->check(CLI::IsMember(kDispatches));
    app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
    app.add_option("--mode", o.mode, "afap (one in flight) or rate")
        ->check(CLI::IsMember({"afap", "rate"}));
    app.add_option("--rate", o.rate_hz, "pings per second in --mode rate")
        ->check(wmr::app::NumberIn(0.1, 100000));
    app.add_option("--startup-timeout", o.startup_timeout_s, "seconds to match the peer")
        ->check(wmr::app::PositiveUpTo(3600));
  }
  app.add_option("--payload", o.payload, "sensor, or a size in bytes up to 64k (e.g. 1024, 16k)");
  app.add_option("--count", o.count, "measured round trips")->check(CLI::Range(1, 10'000'000));
  app.add_option("--warmup", o.warmup, "round trips before the measured ones");
  app.add_option("--reply-timeout", o.reply_timeout_s, "seconds after which a reply is lost")
      ->check(wmr::app::PositiveUpTo(3600));
  app.add_option("--max-seconds", o.max_seconds, "hard bound on this process's life")
      ->check(wmr::app::PositiveUpTo(86400));
  app.add_option("--out", o.out, "result JSON (ping) or statistics JSON (echo)");
}

// The matrix's axes: which configurations run.
void AddMatrixAxes(CLI::App& app, RunOptions& run) {
  app.add_option("--transport", run.transports,
                 "udp,shm,datasharing (datasharing: config/dds/datasharing.xml, UDPv4 on "
                 "127.0.0.1 with data-sharing delivery; payloads 1k, 16k, 64k only)")
      ->delimiter(',')
      ->check(CLI::IsMember(kTransports));
  app.add_option("--reliability", run.reliabilities, "best_effort,reliable")
      ->delimiter(',')
      ->check(CLI::IsMember(kReliabilities));
  app.add_option("--dispatch", run.dispatches, "listener,waitset")
      ->delimiter(',')
      ->check(CLI::IsMember(kDispatches));
  app.add_option("--payload", run.payloads,
                 "sensor (wmr::msg::SensorSample, answered by a Command) and/or blob sizes in "
                 "bytes up to 64k, e.g. sensor,1k,16k,64k")
      ->delimiter(',');
  app.add_option("--echo", run.echoes,
                 "who answers: latency (wmr-latency echo) and/or controller (the real "
                 "wmr-controller process: the ping plays the plant; payload sensor only)")
      ->delimiter(',')
      ->check(CLI::IsMember({"latency", "controller"}));
  app.add_option("--relays", run.relays,
                 "relay processes between ping and echo (a chain; each adds 2 DDS hops to the "
                 "round trip and uses one more domain), e.g. 0,1,3")
      ->delimiter(',')
      ->check(CLI::Range(0, 16));
  app.add_option("--security", run.security,
                 "off and/or on: each configuration without and with DDS Security "
                 "(authentication, access control, encryption), side by side; on needs --pki")
      ->delimiter(',')
      ->check(CLI::IsMember({"off", "on"}));
  app.add_option("--pki", run.pki,
                 "--security on: the PKI folder (scripts/make-pki.sh DIR --components "
                 "latency,controller)");
  app.add_option("--controller-exe", run.controller_exe,
                 "wmr-controller for --echo controller (default: ../controller/wmr-controller "
                 "next to this executable's folder)");
  app.add_option("--controller-scenario", run.controller_scenario,
                 "its --scenario (default: scenarios/paper-controllable-sat.yaml of the source "
                 "tree)");
}

// How each configuration runs, and what is written.
void AddMatrixRunOptions(CLI::App& app, RunOptions& run, std::string& log_level) {
  app.add_option("--mode", run.mode,
                 "afap: one round trip in flight, back to back; rate: fixed rate")
      ->check(CLI::IsMember({"afap", "rate"}));
  app.add_option("--rate", run.rate_hz, "pings per second in --mode rate")
      ->check(wmr::app::NumberIn(0.1, 100000));
  app.add_option("--count", run.count, "measured round trips per configuration")
      ->check(CLI::Range(1, 10'000'000));
  app.add_option("--warmup", run.warmup, "round trips before the measured ones (not counted)");
  app.add_option("--domain", run.domain, "first DDS domain id (configuration i uses domain + i)")
      ->check(CLI::Range(0, 232));
  app.add_option("--profiles", run.profiles,
                 "your own Fast DDS XML profiles file for every configuration (default: the "
                 "transport's shipped config/dds/loopback.xml or shm.xml)");
  app.add_option("--json", run.json, "write the results as JSON to FILE");
  app.add_option("--plot", run.plot, "write a percentile plot (gnuplot) to FILE.png");
  app.add_flag("--baselines", run.baselines,
               "also measure raw UDP on 127.0.0.1, the bare Fast DDS ping-pong and, if it is "
               "installed, Cyclone DDS's ddsperf (one run per reliability)");
  app.add_option("--ddsperf-seconds", run.ddsperf_seconds, "length of each ddsperf run")
      ->check(wmr::app::NumberIn(2, 600));
  app.add_flag("--quick", run.quick,
               "the default matrix in a few seconds: udp,shm x best_effort,reliable, listener, "
               "sensor payload, and datasharing x best_effort,reliable with the 1k plain payload, "
               "2000 round trips each, with --baselines");
  app.add_flag("--external-echo", run.external_echo,
               "do not start the echo: it was started by hand with `wmr-latency echo` (one "
               "configuration, --domain is used as is)");
  app.add_flag("--keep-temp", run.keep_temp, "keep the children's JSON files in /tmp");
  app.add_option("--reply-timeout", run.reply_timeout_s, "seconds after which a reply is lost")
      ->check(wmr::app::PositiveUpTo(3600));
  app.add_option("--startup-timeout", run.startup_timeout_s, "seconds to match the peer")
      ->check(wmr::app::PositiveUpTo(3600));
  app.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
}

// The sides of one configuration, which the matrix runner starts as child processes.
void AddSideSubcommands(CLI::App& app, CommandLine& cl) {
  PeerOptions& peer = cl.peer;
  cl.ping = app.add_subcommand("ping", "the ping side of one configuration (one process)");
  cl.echo = app.add_subcommand("echo", "the echo side: answers every ping until SIGTERM");
  cl.relay = app.add_subcommand(
      "relay", "one link of a chain: pings from --domain to --to-domain, answers back");
  AddPeerOptions(*cl.relay, peer, true);
  cl.relay->add_option("--to-domain", peer.to_domain, "the echo's side")->check(CLI::Range(0, 232));
  cl.relay->add_option("--log-level", cl.log_level, "debug, info, warn or error");
  cl.udp_ping = app.add_subcommand("udp-ping", "raw UDP ping to 127.0.0.1:--port");
  cl.udp_echo = app.add_subcommand("udp-echo", "raw UDP echo on 127.0.0.1");
  for (auto* sub : {cl.ping, cl.echo}) {
    AddPeerOptions(*sub, peer, true);
    sub->add_option("--log-level", cl.log_level, "debug, info, warn or error");
  }
  AddPeerOptions(*cl.udp_ping, peer, false);
  cl.udp_ping->add_option("--port", peer.port, "the echo's UDP port on 127.0.0.1")->required();
  cl.udp_ping->add_option("--log-level", cl.log_level, "debug, info, warn or error");
  AddPeerOptions(*cl.udp_echo, peer, false);
  cl.udp_echo->add_option("--port-file", peer.port_file, "write the bound port here")->required();
  cl.udp_echo->add_option("--log-level", cl.log_level, "debug, info, warn or error");
}

// The analyses that run no ping-pong (subcommands.hpp).
void AddAnalysisSubcommands(CLI::App& app, CommandLine& cl) {
  BudgetOptions& b = cl.budget;
  auto* budget = app.add_subcommand(
      "budget",
      "the real-time loop's budget per cycle from a recording (wmr-record / wmr-hil run): "
      "sensor written -> command written -> plant applied, joined by seq (stamp_ns)");
  budget->add_option("file", b.file, "the recording (.mcap)")->required();
  budget->add_option("--json", b.json, "write the budget as JSON to FILE");
  budget->add_option("--plot", b.plot, "write a plot (gnuplot) to FILE.png");
  budget->add_option("--robot-id", b.robot_id, "the robot whose cycles to join");
  budget->add_option("--period-ms", b.period_ms, "the control period [ms]")
      ->check(wmr::app::PositiveUpTo(10000));
  budget->add_flag("--allow-incomplete", b.allow_incomplete,
                   "read a recording without a footer (recorder killed)");
  cl.budget_command = budget;
  WakeupOptions& w = cl.wakeup;
  auto* wakeup = app.add_subcommand(
      "wakeup", "wake-up lateness of a bare periodic loop (wmr::loop::PeriodicExecutor)");
  wakeup->add_option("--seconds", w.seconds, "how long to run")
      ->check(wmr::app::NumberIn(0.01, 3600));
  wakeup->add_option("--period-ms", w.period_ms, "the period [ms]")
      ->check(wmr::app::NumberIn(0.01, 10000));
  wakeup->add_flag("!--default-slack", w.minimal_timer_slack,
                   "keep the kernel's default timer slack (default: 1 ns)");
  wakeup->add_option("--json", w.json, "write the result as JSON to FILE");
  cl.wakeup_command = wakeup;
}

// The log's process name: the subcommand that runs.
std::string ProcessName(const CommandLine& cl) {
  return cl.ping->parsed()       ? "wmr-latency ping"
         : cl.echo->parsed()     ? "wmr-latency echo"
         : cl.relay->parsed()    ? "wmr-latency relay"
         : cl.udp_ping->parsed() ? "wmr-latency udp-ping"
         : cl.udp_echo->parsed() ? "wmr-latency udp-echo"
                                 : "wmr-latency";
}

// A ping-pong side or the matrix; throws on bad input.
int RunPingPong(CommandLine& cl) {
  wmr::app::InitLog(ProcessName(cl), wmr::app::ParseLogLevel(cl.log_level));
  if (cl.ping->parsed()) return RunDdsPing(cl.peer);
  if (cl.udp_ping->parsed()) {
    // The raw datagram is as large as the DDS ping of the same payload would be on the wire
    // (its CDR size, encapsulation included).
    return RunUdpPing(cl.peer, PingSerializedBytes(cl.peer.payload));
  }
  if (cl.echo->parsed() || cl.relay->parsed() || cl.udp_echo->parsed()) {
    wmr::app::StopSignal stop;  // before any DDS entity or socket thread
    if (cl.relay->parsed()) return RunDdsRelay(cl.peer, stop);
    return cl.echo->parsed() ? RunDdsEcho(cl.peer, stop) : RunUdpEcho(cl.peer, stop);
  }
  RunOptions& run = cl.run;
  run.log_level = cl.log_level;
  if (run.quick) ApplyQuick(run);
  if (!run.profiles.empty()) run.transports = {"custom"};
  return RunMatrix(run);
}

}  // namespace

void AddOptions(CLI::App& app, CommandLine& cl) {
  app.require_subcommand(0, 1);
  AddMatrixAxes(app, cl.run);
  AddMatrixRunOptions(app, cl.run, cl.log_level);
  AddSideSubcommands(app, cl);
  AddAnalysisSubcommands(app, cl);
}

int RunCommandLine(CommandLine& cl) {
  if (cl.budget_command->parsed()) return RunBudget(cl.budget);
  if (cl.wakeup_command->parsed()) {
    try {
      return RunWakeup(cl.wakeup);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "wmr-latency wakeup: %s\n", e.what());
      return wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
    }
  }
  try {
    return RunPingPong(cl);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmr-latency: %s\n", e.what());
    return wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
  }
}

}  // namespace wmr::latency
