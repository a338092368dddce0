// wmr-board-sim: emulates the robot's main board on a pseudo-terminal. See serial_bridge/README.md.

#include <CLI/CLI.hpp>
#include <iostream>

#include "board_sim.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/serial/board_session.hpp"

int main(int argc, char** argv) {
  using namespace wmr;
  app::StopSignal stop;  // first: blocks SIGINT/SIGTERM before any other thread exists
  CLI::App cli_app{
      "wmr-board-sim: the robot's main board behind a pseudo-terminal (board link protocol v1).\n"
      "--role robot: the robot itself (plant core, wheel speed servos, 10-bit potentiometers)\n"
      "reports SENSOR_REPORT every 10 ms and applies SETPOINT. --role controller: the board's\n"
      "fixed-point controllable-torch law answers each SIM_SENSOR with BOARD_SETPOINT.\n"
      "Runs until SIGINT/SIGTERM (or --duration). Exit codes: 0 done, 1 error, 2 bad options."};
  serial::BoardSimOptions options;
  std::string role = "robot";
  std::string scenario;
  std::vector<std::string> overrides;
  std::string log_level = "info";
  cli_app.add_option("--role", role, "robot or controller")
      ->check(CLI::IsMember({"robot", "controller"}));
  cli_app
      .add_option("--pty-link", options.pty_link,
                  "make this path a symlink to the pty's slave (the bridge's --port)")
      ->required();
  cli_app.add_option("--scenario", scenario, "scenario YAML file (robot, sensor, gains)")
      ->required();
  cli_app.add_option("--set", overrides, "override a scenario key")->take_all();
  cli_app
      .add_option("--timeout-cycles", options.timeout_cycles,
                  "cycles without a valid SETPOINT / SIM_SENSOR before the safe state")
      ->check(CLI::Range(1, 200));
  cli_app.add_option("--settle", options.settle_s, "score the errors from this time on [s]");
  cli_app.add_option("--duration", options.duration_s,
                     "stop this many seconds after the handshake (0: until a signal)");
  cli_app.add_option("--stats-file", options.stats_file, "write the counters here as JSON at exit");
  cli_app.add_flag("--publish-truth", options.publish_truth,
                   "robot role: publish the emulated robot's true state on wmr/ground_truth, "
                   "for scoring only (a real robot has none)");
  cli_app.add_option("--robot-id", options.robot_id, "--publish-truth: the samples' robot id");
  std::uint32_t domain = 0;
  std::string profiles;
  cli_app.add_option("--domain", domain, "--publish-truth: DDS domain id")
      ->check(CLI::Range(0, 232));
  cli_app.add_option("--profiles", profiles,
                     "--publish-truth: Fast DDS XML profiles (default: the shipped loopback)");
  cli_app
      .add_option("--min-truth-readers", options.min_truth_readers,
                  "--publish-truth: wait for this many wmr/ground_truth readers before creating "
                  "the pty")
      ->check(CLI::Range(0, 16));
  cli_app.add_option("--startup-timeout", options.startup_timeout_s,
                     "--publish-truth: how long to wait for those readers [s]");
  cli_app.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  try {
    cli_app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli_app.exit(e) == 0 ? 0 : app::ToInt(app::ExitCode::kBadInput);
  }
  app::InitLog("wmr-board-sim", app::ParseLogLevel(log_level));
  options.dds.domain_id = domain;
  if (!profiles.empty()) options.dds.profiles_file = profiles;
  options.role = role == "robot" ? serial::BoardRole::kRobot : serial::BoardRole::kController;
  try {
    options.scenario = scenario::LoadScenario(scenario, overrides);
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("bad scenario: %s", e.what());
    return app::ToInt(app::ExitCode::kBadInput);
  }
  try {
    // The board's clock is the protocol's: another control period cannot run on the link.
    serial::CheckLinkPeriod(options.scenario.control_period_s);
  } catch (const std::invalid_argument& e) {
    WMR_LOG_ERROR("bad scenario for the board link: %s", e.what());
    return 2;
  }
  try {
    return serial::RunBoardSim(options, stop);
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("%s", e.what());
    return app::ToInt(app::ExitCode::kError);
  }
}
