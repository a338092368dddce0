#include "wmr/launcher/session.hpp"

#include "wmr/control/parameter_change.hpp"
#include "wmr/gate/command_gate.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

namespace wmr::launcher {
namespace fs = std::filesystem;
using config::ConfigError;
using config::MapReader;

std::string_view ToString(Pacing pacing) noexcept {
  return pacing == Pacing::kLockstep ? "lockstep" : "realtime";
}

std::string FormatDouble(double value) {
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return ec == std::errc{} ? std::string(buf.data(), end) : std::to_string(value);
}

namespace {

// --security DIR for a process with a participant: each joins as its own identity in DIR (its
// default --security-identity: plant, controller, recorder, bridge-<role>, board).
void AppendSecurity(const LaunchContext& c, std::vector<std::string>& a) {
  if (c.session.dds_security.empty()) return;
  a.insert(a.end(),
           {"--security", fs::absolute(c.session.dds_security).lexically_normal().string()});
}

// What every wmr-plant / wmr-controller shares (their command-line contract, issue 3).
// fleet_mode instances: --robots FILE (each robot's id, scenario and set, written by the launcher)
// instead of --scenario, --set and --robot-id, and each robot's stats file beside its others.
std::vector<std::string> CommonArgs(const LaunchContext& c, const ComponentSpec& spec) {
  std::vector<std::string> a;
  if (!c.robots_file.empty()) {
    a = {"--robots", c.robots_file.string(),
         "--pacing", std::string{ToString(c.session.pacing)},
         "--domain", std::to_string(c.session.domain_id)};
  } else {
    // Absolute: the command lines in the logs and summary.json stay valid from any folder.
    a = {"--scenario", fs::absolute(c.session.scenario).lexically_normal().string()};
    for (const auto& s : spec.set) {
      a.push_back("--set");
      a.push_back(s);
    }
    a.insert(a.end(),
             {"--pacing", std::string{ToString(c.session.pacing)}, "--robot-id",
              std::to_string(c.session.robot_id), "--domain", std::to_string(c.session.domain_id)});
  }
  if (!c.profiles_file.empty()) a.insert(a.end(), {"--profiles", c.profiles_file.string()});
  AppendSecurity(c, a);
  if (!c.stats_file.empty()) a.insert(a.end(), {"--stats-file", c.stats_file.string()});
  if (!c.robots_file.empty() && !c.stats_file.empty()) {
    a.insert(a.end(),
             {"--robot-stats-file",
              (c.stats_file.parent_path() / "robot-{id}" / c.stats_file.filename()).string()});
  }
  return a;
}

// --command-gate KEY=VALUE for each setting of the session's command_gate map.
void AppendGateArgs(const LaunchContext& c, std::vector<std::string>& a) {
  for (const std::string& setting : c.session.command_gate) {
    a.insert(a.end(), {"--command-gate", setting});
  }
}

std::vector<std::string> SimPlantArgs(const LaunchContext& c, const ComponentSpec& spec) {
  std::vector<std::string> a = CommonArgs(c, spec);
  // --min-truth-readers 1: the plant starts only once the launcher's wmr/ground_truth reader has
  // matched, so no sample is written before anyone keeps it (the topic is VOLATILE).
  // --min-sensor-readers: the controller's and the recorder's wmr/sensor readers too, so that
  // no reader depends on TRANSIENT_LOCAL history for the first samples (in a fleet every
  // robot's controller reads every robot's samples and keeps its own).
  // Instances: each robot's duration is in its robots-file entry (duration_s=...).
  if (c.robots_file.empty()) a.insert(a.end(), {"--duration", FormatDouble(c.duration_s)});
  a.insert(a.end(), {"--startup-timeout", FormatDouble(c.session.startup_timeout_s),
                     "--min-truth-readers", std::to_string(1 + c.extra_readers),
                     "--min-sensor-readers", std::to_string(c.controllers + c.extra_readers)});
  if (c.session.pacing == Pacing::kRealtime) {
    a.insert(a.end(), {"--command-timeout-cycles", std::to_string(c.session.command_timeout_cycles),
                       "--stall-hold-cycles", std::to_string(c.session.stall_hold_cycles)});
  }
  AppendGateArgs(c, a);
  a.insert(a.end(), spec.args.begin(), spec.args.end());
  return a;
}

std::vector<std::string> SimControllerArgs(const LaunchContext& c, const ComponentSpec& spec) {
  std::vector<std::string> a = CommonArgs(c, spec);
  for (const std::string& change : c.session.scheduled_changes) {
    a.insert(a.end(), {"--change", change});
  }
  // --min-state-readers 1: the controller answers only once the launcher's
  // wmr/controller_state reader has matched (s1, s2 of the first samples would be lost).
  a.insert(a.end(), {"--startup-timeout", FormatDouble(c.session.startup_timeout_s),
                     "--min-state-readers", std::to_string(1 + c.extra_readers)});
  a.insert(a.end(), spec.args.begin(), spec.args.end());
  return a;
}

// wmr-record writes DIR/<session name>.mcap (DIR = the folder of the stats file); a restarted
// recorder DIR/<session name>.restart<n>.mcap, so the killed one's file is kept as it was.
std::vector<std::string> RecorderArgs(const LaunchContext& c, const ComponentSpec& spec) {
  const std::string file =
      c.session.name + (c.attempt == 0 ? "" : ".restart" + std::to_string(c.attempt)) + ".mcap";
  std::vector<std::string> a{"--out",    (c.stats_file.parent_path() / file).string(),
                             "--domain", std::to_string(c.session.domain_id),
                             "--pacing", std::string{ToString(c.session.pacing)}};
  if (!c.profiles_file.empty()) a.insert(a.end(), {"--profiles", c.profiles_file.string()});
  AppendSecurity(c, a);
  if (!c.stats_file.empty()) a.insert(a.end(), {"--stats-file", c.stats_file.string()});
  a.insert(a.end(), spec.args.begin(), spec.args.end());
  return a;
}

// The serial bridge's command line, both roles: the node contract of every DDS process plus the
// port. The bridge waits startup_timeout_s for its DDS peers (the controller or the plant).
std::vector<std::string> BridgeArgs(const LaunchContext& c, const ComponentSpec& spec,
                                    std::string_view role, bool ends_session) {
  std::vector<std::string> a{"--port", c.port.string(), "--role", std::string{role}};
  const std::vector<std::string> common = CommonArgs(c, spec);
  a.insert(a.end(), common.begin(), common.end());
  a.insert(a.end(), {"--startup-timeout", FormatDouble(c.session.startup_timeout_s)});
  // With a real robot nothing else holds robot time: the bridge stops after the session's
  // duration (counted from the handshake) and its exit ends the session.
  if (ends_session) a.insert(a.end(), {"--duration", FormatDouble(c.duration_s)});
  if (role == "robot") AppendGateArgs(c, a);
  a.insert(a.end(), spec.args.begin(), spec.args.end());
  return a;
}

std::vector<std::string> RobotBridgeArgs(const LaunchContext& c, const ComponentSpec& spec) {
  return BridgeArgs(c, spec, "robot", false);
}
std::vector<std::string> RobotSerialBridgeArgs(const LaunchContext& c, const ComponentSpec& spec) {
  return BridgeArgs(c, spec, "robot", true);
}
std::vector<std::string> ControllerBridgeArgs(const LaunchContext& c, const ComponentSpec& spec) {
  return BridgeArgs(c, spec, "controller", false);
}

// wmr-board-sim: the board (and, robot role, the robot behind it) on the pty link `port`.
std::vector<std::string> BoardArgs(const LaunchContext& c, const ComponentSpec& spec,
                                   std::string_view role) {
  std::vector<std::string> a{
      "--role",     std::string{role},
      "--pty-link", c.port.string(),
      "--scenario", fs::absolute(c.session.scenario).lexically_normal().string()};
  for (const auto& s : spec.set) {
    a.push_back("--set");
    a.push_back(s);
  }
  if (!c.stats_file.empty()) a.insert(a.end(), {"--stats-file", c.stats_file.string()});
  return a;
}

std::vector<std::string> RobotBoardArgs(const LaunchContext& c, const ComponentSpec& spec) {
  std::vector<std::string> a = BoardArgs(c, spec, "robot");
  // The emulated robot owns robot time (--duration, from the handshake) and, for scoring only,
  // publishes its true state on wmr/ground_truth; it creates its pty once the launcher's reader
  // (and the recorder's) has matched, so no sample is lost.
  a.insert(a.end(),
           {"--duration", FormatDouble(c.duration_s), "--publish-truth", "--robot-id",
            std::to_string(c.session.robot_id), "--domain", std::to_string(c.session.domain_id)});
  if (!c.profiles_file.empty()) a.insert(a.end(), {"--profiles", c.profiles_file.string()});
  AppendSecurity(c, a);
  a.insert(a.end(), {"--min-truth-readers", std::to_string(1 + c.extra_readers),
                     "--startup-timeout", FormatDouble(c.session.startup_timeout_s)});
  return a;
}
std::vector<std::string> ControllerBoardArgs(const LaunchContext& c, const ComponentSpec& spec) {
  return BoardArgs(c, spec, "controller");
}

constexpr std::array<ProcessRow, 1> kRecorderMcap{{{"", "wmr-record", &RecorderArgs}}};
constexpr std::array<ProcessRow, 1> kPlantSim{{{"", "wmr-plant", &SimPlantArgs, false, true}}};
constexpr std::array<ProcessRow, 1> kControllerSim{{{"", "wmr-controller", &SimControllerArgs}}};
// The emulator first (its pty link must exist before the bridge opens it), then the bridge.
constexpr std::array<ProcessRow, 2> kPlantSerialEmulated{{
    {"board", "wmr-board-sim", &RobotBoardArgs, true, true},
    {"bridge", "wmr-serial-bridge", &RobotBridgeArgs},
}};
constexpr std::array<ProcessRow, 1> kPlantSerial{
    {{"bridge", "wmr-serial-bridge", &RobotSerialBridgeArgs, false, true}}};
constexpr std::array<ProcessRow, 2> kControllerSerialEmulated{{
    {"board", "wmr-board-sim", &ControllerBoardArgs, true, false, false},
    {"bridge", "wmr-serial-bridge", &ControllerBridgeArgs},
}};
constexpr std::array<ProcessRow, 1> kControllerSerial{
    {{"bridge", "wmr-serial-bridge", &ControllerBridgeArgs}}};
// The board's PIC firmware in gpsim (firmware/): wmr-board-gpsim takes wmr-board-sim's arguments.
constexpr std::array<ProcessRow, 2> kControllerSerialGpsim{{
    {"board", "wmr-board-gpsim", &ControllerBoardArgs, true, false, false},
    {"bridge", "wmr-serial-bridge", &ControllerBridgeArgs},
}};

constexpr std::array<KindRow, 11> kKinds{{
    {"recorder", "mcap", kRecorderMcap},
    {"plant", "sim", kPlantSim, TruthSource::kSimulator},
    {"plant", "serial-emulated", kPlantSerialEmulated, TruthSource::kEmulator, true},
    {"plant", "serial", kPlantSerial, TruthSource::kNone, true},
    {"controller", "sim", kControllerSim},
    {"controller", "serial-emulated", kControllerSerialEmulated, TruthSource::kNotPlant, true},
    {"controller", "serial", kControllerSerial, TruthSource::kNotPlant, true},
    {"controller", "serial-gpsim", kControllerSerialGpsim, TruthSource::kNotPlant, true},
    {"controller", "none", {}},
    // Started on another host; the launcher waits for its wmr/health and supervises it.
    {"plant", "external", {}, TruthSource::kSimulator, false, true, "wmr-plant", "sim"},
    {"controller", "external", {}, TruthSource::kNotPlant, false, true, "wmr-controller", "sim"},
}};

std::vector<std::string> KindList(std::string_view component) {
  std::vector<std::string> out;
  for (const auto& row : kKinds) {
    if (row.component == component) out.emplace_back(row.kind);
  }
  return out;
}

// A list of strings (set:, args:); numbers and booleans are taken as their text.
std::vector<std::string> StringList(const YAML::Node& node, const std::string& where) {
  std::vector<std::string> out;
  if (!node) return out;
  if (!node.IsSequence()) throw ConfigError(where + ": must be a list of strings");
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (!node[i].IsScalar()) {
      throw ConfigError(where + "[" + std::to_string(i) + "]: must be a string");
    }
    out.push_back(node[i].Scalar());
  }
  return out;
}

// Takes `set:` and `args:` off a component's map (MapReader has no list-of-strings reader), so
// that the rest can be read strictly.
ComponentSpec TakeLists(YAML::Node& components, const std::string& name, const std::string& file) {
  ComponentSpec spec;
  if (!components.IsMap()) return spec;
  YAML::Node c = components[name];
  if (!c.IsMap()) return spec;
  const std::string where = file + ": components." + name + ".";
  spec.set = StringList(c["set"], where + "set");
  spec.args = StringList(c["args"], where + "args");
  for (const auto& s : spec.set) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ConfigError(where + "set: '" + s + "': expected key.path=value");
    }
  }
  c.remove("set");
  c.remove("args");
  return spec;
}

