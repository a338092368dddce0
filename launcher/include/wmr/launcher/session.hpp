#pragma once

// A session file: which scenario, which pacing, and which program plays each component (plant,
// controller, later the recorder and the serial bridge). Keys: launcher/README.md. Set-up code:
// everything here may throw config::ConfigError.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/config/yaml_reader.hpp"

namespace wmr::launcher {

enum class Pacing { kLockstep, kRealtime };
std::string_view ToString(Pacing pacing) noexcept;

// What the launcher does when a process of a component dies before the session ends:
// components.<c>.restart (launcher/README.md, "Faults and restarts").
struct RestartPolicy {
  enum class When { kNever, kOnFailure };
  When when{When::kNever};
  std::uint32_t max_restarts{3};  // restarts of each of the component's processes, per session
  double backoff_s{0.5};          // the wait before the first restart [s]
  double backoff_max_s{5.0};      // the longest wait [s]
  // The wait before restart n (1-based): backoff_s x 2^(n-1), at most backoff_max_s.
  double BackoffBefore(std::uint32_t n) const noexcept;
};
std::string_view ToString(RestartPolicy::When when) noexcept;  // "never", "on-failure"

// One started (or deliberately not started) component of a session.
struct ComponentSpec {
  std::string kind;               // a row of KindTable() for this component
  std::vector<std::string> set;   // forwarded as --set key=value
  std::vector<std::string> args;  // extra raw arguments, appended last
  // Serial kinds: the serial device (`serial`, required) or the emulator's pty link
  // (`serial-emulated`; empty: DIR/<component>.pty). Other kinds: must be empty.
  std::filesystem::path port{};
  RestartPolicy restart{};
  // Kind external: the process name it publishes on wmr/health (Health.process); empty: the
  // kind's default (KindRow::health_name). Other kinds: must be empty.
  std::string health_name{};
};

// One robot of a fleet session (`robots:`, launcher/README.md "Several robots"): its DDS key, its
// scenario and its scenario overrides. Its plant and its controller are its own processes.
struct RobotSpec {
  std::uint16_t robot_id{1};
  std::filesystem::path scenario;  // the session's scenario unless the entry names one
  std::vector<std::string> set;    // --set of this robot's plant and controller (after theirs)
};

// How a fleet's robots are served: one wmr-plant and one wmr-controller per robot
// (process-per-robot), or one wmr-plant and one wmr-controller serving every robot as instances
// of the same topics, one participant each (instances; launcher/README.md "Several robots").
enum class FleetMode { kProcessPerRobot, kInstances };
std::string_view ToString(FleetMode mode) noexcept;  // "process-per-robot", "instances"

// Bounds of the session's times, in the file and on the command line (--duration, --watchdog):
// every process turns them into integer counts of ms or ns, which a value like 1e300 overflows.
inline constexpr double kMaxSessionSeconds = 1e6;  // duration_s, watchdog_s: the scenario.hpp bound
inline constexpr double kMaxStartupTimeoutSeconds = 3600;  // startup_timeout_s

struct Session {
  std::filesystem::path file;  // the session file as given
  std::string name;
  std::string description;
  std::filesystem::path scenario;  // resolved against the session file's folder
  Pacing pacing{Pacing::kLockstep};
  std::uint16_t robot_id{1};
  std::uint32_t domain_id{0};
  std::filesystem::path dds_profiles;  // empty: the shipped loopback profile
  // DDS Security: the PKI folder (scripts/make-pki.sh); every process joins with its own
  // identity in it (--security). Empty: off.
  std::filesystem::path dds_security;
  std::optional<double> duration_s;  // empty: the scenario's
  double startup_timeout_s{10.0};
  std::uint32_t command_timeout_cycles{5};  // realtime only
  std::uint32_t stall_hold_cycles{25};      // realtime only: wmr-plant --stall-hold-cycles
  // command_gate: the robot side's acceptance of wmr/command (services/gate/README.md), as
  // KEY=VALUE settings for --command-gate of wmr-plant and wmr-serial-bridge (robot role).
  std::vector<std::string> command_gate;
  std::optional<double> watchdog_s;  // empty: WatchdogSeconds()'s formula
  // scheduled_changes: live parameter changes at a seq, "SEQ:name=value[,...]" (issue 15),
  // passed to wmr-controller as --change.
  std::vector<std::string> scheduled_changes;
  ComponentSpec plant{"sim", {}, {}};
  ComponentSpec controller{"sim", {}, {}};
  // components.recorder: {enabled: true} starts wmr-record, writing DIR/<name>.mcap.
  bool recorder_enabled{false};
  ComponentSpec recorder{"mcap", {}, {}};
  // robots: several robots in one session (empty: one robot, robot_id and scenario above).
  std::vector<RobotSpec> robots;
  FleetMode fleet_mode{FleetMode::kInstances};  // the default: the cheaper (bench/RESULTS.md)
  bool fleet() const noexcept { return !robots.empty(); }
};

// The session robot `r` of a fleet runs as: its robot_id and scenario, and its set: appended to
// the plant's and the controller's.
Session RobotSession(const Session& fleet, const RobotSpec& r);
// "robot-<id>": the robot's folder in the output folder and the prefix of its processes' names.
std::string RobotName(std::uint16_t robot_id);

// Reads a session file (strict: unknown keys, a bad pacing, a scenario file that does not exist
// are errors naming the file, the key and the value). A session may start with `base: FILE`.
Session LoadSession(const std::filesystem::path& file);
// The same for a session's text held in memory, read as if it were `file` (which need not
// exist): its relative paths resolve against that file's folder.
Session LoadSessionFromString(std::string_view yaml, const std::filesystem::path& file);
// The same from a tree loaded by config::LoadYamlWithBase(file, {"scenario", "dds_profiles",
// "dds_security", "robots[].scenario"}).
Session ReadSession(const YAML::Node& root, const std::filesystem::path& file);

// The session as it will run (absolute paths, every default spelt out), loadable again by
// LoadSession: what the launcher writes to DIR/session.yaml.
YAML::Node ToYaml(const Session& session, double effective_duration_s);

// The wall-clock bound on a whole session: watchdog_s if set, else
// startup_timeout + duration * (lockstep ? 2 : 1.5) + 30 s.
double WatchdogSeconds(const Session& session, double effective_duration_s);

// What the launcher passes to every component, whatever its kind.
struct LaunchContext {
  const Session& session;
  std::filesystem::path profiles_file;  // the file the launcher's own participant uses
  double duration_s{0};                 // effective (session or scenario)
  std::filesystem::path stats_file;     // where this component writes its statistics
  int extra_readers{0};  // readers besides the launcher's that must match first (the recorder)
  std::filesystem::path port{};  // serial kinds: the device or the emulator's pty link (resolved)
  unsigned attempt{0};  // 0: the first start; n: the n-th restart (the recorder's file name)
  int controllers{1};   // wmr/sensor readers of the controllers: one per robot of a fleet
  // fleet_mode instances, the plant and the controller: the robots file it serves (--robots);
  // its per-robot stats files are DIR/robot-{id}/<stats file's name> (--robot-stats-file).
  std::filesystem::path robots_file{};
};

using ArgsBuilder = std::vector<std::string> (*)(const LaunchContext& context,
                                                 const ComponentSpec& spec);

// One process a kind starts. Processes start in the row's order.
struct ProcessRow {
  // The process's name is the component's ("plant") when empty, else "<component>.<suffix>"
  // ("plant.board"): its log is DIR/<name>.log, its stats file DIR/<name>.stats.json.
  std::string_view suffix;
  std::string_view executable;  // file name, looked up by FindExecutable
  ArgsBuilder make_args;        // the arguments after argv[0] (set: and args: included)
  // The process creates LaunchContext::port (wmr-board-sim --pty-link): the launcher waits for
  // that path to appear (up to startup_timeout_s) before it starts the next process.
  bool makes_port{false};
  // Its clean exit ends the session (the process that owns robot time). One per session.
  bool ends_session{false};
  // It creates a DDS participant on this host (counted against the profile's participant limit,
  // CheckParticipantLimit in plan.hpp); the controller-role board emulators have none.
  bool participant{true};
};

// Who publishes wmr/ground_truth when this kind plays the plant.
enum class TruthSource {
  kNotPlant,   // the kind is not a plant
  kSimulator,  // wmr-plant: the simulated robot
  kEmulator,   // wmr-board-sim --publish-truth: the emulated robot's true state, scoring only
  kNone,       // a real robot: nothing measures its true state; samples.csv is not written
};
std::string_view ToString(TruthSource source) noexcept;

// The kind -> command table. Adding a kind is one row (and its process list).
struct KindRow {
  std::string_view component;             // "plant", "controller", "recorder"
  std::string_view kind;                  // "sim", "none", "serial", "serial-emulated", ...
  std::span<const ProcessRow> processes;  // empty: not started
  TruthSource truth{TruthSource::kNotPlant};
  bool serial{false};  // takes `port:`, realtime pacing only (a board has its own clock)
  // Started elsewhere (another host): the launcher starts nothing, waits for the process that
  // publishes wmr/health as `health_name` (ComponentSpec::health_name overrides it) and
  // supervises it through that health and its liveliness (launcher/README.md, "external").
  bool external{false};
  std::string_view health_name{};
  // The local kind whose command line the external process should be started with (shown in
  // the console and summary.json as a hint; its --stats-file is left out).
  std::string_view external_like{};
};
std::span<const KindRow> KindTable() noexcept;
// The row of (component, kind); nullptr if there is none.
const KindRow* FindKind(std::string_view component, std::string_view kind) noexcept;

// Which kinds exist for `component`, comma-separated (for messages).
std::string KindsOf(std::string_view component);

// The executable `name`: in bin_dir if given (and nowhere else); otherwise the build-tree path
// compiled in (`compiled`, may be empty), then next to the running executable
// (/proc/self/exe), then in the build tree's sibling folders (../plant_server, ../controller).
// Returns the first that exists and is executable; empty if none. `looked_in` gets every place.
std::filesystem::path FindExecutable(std::string_view name, const std::filesystem::path& bin_dir,
                                     const std::filesystem::path& compiled,
                                     std::vector<std::filesystem::path>* looked_in = nullptr);

// Shortest text that reads back to the same double ("140", "0.5").
std::string FormatDouble(double value);

// The files of a PKI folder every identity shares (make-pki.sh's layout); a missing one is an
// error naming it. Throws config::ConfigError with `key` in the message.
void CheckPkiFolder(const std::filesystem::path& dir, const std::string& key);

}  // namespace wmr::launcher
