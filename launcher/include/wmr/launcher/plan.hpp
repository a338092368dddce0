#pragma once

// The plan of a run: which processes start, in which order, with which command line, files and
// role. A pure function of the loaded session, the scenario's duration, the command-line
// overrides and where the executables are: nothing here starts a process or touches DDS. Every
// flag a child gets is built here (through KindTable()'s argument builders, session.cpp).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/launcher/session.hpp"

namespace wmr::launcher {

// What the command line changes in a session (wmr-hil run --domain, --duration, ...).
struct SessionOverrides {
  std::optional<std::uint32_t> domain_id;
  std::optional<double> duration_s;
  std::optional<double> watchdog_s;
  std::filesystem::path dds_security;       // --security: overrides dds_security
  std::vector<std::string> set_plant;       // appended to the plant's set:
  std::vector<std::string> set_controller;  // appended to the controller's set:
};
// The session with the overrides applied. Throws config::ConfigError naming the flag.
Session ApplyOverrides(Session session, const SessionOverrides& overrides);
// The scenario overrides the plant's scenario is loaded with: its set: and the session's
// duration_s (what the launcher uses for the duration and the number of samples).
std::vector<std::string> ScenarioOverrides(const Session& session);

// One process of the run.
struct PlannedProcess {
  std::string name;       // "plant", or "plant.board" for a kind with several processes
  std::string component;  // "plant", "controller", "recorder"
  std::string kind;       // the component's kind ("sim", "serial-emulated", ...)
  std::filesystem::path executable;
  std::vector<std::string> argv;     // argv[0] is the executable
  std::filesystem::path log;         // DIR/<name>.log: its stdout and stderr
  std::filesystem::path stats_file;  // DIR/<name>.stats.json
  std::filesystem::path port;        // serial kinds: the device or the emulator's pty link
  bool makes_port{false};            // it creates `port`: the next process starts once that exists
  bool ends_session{false};          // its exit ends the run (the process that owns robot time)
  RestartPolicy restart{};           // its component's components.<c>.restart
  unsigned attempt{0};               // 0: the first start; n: the n-th restart (RestartOf)
  std::size_t row_process{0};        // its index in its kind's KindRow::processes
  std::optional<std::uint16_t> robot;  // a fleet's plant or controller: the robot it serves
  bool participant{true};              // it creates a DDS participant on this host
  // Kind external: not started here (no executable, argv empty, no log or stats file); the
  // launcher waits for the process that publishes wmr/health as `health_name` and watches it.
  bool external{false};
  std::string health_name{};
  // External: the command line it would get from the launcher as kind `external_like` (without
  // --stats-file), as a hint for starting it on its host; --profiles is this host's file.
  std::vector<std::string> suggested_command{};
};

// One robot of a fleet plan: what its plant runs (its scenario's duration, with the session's).
struct PlannedRobot {
  RobotSpec spec;
  double duration_s{0};
  std::uint64_t last_seq{0};
  std::filesystem::path dir;  // DIR/robot-<id>: its processes' files, samples.csv, summary.json
};

struct Plan {
  Session session;  // as it runs: overrides applied
  std::filesystem::path out_dir;
  std::filesystem::path profiles_file;  // what every participant uses (--profiles)
  double duration_s{0};                 // robot time, effective
  std::uint64_t last_seq{0};            // the plant's last cycle: samples 0..last_seq expected
  double watchdog_s{0};                 // WatchdogSeconds()
  TruthSource truth{TruthSource::kSimulator};  // who publishes wmr/ground_truth
  std::vector<PlannedProcess> processes;       // in start order: recorder, controller, plant
  std::vector<std::string> notes;              // what the console says before the start
  std::size_t ender{0};                        // index of the process that ends the run
  // A fleet (session.robots): every robot's plant ends the run (the run ends when all have);
  // duration_s and last_seq above are the longest robot's.
  std::vector<PlannedRobot> robots;
  // fleet_mode instances: one plant and one controller ("plant", "controller") serve every
  // robot; each reads DIR/<component>.robots.yaml (RobotsFileText) and writes each robot's
  // counters to DIR/robot-<id>/<its stats file's name>.
  bool instances() const noexcept {
    return session.fleet() && session.fleet_mode == FleetMode::kInstances;
  }
};

// The plan of robot `robot_index` of a fleet alone: its processes (and the recorder), its
// session (RobotSession), duration, last seq and folder: what its own summary.json reports.
// `indices` gets each process's index in `plan.processes`.
Plan RobotPlan(const Plan& plan, std::size_t robot_index, std::vector<std::size_t>* indices);

// fleet_mode instances: the robots file of `component` ("plant", "controller"),
// DIR/<component>.robots.yaml, and its text: each robot's robot_id, absolute scenario and set
// (what its process would get in process-per-robot: the component's set:, the robot's set:, and
// for the plant duration_s=<its duration>). The launcher writes it before the start.
std::filesystem::path RobotsFilePath(const Plan& plan, const std::string& component);
std::string RobotsFileText(const Plan& plan, const std::string& component);
// fleet_mode instances: where robot `robot_index`'s counters of the process whose stats file is
// `process_stats_file` are: DIR/robot-<id>/<that file's name>.
std::filesystem::path RobotStatsFileOf(const Plan& plan, std::size_t robot_index,
                                       const std::filesystem::path& process_stats_file);

// An error in the plan (a kind without a command, no executable, a session that never ends):
// the launcher reports it and exits ExitCode::kBadInput before anything starts.
class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where an executable is, by file name ("wmr-plant"). Returns empty if it is nowhere, and puts
// every place it looked into `looked_in`.
using ExecutableLookup = std::function<std::filesystem::path(
    std::string_view name, std::vector<std::filesystem::path>* looked_in)>;

struct PlanInputs {
  std::filesystem::path out_dir;
  std::filesystem::path profiles_file;
  double duration_s{0};       // the scenario's (with the session's duration_s applied)
  std::uint64_t last_seq{0};  // scenario.Steps()
  ExecutableLookup find_executable;
  // A fleet: (duration_s, last_seq) of each robot's scenario, in session.robots' order.
  std::vector<std::pair<double, std::uint64_t>> robots{};
};

// The plan. Throws PlanError.
Plan MakePlan(const Session& session, const PlanInputs& inputs);

// Process `index` of the plan as its restart number `attempt` (>= 1) runs: the same command but
// its own log and stats file, DIR/<name>.restart<n>.log and .stats.json (the dead attempt's
// files are kept), and for the recorder its own recording, DIR/<session>.restart<n>.mcap.
PlannedProcess RestartOf(const Plan& plan, std::size_t index, unsigned attempt);

// The DDS participants a run creates on this host: the launcher's own, one per planned process
// that has one (external components run elsewhere: not counted), and kToolParticipants kept
// for the tools a user may start beside it (wmr-hil recorder, wmr-replay, a monitor).
inline constexpr std::size_t kToolParticipants = 2;
struct ParticipantCount {
  std::size_t total{0};
  std::string detail;  // "launcher 1, recorder 1, controller 1, plant 1, tools 2"
};
ParticipantCount CountHostParticipants(const Plan& plan);

// With unicast discovery to initial peers (the shipped loopback profile), a host holds at most
// `limit` participants per domain (the transport's maxInitialPeersRange: participant ids
// 0..limit-1 are the ports each participant announces itself to; two participants above it never
// discover each other, silently). Throws PlanError naming the limit, the count and the ways past
// it when the run would create more. `limit` empty (a Discovery Server client or multicast
// profile): no such limit, nothing checked. `profiles_file` is named in the message.
void CheckParticipantLimit(const Plan& plan, std::optional<std::uint32_t> limit,
                           const std::filesystem::path& profiles_file);

// FindExecutable with --bin-dir and the build-tree paths compiled into wmr-hil.
ExecutableLookup DefaultExecutableLookup(std::filesystem::path bin_dir,
                                         std::map<std::string, std::filesystem::path> compiled);

}  // namespace wmr::launcher