// components.<name>.restart: {policy, max_restarts, backoff_s, backoff_max_s}.
RestartPolicy ReadRestart(MapReader& component, const std::string& name, const KindRow* row) {
  RestartPolicy r;
  if (!component.Has("restart")) return r;
  MapReader m = component.Map("restart");
  r.when = m.Choice("policy", {"never", "on-failure"}, "") == "never"
               ? RestartPolicy::When::kNever
               : RestartPolicy::When::kOnFailure;
  if (r.when == RestartPolicy::When::kNever) {
    for (const char* key : {"max_restarts", "backoff_s", "backoff_max_s"}) {
      if (m.Has(key)) m.Fail(key, "is only for policy: on-failure");
    }
    m.Finish();
    return r;
  }
  if (row != nullptr && row->external) {
    component.Fail("restart",
                   "policy: on-failure: kind external is started on its own host, not by the "
                   "launcher, so the launcher cannot restart it: restart it there (a lost external "
                   "component ends the session as a dead local one does); use policy: never");
  }
  if (name == "plant") {
    component.Fail("restart",
                   "policy: on-failure: the plant cannot be restarted: it owns robot time (a new "
                   "wmr-plant would start its simulation again at t = 0, seq 0; a new robot-role "
                   "bridge its sample seq and t_s), so its death ends the session "
                   "(launcher/README.md, \"Faults and restarts\")");
  }
  if (row != nullptr && row->processes.empty()) {
    component.Fail("restart",
                   "policy: on-failure: kind " + std::string{row->kind} + " starts no process");
  }
  const std::uint64_t n = m.Unsigned("max_restarts", r.max_restarts);
  if (n < 1 || n > 100) m.Fail("max_restarts", "= " + std::to_string(n) + ": must be 1..100");
  r.max_restarts = static_cast<std::uint32_t>(n);
  r.backoff_s = m.NonNegative("backoff_s", r.backoff_s);
  if (r.backoff_s > 60) m.Fail("backoff_s", "= " + FormatDouble(r.backoff_s) + ": must be <= 60");
  r.backoff_max_s = m.NonNegative("backoff_max_s", std::max(r.backoff_max_s, r.backoff_s));
  if (r.backoff_max_s < r.backoff_s || r.backoff_max_s > 600) {
    m.Fail("backoff_max_s", "= " + FormatDouble(r.backoff_max_s) + ": must be backoff_s (" +
                                FormatDouble(r.backoff_s) + ") .. 600");
  }
  m.Finish();
  return r;
}

