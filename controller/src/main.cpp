// wmr-controller: the paper's sliding-mode controllers as a DDS process. See controller/README.md.

#include "controller_node.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/scenario/robots_file.hpp"

int main(int argc, char** argv) {
  using namespace wmr;
  app::StopSignal stop;  // first: blocks SIGINT/SIGTERM before any DDS thread exists
  CLI::App cli_app{
      "wmr-controller: answers every wmr/sensor sample with wmr/command and\n"
      "wmr/controller_state, using the controller of the scenario (controller.law).\n"
      "Runs until SIGINT/SIGTERM. Exit codes: 0 stopped, 1 error, 2 bad configuration,\n"
      "3 the state readers never appeared."};
  app::NodeCli cli;
  cli.security_identity = "controller";
  app::AddNodeOptions(cli_app, cli);
  control::ControllerNodeOptions options;
  cli_app.add_option("--min-state-readers", options.min_state_readers,
                     "wait for this many wmr/controller_state readers before answering (the "
                     "session launcher asks for 1)");
  std::vector<std::string> changes;
  cli_app
      .add_option("--change", changes,
                  "SEQ:name=value[,name=value...]: change live parameters before the update of "
                  "sample SEQ (controller/README.md, \"Live parameters\"); repeatable")
      ->take_all();
  app::AddRobotsOptions(cli_app, cli, "controller/README.md",
                        "--set and --change then apply to every robot");
  if (auto code = app::ParseNodeCli(cli_app, cli, argc, argv, "wmr-controller",
                                    app::ToInt(app::ExitCode::kBadInput)))
    return *code;
  const int bad = app::ToInt(app::ExitCode::kBadInput);
  if (const auto error = app::RobotsOptionsError(cli_app, cli)) {
    WMR_LOG_ERROR("%s", error->c_str());
    return bad;
  }
  if (cli.robots_file.empty()) {
    try {
      options.scenario = scenario::LoadScenario(cli.scenario, cli.overrides);
    } catch (const std::exception& e) {
      WMR_LOG_ERROR("bad scenario: %s", e.what());
      return bad;
    }
    // Scheduled changes are part of the configuration: checked here, as the scenario is.
    try {
      options.scheduled_changes =
          control::CheckedScheduledChanges(changes, options.scenario.controller);
    } catch (const std::exception& e) {
      WMR_LOG_ERROR("bad --change: %s", e.what());
      return bad;
    }
  } else {
    try {
      for (scenario::RobotScenario& r :
           scenario::LoadRobotScenarios(cli.robots_file, cli.overrides)) {
        control::ControllerRobotOptions robot;
        robot.robot_id = r.robot_id;
        robot.scenario = std::move(r.scenario);
        const std::string who = "robot " + std::to_string(r.robot_id) + ": ";
        try {
          robot.scheduled_changes =
              control::CheckedScheduledChanges(changes, robot.scenario.controller);
        } catch (const std::exception& e) {
          throw std::runtime_error(who + "--change: " + e.what());
        }
        robot.stats_file = app::RobotStatsFile(cli.robot_stats_file, r.robot_id);
        options.robots.push_back(std::move(robot));
      }
    } catch (const std::exception& e) {
      WMR_LOG_ERROR("bad --robots: %s", e.what());
      return bad;
    }
  }
  options.qos = cli.pacing == "lockstep" ? dds::QosVariant::kLockstep : dds::QosVariant::kDefault;
  app::ApplyNodeCli(cli, options);
  dds::ExitProcess(app::RunNode([&] { return control::RunControllerNode(options, stop); },
                                app::ToInt(app::ExitCode::kError)));
}
