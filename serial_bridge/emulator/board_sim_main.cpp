// wmr-board-sim: emulates the robot's main board on a pseudo-terminal. See serial_bridge/README.md.

#include <CLI/CLI.hpp>
#include <iostream>

#include "board_sim.hpp"
#include "wmr/app/cli_checks.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/serial/board_session.hpp"

namespace {

using namespace wmr;

// The command line; the scenario and the DDS options are resolved into `options` after parsing.
struct CommandLine {
  serial::BoardSimOptions options;
  std::string role = "robot";
  std::string scenario;
  std::vector<std::string> overrides;
  std::string log_level = "info";
  std::uint32_t domain = 0;
  std::string profiles;
  std::string security_dir;
  std::string security_identity = "board";
  double answer_delay_us = 0.0;
  bool no_live_params = false;
};

void AddOptions(CLI::App& cli_app, CommandLine& cl) {
  serial::BoardSimOptions& options = cl.options;
  cli_app.add_option("--role", cl.role, "robot or controller")
      ->check(CLI::IsMember({"robot", "controller"}));
  cli_app
      .add_option("--pty-link", options.pty_link,
                  "make this path a symlink to the pty's slave (the bridge's --port)")
      ->required();
  cli_app.add_option("--scenario", cl.scenario, "scenario YAML file (robot, sensor, gains)")
      ->required();
  cli_app.add_option("--set", cl.overrides, "override a scenario key")->take_all();
  cli_app
      .add_option("--timeout-cycles", options.timeout_cycles,
                  "cycles without a valid SETPOINT / SIM_SENSOR before the safe state")
      ->check(CLI::Range(1, 200));
  cli_app.add_option("--settle", options.settle_s, "score the errors from this time on [s]")
      ->check(wmr::app::NonNegativeUpTo(1e6));
  cli_app
      .add_option("--answer-delay-us", cl.answer_delay_us,
                  "controller role: write each BOARD_SETPOINT this long after its SIM_SENSOR "
                  "arrived (default 0: at once), e.g. 5150 for a real board's wire and work time")
      ->check(wmr::app::NumberIn(0, 100000));
  cli_app
      .add_option("--duration", options.duration_s,
                  "stop this many seconds after the handshake (0: until a signal)")
      ->check(wmr::app::NonNegativeUpTo(1e6));
  cli_app.add_option("--stats-file", options.stats_file, "write the counters here as JSON at exit");
  cli_app.add_flag("--no-live-params", cl.no_live_params,
                   "controller role: a board without live parameters (no PARAM_SET in HELLO_ACK, "
                   "PARAM_SET ignored), like the PIC firmware");
  cli_app.add_flag("--publish-truth", options.publish_truth,
                   "robot role: publish the emulated robot's true state on wmr/ground_truth, "
                   "for scoring only (a real robot has none)");
  cli_app.add_option("--robot-id", options.robot_id, "--publish-truth: the samples' robot id");
  cli_app.add_option("--domain", cl.domain, "--publish-truth: DDS domain id")
      ->check(CLI::Range(0, 232));
  cli_app.add_option("--profiles", cl.profiles,
                     "--publish-truth: Fast DDS XML profiles (default: the shipped loopback)");
  app::AddSecurityOptions(cli_app, cl.security_dir, cl.security_identity);
  cli_app
      .add_option("--min-truth-readers", options.min_truth_readers,
                  "--publish-truth: wait for this many wmr/ground_truth readers before creating "
                  "the pty")
      ->check(CLI::Range(0, 16));
  cli_app
      .add_option("--startup-timeout", options.startup_timeout_s,
                  "--publish-truth: how long to wait for those readers [s]")
      ->check(wmr::app::PositiveUpTo(3600));
  cli_app.add_option("--log-level", cl.log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
}

// Completes cl.options (role, DDS, the scenario): kOk, or kBadInput with the reason logged.
app::ExitCode ResolveOptions(CommandLine& cl) {
  serial::BoardSimOptions& options = cl.options;
  options.dds.domain_id = cl.domain;
  if (!cl.profiles.empty()) options.dds.profiles_file = cl.profiles;
  options.dds.security_dir = cl.security_dir;
  options.dds.security_identity = cl.security_identity;
  options.role = cl.role == "robot" ? serial::BoardRole::kRobot : serial::BoardRole::kController;
  options.answer_delay_ns = static_cast<std::int64_t>(cl.answer_delay_us * 1e3);
  try {
    options.scenario = scenario::LoadScenario(cl.scenario, cl.overrides);
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("bad scenario: %s", e.what());
    return app::ExitCode::kBadInput;
  }
  try {
    // The board's clock is the protocol's: another control period cannot run on the link.
    serial::CheckLinkPeriod(options.scenario.control_period_s);
  } catch (const std::invalid_argument& e) {
    WMR_LOG_ERROR("bad scenario for the board link: %s", e.what());
    return app::ExitCode::kBadInput;
  }
  return app::ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  app::StopSignal stop;  // first: blocks SIGINT/SIGTERM before any other thread exists
  CLI::App cli_app{
      "wmr-board-sim: the robot's main board behind a pseudo-terminal (board link protocol v1).\n"
      "--role robot: the robot itself (plant core, wheel speed servos, 10-bit potentiometers)\n"
      "reports SENSOR_REPORT every 10 ms and applies SETPOINT. --role controller: the board's\n"
      "fixed-point controllable-torch law answers each SIM_SENSOR with BOARD_SETPOINT.\n"
      "Runs until SIGINT/SIGTERM (or --duration). Exit codes: 0 done, 1 error, 2 bad options."};
  CommandLine cl;
  AddOptions(cli_app, cl);
  try {
    cli_app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli_app.exit(e) == 0 ? 0 : app::ToInt(app::ExitCode::kBadInput);
  }
  app::InitLog("wmr-board-sim", app::ParseLogLevel(cl.log_level));
  if (const app::ExitCode rc = ResolveOptions(cl); rc != app::ExitCode::kOk) {
    return app::ToInt(rc);
  }
  try {
    cl.options.live_params = !cl.no_live_params;
    return serial::RunBoardSim(cl.options, stop);
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("%s", e.what());
    return app::ToInt(app::ExitCode::kError);
  }
}