void ReadKind(MapReader& components, const std::string& name, ComponentSpec& spec) {
  if (!components.Has(name)) {
    components.Fail(name, "missing (required): a map with kind: one of " + KindsOf(name));
  }
  MapReader c = components.Map(name);
  std::vector<std::string> kinds = KindList(name);
  spec.kind = c.Choice("kind", kinds, "");
  const KindRow* row = FindKind(name, spec.kind);
  if (c.Has("port")) {
    const std::string port = c.String("port");
    if (row == nullptr || !row->serial) {
      c.Fail("port", "= '" + port + "': only the serial kinds take a port");
    }
    if (port.empty()) c.Fail("port", "= '': must name a device or a pty link");
    spec.port = port;
  } else if (spec.kind == "serial") {
    c.Fail("port", "missing (required for kind: serial): the serial device, e.g. /dev/ttyUSB0");
  }
  if (c.Has("health_name")) {
    const std::string health = c.String("health_name");
    if (row == nullptr || !row->external) {
      c.Fail("health_name", "= '" + health + "': only kind external takes a health_name");
    }
    if (health.empty() || health.size() > 64) {
      c.Fail("health_name", "= '" + health +
                                "': must be the 1..64-character process name it publishes on "
                                "wmr/health (Health.process), e.g. wmr-controller");
    }
    spec.health_name = health;
  }
  spec.restart = ReadRestart(c, name, row);
  c.Finish();
}

