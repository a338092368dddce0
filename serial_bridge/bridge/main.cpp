// wmr-serial-bridge: wmr-hil's DDS topics to and from the robot's main board over a serial link.
// See serial_bridge/README.md.

#include "bridge_node.hpp"
#include "wmr/app/cli_checks.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/serial/baud_rate.hpp"
#include "wmr/serial/board_session.hpp"

int main(int argc, char** argv) {
  using namespace wmr;
  app::StopSignal stop;  // first: blocks SIGINT/SIGTERM before any DDS thread exists
  CLI::App cli_app{
      "wmr-serial-bridge: the robot's main board on DDS (board link protocol v1).\n"
      "--role robot: publishes wmr/sensor from each SENSOR_REPORT and sends each wmr/command\n"
      "(mode WHEEL_SPEED: run wmr-controller with --set controller.output=wheel_speed) as\n"
      "SETPOINT. --role controller: sends each wmr/sensor as SIM_SENSOR and publishes each\n"
      "BOARD_SETPOINT as wmr/command. Runs until SIGINT/SIGTERM.\n"
      "Exit codes: 0 stopped, 1 error, 2 bad configuration, 3 the DDS peers never appeared."};
  app::NodeCli cli;
  app::AddNodeOptions(cli_app, cli);
  serial::BridgeOptions options;
  std::string role = "robot";
  double link_timeout_ms = 50.0;
  cli_app.add_option("--port", options.port, "serial device (or a symlink to a pty)")->required();
  cli_app.add_option("--baud", options.baud_rate,
                     "baud rate (8N1, raw; default 115200): a termios rate, or any other up to "
                     "4000000 (e.g. 250000) through termios2 BOTHER; a pty ignores it");
  cli_app.add_flag("--wait-for-port", options.wait_for_port,
                   "wait (retrying) for a --port that does not exist yet, instead of failing");
  cli_app.add_option("--role", role, "robot or controller")
      ->check(CLI::IsMember({"robot", "controller"}));
  cli_app
      .add_option("--link-timeout-ms", link_timeout_ms,
                  "no valid frame from the board for this long: safe state (default 50 = 5 "
                  "cycles)")
      ->check(CLI::Range(10.0, 5000.0));
  cli_app
      .add_option("--command-timeout-cycles", options.command_timeout_cycles,
                  "robot role: consecutive reports without an answering wmr/command before "
                  "SETPOINT zero (default 5)")
      ->check(CLI::Range(1, 1000));
  double quality_window_ms = 1000.0;
  cli_app
      .add_option("--max-rejected-ratio", options.link_quality.max_rejected_ratio,
                  "more than this share of the frames received over --quality-window-ms "
                  "rejected: link bad, ESTOP reason 10 and the safe state (default 0.1 = 10 %, "
                  "PROTOCOL.md 3; 1 = never)")
      ->check(wmr::app::NumberIn(0, 1));
  cli_app.add_option("--quality-window-ms", quality_window_ms, "the sliding window (default 1000)")
      ->check(wmr::app::NumberIn(100, 60000));
  cli_app
      .add_option("--quality-min-frames", options.link_quality.min_frames,
                  "no verdict on fewer frames in the window (default 50)")
      ->check(CLI::Range(1, 100000));
  cli_app
      .add_option("--duration", options.duration_s,
                  "stop after this many seconds in session (0: until a signal)")
      ->check(wmr::app::NonNegativeUpTo(1e6));
  std::vector<std::string> gate_settings;
  cli_app.add_option(
      "--command-gate", gate_settings,
      std::string("robot role: ") + gate::kSettingHelp + " (on_invalid default safe)");
  if (auto code = app::ParseNodeCli(cli_app, cli, argc, argv, "wmr-serial-bridge",
                                    serial::kBridgeExitBadConfig))
    return *code;
  try {
    options.scenario = scenario::LoadScenario(cli.scenario, cli.overrides);
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("bad scenario: %s", e.what());
    return serial::kBridgeExitBadConfig;
  }
  try {
    // The board's cycle is the protocol's: another control period cannot run on the link.
    serial::CheckLinkPeriod(options.scenario.control_period_s);
  } catch (const std::invalid_argument& e) {
    WMR_LOG_ERROR("bad scenario for the board link: %s", e.what());
    return serial::kBridgeExitBadConfig;
  }
  if (const std::string why = serial::BaudRateProblem(options.baud_rate); !why.empty()) {
    WMR_LOG_ERROR("bad --baud: %s", why.c_str());
    return serial::kBridgeExitBadConfig;
  }
  options.role = role == "robot" ? serial::Role::kRobot : serial::Role::kController;
  options.link_timeout_s = link_timeout_ms * 1e-3;
  options.link_quality.window_ns = static_cast<std::int64_t>(quality_window_ms * 1e6);
  options.qos = cli.pacing == "lockstep" ? dds::QosVariant::kLockstep : dds::QosVariant::kDefault;
  // The bridge's identity follows its role: it publishes what the component it stands for does.
  if (cli.security_identity.empty()) cli.security_identity = "bridge-" + role;
  app::ApplyNodeCli(cli, options);
  try {
    options.gate = gate::GateConfigFor(serial::DefaultBridgeGate(), options.robot_id,
                                       options.command_timeout_cycles, gate_settings);
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("bad --command-gate: %s", e.what());
    return serial::kBridgeExitBadConfig;
  }
  return app::RunNode([&] { return serial::RunBridge(options, stop); }, serial::kBridgeExitError);
}
