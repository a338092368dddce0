// wmr-plant: the simulated robot as a DDS process. See plant_server/README.md.

#include <iostream>

#include "plant_node.hpp"
#include "wmr/app/cli_checks.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/scenario/robots_file.hpp"

int main(int argc, char** argv) {
  using namespace wmr;
  app::StopSignal stop;  // first: blocks SIGINT/SIGTERM before any DDS thread exists
  CLI::App cli_app{
      "wmr-plant: the simulated WMR (dynamics, torch slider, seam, sensors) on DDS.\n"
      "Publishes wmr/sensor and wmr/ground_truth every 10 ms cycle and applies wmr/command.\n"
      "Exit codes: 0 done or stopped, 1 error, 2 bad configuration, 3 no controller appeared,\n"
      "4 the controller was lost in lockstep."};
  app::NodeCli cli;
  cli.security_identity = "plant";
  app::AddNodeOptions(cli_app, cli);
  plant::PlantNodeOptions options;
  double duration_s = 0.0;
  cli_app.add_option("--duration", duration_s, "override the scenario's duration [s]")
      ->check(wmr::app::PositiveUpTo(1e6));
  cli_app
      .add_option("--command-timeout-cycles", options.command_timeout_cycles,
                  "real time: consecutive cycles without a fresh command before the safe "
                  "state (default 5 = 50 ms)")
      ->check(CLI::Range(1, 1000));
  cli_app
      .add_option("--stall-hold-cycles", options.stall_hold_cycles,
                  "real time: slots in a row this process slept through (a host stall) that are "
                  "integrated with the held command; beyond them the robot is put in its safe "
                  "state for the rest of the stall (default 25 = 250 ms)")
      ->check(CLI::Range(0, 100000));
  cli_app
      .add_option("--reply-timeout", options.reply_timeout_s,
                  "lockstep: seconds to wait for the command answering one sample")
      ->check(wmr::app::PositiveUpTo(3600));
  cli_app
      .add_option("--min-sensor-readers", options.min_sensor_readers,
                  "wait for this many wmr/sensor readers before starting (default 1, the "
                  "controller; the session launcher adds the recorder's)")
      ->check(CLI::Range(1, 64));
  cli_app.add_option("--min-truth-readers", options.min_truth_readers,
                     "wait for this many wmr/ground_truth readers before starting (the session "
                     "launcher asks for 1)");
  std::vector<std::string> gate_settings;
  cli_app.add_option("--command-gate", gate_settings, gate::kSettingHelp);
  app::AddRobotsOptions(cli_app, cli, "plant_server/README.md",
                        "--set and --duration then apply to every robot after its own set");
  if (auto code = app::ParseNodeCli(cli_app, cli, argc, argv, "wmr-plant", plant::kExitBadConfig))
    return *code;
  if (const auto error = app::RobotsOptionsError(cli_app, cli)) {
    WMR_LOG_ERROR("%s", error->c_str());
    return plant::kExitBadConfig;
  }
  std::vector<std::string> overrides = cli.overrides;
  if (duration_s > 0.0) overrides.push_back("duration_s=" + std::to_string(duration_s));
  if (cli.robots_file.empty()) {
    try {
      options.scenario = scenario::LoadScenario(cli.scenario, overrides);
    } catch (const std::exception& e) {
      WMR_LOG_ERROR("bad scenario: %s", e.what());
      return plant::kExitBadConfig;
    }
  }
  options.pacing = cli.pacing == "lockstep" ? plant::Pacing::kLockstep : plant::Pacing::kRealTime;
  app::ApplyNodeCli(cli, options);
  try {
    options.gate =
        gate::GateConfigFor({}, options.robot_id, options.command_timeout_cycles, gate_settings);
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("bad --command-gate: %s", e.what());
    return plant::kExitBadConfig;
  }
  if (!cli.robots_file.empty()) {
    try {
      for (scenario::RobotScenario& r : scenario::LoadRobotScenarios(cli.robots_file, overrides)) {
        plant::PlantRobotOptions robot;
        robot.robot_id = r.robot_id;
        robot.scenario = std::move(r.scenario);
        robot.stats_file = app::RobotStatsFile(cli.robot_stats_file, r.robot_id);
        robot.gate =
            gate::GateConfigFor({}, r.robot_id, options.command_timeout_cycles, gate_settings);
        const double period = robot.scenario.control_period_s;
        if (!options.robots.empty() && period != options.robots.front().scenario.control_period_s) {
          throw std::runtime_error(
              "robot " + std::to_string(r.robot_id) +
              ": control_period_s = " + std::to_string(period) +
              " differs from the first robot's: one process runs one cycle for all its robots");
        }
        options.robots.push_back(std::move(robot));
      }
    } catch (const std::exception& e) {
      WMR_LOG_ERROR("bad --robots: %s", e.what());
      return plant::kExitBadConfig;
    }
  }
  dds::ExitProcess(
      app::RunNode([&] { return plant::RunPlantNode(options, stop); }, plant::kExitError));
}