std::uint64_t Bounded(MapReader& map, const std::string& key, std::uint64_t fallback,
                      std::uint64_t max) {
  const std::uint64_t v = map.Unsigned(key, fallback);
  if (v > max) map.Fail(key, "= " + std::to_string(v) + ": must be <= " + std::to_string(max));
  return v;
}

// A positive number of seconds, at most `max_s`: the processes turn these into integer counts of
// milliseconds or nanoseconds, which a value like 1e300 would overflow.
double PositiveSeconds(MapReader& map, const std::string& key, double fallback, double max_s) {
  const double v = map.Positive(key, fallback);
  if (v > max_s) {
    map.Fail(key, "= " + FormatDouble(v) + ": must be <= " + FormatDouble(max_s) + " s");
  }
  return v;
}

// Takes `set:` off each entry of `robots:` (as TakeLists does for the components).
std::vector<std::vector<std::string>> TakeRobotSets(YAML::Node& root, const std::string& file) {
  std::vector<std::vector<std::string>> sets;
  if (!root.IsMap()) return sets;
  YAML::Node robots = root["robots"];
  if (!robots.IsSequence()) return sets;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    YAML::Node r = robots[i];
    if (!r.IsMap()) {
      sets.emplace_back();
      continue;
    }
    const std::string where = file + ": robots[" + std::to_string(i) + "].set";
    sets.push_back(StringList(r["set"], where));
    for (const auto& v : sets.back()) {
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw ConfigError(where + ": '" + v + "': expected key.path=value");
      }
    }
    r.remove("set");
  }
  return sets;
}

