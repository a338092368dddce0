#pragma once
// The command-line options every DDS process shares, so that wmr-plant, wmr-controller and the
// tools spell them the same way.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "wmr/app/log.hpp"

namespace wmr::app {

struct NodeCli {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string pacing{"lockstep"};
  std::uint16_t robot_id{1};
  std::uint32_t domain{0};
  std::string profiles;
  std::string log_level{"info"};
  std::string stats_file;
  double startup_timeout_s{10.0};
  // DDS Security (docs/SECURITY.md): the PKI folder (scripts/make-pki.sh) and the identity in
  // it; a process fills its own default identity ("plant", ...) before parsing.
  std::string security_dir;
  std::string security_identity;
  // Several robots in one process (AddRobotsOptions): the robots file and the per-robot stats
  // file pattern.
  std::string robots_file;
  std::string robot_stats_file;
};

// --security DIR and --security-identity NAME, for every process that creates a participant.
inline void AddSecurityOptions(CLI::App& app, std::string& dir, std::string& identity) {
  app.add_option("--security", dir,
                 "DDS Security: the PKI folder made by scripts/make-pki.sh (authentication, access "
                 "control and encryption; docs/SECURITY.md)");
  app.add_option("--security-identity", identity,
                 "with --security: the identity (a component folder of the PKI) to join as")
      ->capture_default_str();
}

inline void AddNodeOptions(CLI::App& app, NodeCli& cli) {
  app.add_option("--scenario", cli.scenario, "scenario YAML file (sim/README.md)")->required();
  app.add_option("--set", cli.overrides, "override a scenario key: --set controller.gains.k1=0.6")
      ->take_all();
  app.add_option("--pacing", cli.pacing, "lockstep or realtime (chooses the QoS profiles)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--robot-id", cli.robot_id, "robot id: the DDS key of every sample");
  app.add_option("--domain", cli.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--profiles", cli.profiles,
                 "Fast DDS XML profiles file (default: FASTRTPS_DEFAULT_PROFILES_FILE, else the "
                 "shipped loopback-only config/dds/loopback.xml)");
  app.add_option("--log-level", cli.log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
  app.add_option("--stats-file", cli.stats_file,
                 "write the process's counters here as JSON at exit");
  app.add_option("--startup-timeout", cli.startup_timeout_s,
                 "seconds to wait for the peers to appear")
      ->check(CLI::PositiveNumber);
  AddSecurityOptions(app, cli.security_dir, cli.security_identity);
}

// --robots FILE and --robot-stats-file PATTERN, for a process that can serve several robots as
// instances of the same topics (after AddNodeOptions: --scenario is then not required).
// `readme` names the process's documentation, `then` says which options apply to every robot.
inline void AddRobotsOptions(CLI::App& app, NodeCli& cli, const std::string& readme,
                             const std::string& then) {
  app.get_option("--scenario")->required(false);
  app.add_option("--robots", cli.robots_file,
                 "serve several robots as instances of the same topics, one participant "
                 "(instead of --scenario and --robot-id): a robots file, each robot's "
                 "robot_id, scenario and set (" +
                     readme + "); " + then);
  app.add_option("--robot-stats-file", cli.robot_stats_file,
                 "with --robots: each robot's stats file, {id} replaced by its robot_id "
                 "(--stats-file then gets the process's own counters)");
}

// After parsing, with AddRobotsOptions: what is wrong in how --scenario, --robots, --robot-id and
// --robot-stats-file are combined, or nothing.
inline std::optional<std::string> RobotsOptionsError(const CLI::App& app, const NodeCli& cli) {
  if (cli.robots_file.empty() == cli.scenario.empty()) {
    return std::string("give --scenario FILE (one robot) or --robots FILE (several), not ") +
           (cli.robots_file.empty() ? "neither" : "both");
  }
  if (!cli.robots_file.empty() && app.count("--robot-id") > 0) {
    return "--robot-id is for one robot: with --robots each robot has its robot_id";
  }
  if (cli.robots_file.empty() && !cli.robot_stats_file.empty()) {
    return "--robot-stats-file is for --robots";
  }
  return std::nullopt;
}

// Parses the command line, then starts the log as `process` at --log-level. Returns the exit
// code when the program ends here (0 after --help, bad_config_exit for a bad option, with
// CLI11's message), nothing when it goes on.
inline std::optional<int> ParseNodeCli(CLI::App& app, const NodeCli& cli, int argc, char** argv,
                                       const char* process, int bad_config_exit) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : bad_config_exit;
  }
  InitLog(process, ParseLogLevel(cli.log_level));
  return std::nullopt;
}

// Copies what every DDS node takes from NodeCli into its options: robot_id, dds.profiles_file,
// dds.domain_id, dds.security_dir, dds.security_identity, startup_timeout_s, stats_file.
template <class NodeOptions>
void ApplyNodeCli(const NodeCli& cli, NodeOptions& options) {
  options.robot_id = cli.robot_id;
  options.dds.profiles_file = cli.profiles;
  options.dds.domain_id = cli.domain;
  options.dds.security_dir = cli.security_dir;
  options.dds.security_identity = cli.security_identity;
  options.startup_timeout_s = cli.startup_timeout_s;
  options.stats_file = cli.stats_file;
}

// --robot-stats-file PATTERN of a process serving several robots (--robots): PATTERN with each
// "{id}" replaced by `robot_id`; empty for an empty pattern (no file).
inline std::string RobotStatsFile(std::string pattern, std::uint16_t robot_id) {
  const std::string id = std::to_string(robot_id);
  for (std::size_t at = pattern.find("{id}"); at != std::string::npos;
       at = pattern.find("{id}", at + id.size())) {
    pattern.replace(at, 4, id);
  }
  return pattern;
}

// Runs a node: set-up code throws, main catches once, logs the reason in one line and exits
// with error_exit.
template <class Run>
int RunNode(Run&& run, int error_exit) {
  try {
    return run();
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("%s", e.what());
    return error_exit;
  }
}

}  // namespace wmr::app