// robots: [{robot_id, scenario, set}, ...] and fleet_mode (launcher/README.md "Several robots").
void ReadRobots(MapReader& top, const std::vector<std::vector<std::string>>& sets, Session& s) {
  if (top.Has("robot_id")) {
    top.Fail("robot_id", "is for a one-robot session; with robots: each entry has its robot_id");
  }
  std::vector<MapReader> entries = top.MapList("robots");
  if (entries.empty()) top.Fail("robots", "= []: name at least one robot");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    MapReader& m = entries[i];
    RobotSpec r;
    if (!m.Has("robot_id")) m.Fail("robot_id", "missing (required): the robot's DDS key, 0..65535");
    r.robot_id = static_cast<std::uint16_t>(Bounded(m, "robot_id", 0, 65535));
    for (const RobotSpec& other : s.robots) {
      if (other.robot_id == r.robot_id) {
        m.Fail("robot_id",
               "= " + std::to_string(r.robot_id) + ": named twice (robot ids are keys)");
      }
    }
    r.scenario = s.scenario;
    if (m.Has("scenario")) {
      // Already relative to the file that names it (LoadSession's file keys).
      r.scenario = fs::path(m.String("scenario")).lexically_normal();
      std::error_code ec;
      if (!fs::is_regular_file(r.scenario, ec)) {
        m.Fail("scenario", "= '" + r.scenario.string() + "': no such file");
      }
    }
    if (i < sets.size()) r.set = sets[i];
    m.Finish();
    s.robots.push_back(std::move(r));
  }
  // The default: the mode bench/fleet_scale.py measured cheaper (bench/RESULTS.md, issue 14).
  s.fleet_mode =
      top.Choice("fleet_mode", {"process-per-robot", "instances"}, "instances") == "instances"
          ? FleetMode::kInstances
          : FleetMode::kProcessPerRobot;
}

}  // namespace

std::string_view ToString(FleetMode mode) noexcept {
  return mode == FleetMode::kInstances ? "instances" : "process-per-robot";
}

std::string RobotName(std::uint16_t robot_id) { return "robot-" + std::to_string(robot_id); }

Session RobotSession(const Session& fleet, const RobotSpec& r) {
  Session s = fleet;
  s.robots.clear();
  s.robot_id = r.robot_id;
  s.scenario = r.scenario;
  s.plant.set.insert(s.plant.set.end(), r.set.begin(), r.set.end());
  s.controller.set.insert(s.controller.set.end(), r.set.begin(), r.set.end());
  return s;
}

std::span<const KindRow> KindTable() noexcept { return kKinds; }

double RestartPolicy::BackoffBefore(std::uint32_t n) const noexcept {
  double wait = backoff_s;
  for (std::uint32_t i = 1; i < n && wait < backoff_max_s; ++i) wait *= 2;
  return std::min(wait, backoff_max_s);
}

std::string_view ToString(RestartPolicy::When when) noexcept {
  return when == RestartPolicy::When::kNever ? "never" : "on-failure";
}

std::string KindsOf(std::string_view component) {
  std::string l;
  for (const auto& k : KindList(component)) l += (l.empty() ? "" : ", ") + k;
  return l;
}

std::string_view ToString(TruthSource source) noexcept {
  switch (source) {
    case TruthSource::kNotPlant:
      return "not-a-plant";
    case TruthSource::kSimulator:
      return "simulator";
    case TruthSource::kEmulator:
      return "emulator";
    case TruthSource::kNone:
      return "none";
  }
  return "?";
}

const KindRow* FindKind(std::string_view component, std::string_view kind) noexcept {
  for (const auto& row : kKinds) {
    if (row.component == component && row.kind == kind) return &row;
  }
  return nullptr;
}

// command_gate: {window_samples: 8, on_invalid: safe, ...}: each key checked by the gate's own
// parser (the error names the session file and the key), kept as KEY=VALUE in file order.
std::vector<std::string> ReadCommandGate(MapReader m) {
  static const char* const kKeys[] = {
      "window_samples",    "writer_switch_cycles",      "on_invalid",
      "max_abs_torque_nm", "max_abs_wheel_speed_rad_s", "max_abs_ldot_m_s"};
  std::vector<std::string> settings;
  gate::GateConfig check;
  for (const char* key : kKeys) {
    if (!m.Has(key)) continue;
    const std::string setting = std::string(key) + "=" + m.String(key);
    try {
      gate::ApplySetting(check, setting);
    } catch (const std::invalid_argument& e) {
      m.Fail(key, std::string("= ") + m.String(key) + ": " + e.what());
    }
    settings.push_back(setting);
  }
  m.Finish();
  return settings;
}

Session ReadSession(const YAML::Node& root_in, const fs::path& file) {
  // Relative file names are taken as they are: LoadSession has made them relative to the file
  // that names them.
  const std::string f = file.string();
  YAML::Node root = YAML::Clone(root_in);
  Session s;
  s.file = file;
  YAML::Node components = root["components"];
  ComponentSpec plant_lists = TakeLists(components, "plant", f);
  ComponentSpec controller_lists = TakeLists(components, "controller", f);
  ComponentSpec recorder_lists = TakeLists(components, "recorder", f);
  std::vector<std::vector<std::string>> robot_sets = TakeRobotSets(root, f);
  // scheduled_changes: ["SEQ:name=value,...", ...] (issue 15), the form of wmr-controller's
  // --change; the syntax is checked here, the values against the scenario in RunSession.
  if (root.IsMap() && root["scheduled_changes"]) {
    s.scheduled_changes = StringList(root["scheduled_changes"], f + ": scheduled_changes");
    for (const std::string& c : s.scheduled_changes) {
      try {
        control::ParseScheduledChange(c);
      } catch (const ConfigError& e) {
        throw ConfigError(f + ": scheduled_changes: " + e.what());
      }
    }
    root.remove("scheduled_changes");
  }

  MapReader top(root, f);
  s.name = top.String("name");
  s.description = top.String("description", "");
  s.scenario = fs::path(top.String("scenario")).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(s.scenario, ec)) {
    top.Fail("scenario", "= '" + s.scenario.string() + "': no such file");
  }
  s.pacing = top.Choice("pacing", {"lockstep", "realtime"}, "") == "lockstep" ? Pacing::kLockstep
                                                                              : Pacing::kRealtime;
  s.robot_id = static_cast<std::uint16_t>(Bounded(top, "robot_id", 1, 65535));
  s.domain_id = static_cast<std::uint32_t>(Bounded(top, "domain_id", 0, 232));
  const std::string profiles = top.String("dds_profiles", "");
  if (!profiles.empty()) {
    s.dds_profiles = fs::path(profiles).lexically_normal();
    if (!fs::is_regular_file(s.dds_profiles, ec)) {
      top.Fail("dds_profiles", "= '" + s.dds_profiles.string() + "': no such file");
    }
  }
  if (const std::string pki = top.String("dds_security", ""); !pki.empty()) {
    s.dds_security = fs::path(pki).lexically_normal();
    CheckPkiFolder(s.dds_security, f + ": dds_security");
  }
  if (top.Has("duration_s")) {
    s.duration_s = PositiveSeconds(top, "duration_s", 0.0, kMaxSessionSeconds);
  }
  s.startup_timeout_s =
      PositiveSeconds(top, "startup_timeout_s", s.startup_timeout_s, kMaxStartupTimeoutSeconds);
  if (top.Has("watchdog_s")) {
    s.watchdog_s = PositiveSeconds(top, "watchdog_s", 0.0, kMaxSessionSeconds);
  }
  if (top.Has("realtime")) {
    MapReader rt = top.Map("realtime");
    s.command_timeout_cycles =
        static_cast<std::uint32_t>(Bounded(rt, "command_timeout_cycles", 5, 1'000'000));
    if (s.command_timeout_cycles == 0) rt.Fail("command_timeout_cycles", "= 0: must be >= 1");
    s.stall_hold_cycles = static_cast<std::uint32_t>(Bounded(rt, "stall_hold_cycles", 25, 100'000));
    rt.Finish();
  }
  if (top.Has("command_gate")) s.command_gate = ReadCommandGate(top.Map("command_gate"));
  if (top.Has("robots")) ReadRobots(top, robot_sets, s);

  MapReader comps = top.Map("components");
  s.plant = plant_lists;
  s.controller = controller_lists;
  ReadKind(comps, "plant", s.plant);
  ReadKind(comps, "controller", s.controller);
  if (comps.Has("recorder")) {
    MapReader rec = comps.Map("recorder");
    s.recorder_enabled = rec.Bool("enabled", false);
    s.recorder.args = recorder_lists.args;
    if (!recorder_lists.set.empty()) rec.Fail("set", "the recorder takes no scenario overrides");
    s.recorder.restart = ReadRestart(rec, "recorder", FindKind("recorder", s.recorder.kind));
    rec.Finish();
  }
  for (const auto& [name, spec] : {std::pair<std::string, const ComponentSpec*>{"plant", &s.plant},
                                   {"controller", &s.controller}}) {
    const KindRow* row = FindKind(name, spec->kind);
    if (row != nullptr && row->serial && s.pacing == Pacing::kLockstep) {
      comps.Fail(
          name + ".kind",
          "= '" + spec->kind + "': needs pacing: realtime (the board has its own 10 ms clock)");
    }
  }
  if (s.fleet()) {
    for (const auto& [name, spec] :
         {std::pair<std::string, const ComponentSpec*>{"plant", &s.plant},
          {"controller", &s.controller}}) {
      if (spec->kind != "sim") {
        comps.Fail(name + ".kind", "= '" + spec->kind +
                                       "': a session with robots: runs kind sim only (one "
                                       "wmr-plant and one wmr-controller per robot)");
      }
    }
  } else if (top.Has("fleet_mode")) {
    top.Fail("fleet_mode", "is for a session with robots:");
  }
  if (!s.scheduled_changes.empty() && s.controller.kind != "sim") {
    top.Fail("scheduled_changes", "need components.controller.kind: sim (wmr-controller); '" +
                                      s.controller.kind + "' takes no parameter changes");
  }
  comps.Finish();
  top.Finish();
  return s;
}

Session LoadSession(const fs::path& file) {
  // scenario and dds_profiles are relative to the file that names them (a base file's to it).
  const YAML::Node root = config::LoadYamlWithBase(
      file.string(), {"scenario", "dds_profiles", "dds_security", "robots[].scenario"});
  return ReadSession(root, file);
}

Session LoadSessionFromString(std::string_view yaml, const fs::path& file) {
  return ReadSession(config::ParseYamlWithBase(yaml, file.string(),
                                               {"scenario", "dds_profiles", "robots[].scenario"}),
                     file);
}

namespace {
YAML::Node RestartYaml(const RestartPolicy& r) {
  YAML::Node m;
  m["policy"] = std::string{ToString(r.when)};
  if (r.when == RestartPolicy::When::kOnFailure) {
    m["max_restarts"] = r.max_restarts;
    m["backoff_s"] = r.backoff_s;
    m["backoff_max_s"] = r.backoff_max_s;
  }
  return m;
}
}  // namespace

YAML::Node ToYaml(const Session& s, double effective_duration_s) {
  YAML::Node n;
  n["name"] = s.name;
  if (!s.description.empty()) n["description"] = s.description;
  n["scenario"] = fs::absolute(s.scenario).lexically_normal().string();
  n["pacing"] = std::string{ToString(s.pacing)};
  n["robot_id"] = s.robot_id;
  n["domain_id"] = s.domain_id;
  if (!s.dds_profiles.empty()) {
    n["dds_profiles"] = fs::absolute(s.dds_profiles).lexically_normal().string();
  }
  if (!s.dds_security.empty()) {
    n["dds_security"] = fs::absolute(s.dds_security).lexically_normal().string();
  }
  n["duration_s"] = effective_duration_s;
  n["startup_timeout_s"] = s.startup_timeout_s;
  if (s.watchdog_s) n["watchdog_s"] = *s.watchdog_s;
  n["realtime"]["command_timeout_cycles"] = s.command_timeout_cycles;
  n["realtime"]["stall_hold_cycles"] = s.stall_hold_cycles;
  for (const std::string& setting : s.command_gate) {
    const std::size_t eq = setting.find('=');
    n["command_gate"][setting.substr(0, eq)] = setting.substr(eq + 1);
  }
  const auto component = [](const ComponentSpec& c) {
    YAML::Node m;
    m["kind"] = c.kind;
    m["set"] = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& v : c.set) m["set"].push_back(v);
    m["args"] = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& v : c.args) m["args"].push_back(v);
    if (!c.port.empty()) m["port"] = c.port.string();
    if (!c.health_name.empty()) m["health_name"] = c.health_name;
    m["restart"] = RestartYaml(c.restart);
    return m;
  };
  for (const std::string& c : s.scheduled_changes) n["scheduled_changes"].push_back(c);
  n["components"]["plant"] = component(s.plant);
  n["components"]["controller"] = component(s.controller);
  n["components"]["recorder"]["enabled"] = s.recorder_enabled;
  n["components"]["recorder"]["args"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& v : s.recorder.args) n["components"]["recorder"]["args"].push_back(v);
  n["components"]["recorder"]["restart"] = RestartYaml(s.recorder.restart);
  if (s.fleet()) {
    n.remove("robot_id");
    n["fleet_mode"] = std::string{ToString(s.fleet_mode)};
    for (const RobotSpec& r : s.robots) {
      YAML::Node m;
      m["robot_id"] = r.robot_id;
      m["scenario"] = fs::absolute(r.scenario).lexically_normal().string();
      m["set"] = YAML::Node(YAML::NodeType::Sequence);
      for (const auto& v : r.set) m["set"].push_back(v);
      n["robots"].push_back(m);
    }
  }
  return n;
}

void CheckPkiFolder(const fs::path& dir, const std::string& key) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw ConfigError(key + " = '" + dir.string() +
                      "': no such folder (make the PKI with scripts/make-pki.sh DIR)");
  }
  for (const char* shared : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) {
    if (!fs::is_regular_file(dir / shared, ec)) {
      throw ConfigError(key + " = '" + dir.string() + "': no " + shared +
                        " in it (not a PKI made by scripts/make-pki.sh?)");
    }
  }
}

double WatchdogSeconds(const Session& s, double effective_duration_s) {
  if (s.watchdog_s) return *s.watchdog_s;
  return s.startup_timeout_s + effective_duration_s * (s.pacing == Pacing::kLockstep ? 2.0 : 1.5) +
         30.0;
}

fs::path FindExecutable(std::string_view name, const fs::path& bin_dir, const fs::path& compiled,
                        std::vector<fs::path>* looked_in) {
  std::vector<fs::path> candidates;
  if (!bin_dir.empty()) {
    candidates.push_back(bin_dir / name);
  } else {
    if (!compiled.empty()) candidates.push_back(compiled);
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const fs::path dir = self.parent_path();
      candidates.push_back(dir / name);
      // The build tree: build/launcher/wmr-hil next to build/plant_server/wmr-plant.
      for (const char* sibling : {"plant_server", "controller", "serial_bridge", "recorder"}) {
        candidates.push_back(dir.parent_path() / sibling / name);
      }
    }
  }
  for (const auto& c : candidates) {
    if (looked_in != nullptr) looked_in->push_back(c);
    std::error_code ec;
    if (fs::is_regular_file(c, ec) && ::access(c.c_str(), X_OK) == 0) return c;
  }
  return {};
}

}  // namespace wmr::launcher
