// The plan of the shipped sessions (sessions/*.yaml): every child's command line, spelt out here
// from the session files and the command lines in launcher/README.md ("What each process gets"),
// not from the code under test. No process is started.

#include "wmr/launcher/plan.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "wmr/config/yaml_reader.hpp"

namespace wmr::launcher {
namespace {

namespace fs = std::filesystem;
using Argv = std::vector<std::string>;

const fs::path kSource = WMR_SOURCE_DIR;
const std::string kOut = "/tmp/wmr-plan-out";
const std::string kProfiles = "/etc/wmr/loopback.xml";

std::string Scenario(const std::string& file) {
  return (kSource / "scenarios" / file).lexically_normal().string();
}

// Every executable in /opt/wmr/bin; `missing` is nowhere.
ExecutableLookup Lookup(std::string missing = "") {
  return [missing](std::string_view name, std::vector<fs::path>* looked) {
    if (looked != nullptr) looked->push_back("/opt/wmr/bin/" + std::string{name});
    return name == missing ? fs::path{} : fs::path("/opt/wmr/bin") / name;
  };
}

Plan PlanOf(const Session& session, double duration_s, std::uint64_t last_seq,
            ExecutableLookup lookup = Lookup()) {
  return MakePlan(session, {kOut, kProfiles, duration_s, last_seq, std::move(lookup)});
}

Session Load(const std::string& name) { return LoadSession(kSource / "sessions" / name); }

std::vector<std::string> Names(const Plan& plan) {
  std::vector<std::string> names;
  for (const auto& p : plan.processes) names.push_back(p.name);
  return names;
}

TEST(PlanTest, CommandGateGoesToThePlantOnly) {
  Session s = Load("paper-controllable-sat-realtime.yaml");
  s.command_gate = {"on_invalid=safe", "window_samples=4"};
  const Plan plan = PlanOf(s, 10, 1000);
  const Argv gate{"--command-gate", "on_invalid=safe", "--command-gate", "window_samples=4"};
  for (const auto& p : plan.processes) {
    const bool has =
        std::search(p.argv.begin(), p.argv.end(), gate.begin(), gate.end()) != p.argv.end();
    EXPECT_EQ(has, p.name == "plant") << p.name;
  }
}

TEST(PlanTest, LockstepSil) {
  // paper-controllable-sat-lockstep.yaml: plant and controller sim, recorder enabled, lockstep,
  // domain 0, robot 1, startup 10 s; the scenario's 140 s (README: 14001 rows).
  const Plan plan = PlanOf(Load("paper-controllable-sat-lockstep.yaml"), 140, 14000);
  ASSERT_EQ(Names(plan), (std::vector<std::string>{"recorder", "controller", "plant"}));
  const std::string scenario = Scenario("paper-controllable-sat.yaml");
  EXPECT_EQ(
      plan.processes[0].argv,
      (Argv{"/opt/wmr/bin/wmr-record", "--out", kOut + "/paper-controllable-sat-lockstep.mcap",
            "--domain", "0", "--pacing", "lockstep", "--profiles", kProfiles, "--stats-file",
            kOut + "/recorder.stats.json"}));
  // The recorder's readers count: --min-state-readers 2, --min-truth-readers 2, ...
  EXPECT_EQ(plan.processes[1].argv,
            (Argv{"/opt/wmr/bin/wmr-controller", "--scenario", scenario, "--pacing", "lockstep",
                  "--robot-id", "1", "--domain", "0", "--profiles", kProfiles, "--stats-file",
                  kOut + "/controller.stats.json", "--startup-timeout", "10", "--min-state-readers",
                  "2"}));
  EXPECT_EQ(plan.processes[2].argv, (Argv{"/opt/wmr/bin/wmr-plant",
                                          "--scenario",
                                          scenario,
                                          "--pacing",
                                          "lockstep",
                                          "--robot-id",
                                          "1",
                                          "--domain",
                                          "0",
                                          "--profiles",
                                          kProfiles,
                                          "--stats-file",
                                          kOut + "/plant.stats.json",
                                          "--duration",
                                          "140",
                                          "--startup-timeout",
                                          "10",
                                          "--min-truth-readers",
                                          "2",
                                          "--min-sensor-readers",
                                          "2"}));
  EXPECT_EQ(plan.ender, 2u);
  EXPECT_TRUE(plan.processes[2].ends_session);
  EXPECT_FALSE(plan.processes[1].ends_session);
  EXPECT_EQ(plan.processes[2].log, fs::path(kOut) / "plant.log");
  EXPECT_EQ(plan.processes[1].log, fs::path(kOut) / "controller.log");
  EXPECT_EQ(plan.truth, TruthSource::kSimulator);
  EXPECT_EQ(plan.last_seq, 14000u);
  // README: startup_timeout_s + duration_s x 2 (lockstep) + 30.
  EXPECT_DOUBLE_EQ(plan.watchdog_s, 10 + 140 * 2 + 30);
  EXPECT_TRUE(plan.notes.empty());
}

TEST(PlanTest, OverriddenTimesAreFiniteAndBounded) {
  const Session session = Load("paper-fixed-sat-realtime.yaml");
  const auto error_of = [&](std::optional<double> duration, std::optional<double> watchdog) {
    SessionOverrides o;
    o.duration_s = duration;
    o.watchdog_s = watchdog;
    try {
      ApplyOverrides(session, o);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of(1e6, 1e6), "(no error)");
  EXPECT_EQ(error_of(-1, {}), "--duration: = -1: must be > 0 and <= 1e+06 s");
  EXPECT_EQ(error_of(std::nan(""), {}), "--duration: = nan: must be > 0 and <= 1e+06 s");
  EXPECT_EQ(error_of({}, 1e300), "--watchdog: = 1e+300: must be > 0 and <= 1e+06 s");
  EXPECT_EQ(error_of({}, HUGE_VAL), "--watchdog: = inf: must be > 0 and <= 1e+06 s");
}

TEST(PlanTest, RealtimeWithCommandLineOverrides) {
  // paper-fixed-sat-realtime.yaml with --domain 7 --duration 10 --set-plant k=v.
  SessionOverrides o;
  o.domain_id = 7;
  o.duration_s = 10;
  o.set_plant = {"disturbance.enabled=false"};
  o.set_controller = {"controller.gains.k1=0.6"};
  const Session session = ApplyOverrides(Load("paper-fixed-sat-realtime.yaml"), o);
  EXPECT_EQ(ScenarioOverrides(session),
            (std::vector<std::string>{"disturbance.enabled=false", "duration_s=10"}));
  const Plan plan = PlanOf(session, 10, 1000);
  ASSERT_EQ(Names(plan), (std::vector<std::string>{"recorder", "controller", "plant"}));
  const std::string scenario = Scenario("paper-fixed-sat.yaml");
  EXPECT_EQ(plan.processes[1].argv,
            (Argv{"/opt/wmr/bin/wmr-controller", "--scenario", scenario, "--set",
                  "controller.gains.k1=0.6", "--pacing", "realtime", "--robot-id", "1", "--domain",
                  "7", "--profiles", kProfiles, "--stats-file", kOut + "/controller.stats.json",
                  "--startup-timeout", "10", "--min-state-readers", "2"}));
  // Realtime: --command-timeout-cycles from realtime.command_timeout_cycles (5), and
  // --stall-hold-cycles from realtime.stall_hold_cycles (default 25).
  EXPECT_EQ(plan.processes[2].argv, (Argv{"/opt/wmr/bin/wmr-plant",
                                          "--scenario",
                                          scenario,
                                          "--set",
                                          "disturbance.enabled=false",
                                          "--pacing",
                                          "realtime",
                                          "--robot-id",
                                          "1",
                                          "--domain",
                                          "7",
                                          "--profiles",
                                          kProfiles,
                                          "--stats-file",
                                          kOut + "/plant.stats.json",
                                          "--duration",
                                          "10",
                                          "--startup-timeout",
                                          "10",
                                          "--min-truth-readers",
                                          "2",
                                          "--min-sensor-readers",
                                          "2",
                                          "--command-timeout-cycles",
                                          "5",
                                          "--stall-hold-cycles",
                                          "25"}));
  EXPECT_DOUBLE_EQ(plan.watchdog_s, 10 + 10 * 1.5 + 30);
}

TEST(PlanTest, HilRobotSerialEmulated) {
  // hil-robot-emulated.yaml: controller sim with controller.output=wheel_speed, plant
  // serial-emulated (the emulator, then the bridge on DIR/plant.pty), duration 20, no recorder.
  const Plan plan = PlanOf(Load("hil-robot-emulated.yaml"), 20, 2000);
  ASSERT_EQ(Names(plan), (std::vector<std::string>{"controller", "plant.board", "plant.bridge"}));
  const std::string scenario = Scenario("paper-controllable-sat-potentiometer.yaml");
  const std::string pty = kOut + "/plant.pty";
  EXPECT_EQ(
      plan.processes[0].argv,
      (Argv{"/opt/wmr/bin/wmr-controller", "--scenario", scenario, "--set",
            "controller.output=wheel_speed", "--pacing", "realtime", "--robot-id", "1", "--domain",
            "0", "--profiles", kProfiles, "--stats-file", kOut + "/controller.stats.json",
            "--startup-timeout", "10", "--min-state-readers", "1"}));
  EXPECT_EQ(plan.processes[1].argv, (Argv{"/opt/wmr/bin/wmr-board-sim",
                                          "--role",
                                          "robot",
                                          "--pty-link",
                                          pty,
                                          "--scenario",
                                          scenario,
                                          "--stats-file",
                                          kOut + "/plant.board.stats.json",
                                          "--duration",
                                          "20",
                                          "--publish-truth",
                                          "--robot-id",
                                          "1",
                                          "--domain",
                                          "0",
                                          "--profiles",
                                          kProfiles,
                                          "--min-truth-readers",
                                          "1",
                                          "--startup-timeout",
                                          "10"}));
  EXPECT_EQ(plan.processes[2].argv,
            (Argv{"/opt/wmr/bin/wmr-serial-bridge", "--port", pty, "--role", "robot", "--scenario",
                  scenario, "--pacing", "realtime", "--robot-id", "1", "--domain", "0",
                  "--profiles", kProfiles, "--stats-file", kOut + "/plant.bridge.stats.json",
                  "--startup-timeout", "10"}));
  // The emulator owns robot time and makes the port the bridge opens.
  EXPECT_EQ(plan.ender, 1u);
  EXPECT_TRUE(plan.processes[1].makes_port);
  EXPECT_FALSE(plan.processes[2].makes_port);
  EXPECT_FALSE(plan.processes[2].ends_session);
  EXPECT_EQ(plan.processes[1].port, fs::path(pty));
  EXPECT_EQ(plan.processes[2].port, fs::path(pty));
  EXPECT_EQ(plan.processes[1].log, fs::path(kOut) / "plant.board.log");
  EXPECT_EQ(plan.truth, TruthSource::kEmulator);
}

TEST(PlanTest, HilRobotSerialEndsWithTheBridge) {
  // hil-robot-serial.yaml: the real robot on its port; the bridge holds robot time (--duration).
  const Plan plan = PlanOf(Load("hil-robot-serial.yaml"), 20, 2000);
  ASSERT_EQ(Names(plan), (std::vector<std::string>{"controller", "plant.bridge"}));
  const auto& bridge = plan.processes[1].argv;
  ASSERT_GE(bridge.size(), 5u);
  EXPECT_EQ(bridge[1], "--port");
  EXPECT_EQ(bridge[2], "/dev/ttyUSB0");  // the session's port:
  EXPECT_EQ(Argv(bridge.end() - 2, bridge.end()), (Argv{"--duration", "20"}));
  EXPECT_EQ(plan.ender, 1u);
  EXPECT_EQ(plan.truth, TruthSource::kNone);
}

TEST(PlanTest, ControllerNone) {
  Session session = Load("paper-controllable-sat-lockstep.yaml");
  session.controller.kind = "none";
  session.recorder_enabled = false;
  const Plan plan = PlanOf(session, 140, 14000);
  ASSERT_EQ(Names(plan), (std::vector<std::string>{"plant"}));
  EXPECT_EQ(plan.processes[0].argv, (Argv{"/opt/wmr/bin/wmr-plant",
                                          "--scenario",
                                          Scenario("paper-controllable-sat.yaml"),
                                          "--pacing",
                                          "lockstep",
                                          "--robot-id",
                                          "1",
                                          "--domain",
                                          "0",
                                          "--profiles",
                                          kProfiles,
                                          "--stats-file",
                                          kOut + "/plant.stats.json",
                                          "--duration",
                                          "140",
                                          "--startup-timeout",
                                          "10",
                                          "--min-truth-readers",
                                          "1",
                                          "--min-sensor-readers",
                                          "1"}));
  ASSERT_EQ(plan.notes.size(), 1u);
  EXPECT_NE(plan.notes[0].find("components.controller is kind: none: not started"),
            std::string::npos)
      << plan.notes[0];
}

TEST(PlanTest, ComponentArgsComeLast) {
  Session session = Load("paper-controllable-sat-lockstep.yaml");
  session.plant.args = {"--log-level", "debug"};
  const Plan plan = PlanOf(session, 140, 14000);
  const auto& argv = plan.processes.back().argv;
  EXPECT_EQ(Argv(argv.end() - 2, argv.end()), (Argv{"--log-level", "debug"}));
}

TEST(PlanTest, ARestartHasItsOwnLogStatsAndRecording) {
  // README "Faults and restarts": restart n runs the same command with DIR/<name>.restart<n>.log
  // and .stats.json; a restarted recorder writes DIR/<session>.restart<n>.mcap.
  Session s = Load("paper-controllable-sat-lockstep.yaml");
  s.controller.restart = {RestartPolicy::When::kOnFailure, 3, 0.5, 5};
  const Plan plan = PlanOf(s, 140, 14000);
  EXPECT_EQ(plan.processes[1].restart.when, RestartPolicy::When::kOnFailure);
  EXPECT_EQ(plan.processes[2].restart.when, RestartPolicy::When::kNever);
  EXPECT_EQ(plan.processes[0].attempt, 0u);
  const PlannedProcess rec = RestartOf(plan, 0, 2);
  EXPECT_EQ(rec.attempt, 2u);
  EXPECT_EQ(rec.log, fs::path(kOut) / "recorder.restart2.log");
  EXPECT_EQ(rec.stats_file, fs::path(kOut) / "recorder.restart2.stats.json");
  EXPECT_EQ(rec.argv, (Argv{"/opt/wmr/bin/wmr-record", "--out",
                            kOut + "/paper-controllable-sat-lockstep.restart2.mcap", "--domain",
                            "0", "--pacing", "lockstep", "--profiles", kProfiles, "--stats-file",
                            kOut + "/recorder.restart2.stats.json"}));
  const PlannedProcess ctrl = RestartOf(plan, 1, 1);
  Argv expected = plan.processes[1].argv;
  for (auto& a : expected) {
    if (a == kOut + "/controller.stats.json") a = kOut + "/controller.restart1.stats.json";
  }
  EXPECT_EQ(ctrl.argv, expected);
  EXPECT_EQ(ctrl.name, "controller");
  EXPECT_EQ(ctrl.restart.max_restarts, 3u);
}

TEST(PlanTest, SecurityGoesToEveryProcessWithAParticipant) {
  // --security DIR (or dds_security): launcher/README.md, "What each process gets": after
  // --profiles, to the recorder, the controller, the plant, the robot-role emulator and the
  // bridges; the controller-role emulator has no participant. The folder must hold the PKI's
  // shared files.
  const fs::path pki = fs::temp_directory_path() / ("wmr-plan-pki-" + std::to_string(::getpid()));
  fs::create_directories(pki);
  SessionOverrides o;
  o.dds_security = pki;
  try {
    ApplyOverrides(Load("paper-controllable-sat-lockstep.yaml"), o);
    FAIL() << "a folder without the PKI's files was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string{e.what()}.find("--security = '" + pki.string() + "': no identity_ca.pem"),
              std::string::npos)
        << e.what();
  }
  for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) {
    std::ofstream(pki / f) << "x";
  }
  const std::string abs = fs::absolute(pki).lexically_normal().string();
  const auto security_after_profiles = [&](const Argv& argv) {
    const auto at = std::find(argv.begin(), argv.end(), "--security");
    return at != argv.end() && at + 1 != argv.end() && *(at + 1) == abs && at != argv.begin() &&
           *(at - 1) == kProfiles;
  };
  const Plan sil =
      PlanOf(ApplyOverrides(Load("paper-controllable-sat-lockstep.yaml"), o), 140, 14000);
  ASSERT_EQ(Names(sil), (std::vector<std::string>{"recorder", "controller", "plant"}));
  for (const auto& p : sil.processes) EXPECT_TRUE(security_after_profiles(p.argv)) << p.name;
  const Plan hil = PlanOf(ApplyOverrides(Load("hil-controller-emulated.yaml"), o), 20, 2000);
  for (const auto& p : hil.processes) {
    const bool has = std::find(p.argv.begin(), p.argv.end(), "--security") != p.argv.end();
    EXPECT_EQ(has, p.name != "controller.board") << p.name;
  }
  const Plan robot = PlanOf(ApplyOverrides(Load("hil-robot-emulated.yaml"), o), 20, 2000);
  for (const auto& p : robot.processes) EXPECT_TRUE(security_after_profiles(p.argv)) << p.name;
  // No PKI: no flag anywhere.
  for (const auto& p : PlanOf(Load("paper-controllable-sat-lockstep.yaml"), 140, 14000).processes) {
    EXPECT_EQ(std::find(p.argv.begin(), p.argv.end(), "--security"), p.argv.end()) << p.name;
  }
  fs::remove_all(pki);
}

// Kind external: nothing started for it, its executable not looked for; the plant's command line
// as with a local controller (it waits for the same peers); the command to start it elsewhere.
TEST(PlanTest, ExternalControllerIsPlannedButNotStarted) {
  Session session = Load("paper-controllable-sat-lockstep.yaml");
  session.controller.kind = "external";
  session.domain_id = 66;
  Session local = session;
  local.controller.kind = "sim";
  // No wmr-controller anywhere: an external one needs none here.
  const Plan plan = PlanOf(session, 140, 14000, Lookup("wmr-controller"));
  ASSERT_EQ(Names(plan), (std::vector<std::string>{"recorder", "controller", "plant"}));
  const PlannedProcess& c = plan.processes[1];
  EXPECT_TRUE(c.external);
  EXPECT_FALSE(c.participant);
  EXPECT_TRUE(c.argv.empty());
  EXPECT_TRUE(c.executable.empty());
  EXPECT_FALSE(c.ends_session);
  EXPECT_EQ(c.health_name, "wmr-controller");
  EXPECT_EQ(plan.ender, 2u);
  // The plant and the recorder get what they get with a local controller.
  const Plan with_local = PlanOf(local, 140, 14000);
  EXPECT_EQ(plan.processes[2].argv, with_local.processes[2].argv);
  EXPECT_EQ(plan.processes[0].argv, with_local.processes[0].argv);
  // The hint: the local controller's command line, without its stats file.
  Argv hint = with_local.processes[1].argv;
  hint[0] = "wmr-controller";
  const auto stats = std::find(hint.begin(), hint.end(), "--stats-file");
  ASSERT_NE(stats, hint.end());
  hint.erase(stats, stats + 2);
  EXPECT_EQ(c.suggested_command, hint);
  EXPECT_NE(std::find(hint.begin(), hint.end(), "66"), hint.end());
  ASSERT_EQ(plan.notes.size(), 1u);
  EXPECT_NE(plan.notes[0].find("components.controller is kind: external: not started here; "
                               "waiting up to 10 s (startup_timeout_s) for its wmr/health as "
                               "'wmr-controller' on domain 66; start it on its host as: "
                               "wmr-controller --scenario "),
            std::string::npos)
      << plan.notes[0];

  session.controller.health_name = "bench-pc";
  EXPECT_EQ(PlanOf(session, 140, 14000).processes[1].health_name, "bench-pc");
  // An external plant ends the session (its STOPPING on wmr/health) and publishes the truth.
  Session ext_plant = local;
  ext_plant.plant.kind = "external";
  const Plan p2 = PlanOf(ext_plant, 140, 14000, Lookup("wmr-plant"));
  EXPECT_EQ(Names(p2), (std::vector<std::string>{"recorder", "controller", "plant"}));
  EXPECT_TRUE(p2.processes[2].external);
  EXPECT_TRUE(p2.processes[2].ends_session);
  EXPECT_EQ(p2.processes[2].health_name, "wmr-plant");
  EXPECT_EQ(p2.ender, 2u);
  EXPECT_EQ(p2.truth, TruthSource::kSimulator);
}

// The participants a session creates on this host against the profile's initial-peers limit.
TEST(PlanTest, ParticipantCountAndLimit) {
  Session session = Load("paper-controllable-sat-lockstep.yaml");  // recorder on
  const Plan plan = PlanOf(session, 140, 14000);
  // launcher + recorder + controller + plant + kToolParticipants.
  const ParticipantCount count = CountHostParticipants(plan);
  EXPECT_EQ(count.total, 4 + kToolParticipants);
  EXPECT_EQ(count.detail, "launcher 1, recorder 1, controller 1, plant 1, tools 2 (kept free)");
  EXPECT_NO_THROW(CheckParticipantLimit(plan, 32, kProfiles));
  EXPECT_NO_THROW(CheckParticipantLimit(plan, 6, kProfiles));             // exactly full
  EXPECT_NO_THROW(CheckParticipantLimit(plan, std::nullopt, kProfiles));  // no such limit
  try {
    CheckParticipantLimit(plan, 5, kProfiles);
    FAIL() << "6 participants passed a limit of 5";
  } catch (const PlanError& e) {
    const std::string m = e.what();
    for (const char* part :
         {"the session would create 6 on domain 0 (launcher 1, recorder 1, controller 1, plant 1, "
          "tools 2 (kept free)), more than the 5 the profiles file /etc/wmr/loopback.xml allows",
          "maxInitialPeersRange", "larger maxInitialPeersRange", "Discovery Server",
          "docs/TWO-HOSTS.md"}) {
      EXPECT_NE(m.find(part), std::string::npos) << part << "\n" << m;
    }
  }
  // An external component is not on this host; a controller-role board emulator has no
  // participant (its bridge has).
  session.controller.kind = "external";
  EXPECT_EQ(CountHostParticipants(PlanOf(session, 140, 14000)).total, 3 + kToolParticipants);
  Session hil = Load("hil-controller-emulated.yaml");
  const Plan hil_plan = PlanOf(hil, 10, 1000);
  std::size_t with_participant = 0;
  for (const auto& p : hil_plan.processes) with_participant += p.participant ? 1 : 0;
  EXPECT_EQ(Names(hil_plan).size() - with_participant, 1u);  // controller.board
  EXPECT_FALSE(hil_plan.processes[hil_plan.processes.size() - 3].participant)
      << hil_plan.processes[hil_plan.processes.size() - 3].name;
}

TEST(PlanTest, Errors) {
  Session session = Load("paper-controllable-sat-lockstep.yaml");
  try {
    PlanOf(session, 140, 14000, Lookup("wmr-controller"));
    FAIL() << "no error for a missing executable";
  } catch (const PlanError& e) {
    EXPECT_STREQ(e.what(),
                 "controller: no executable wmr-controller (build it, or pass --bin-dir); looked "
                 "in:\n    /opt/wmr/bin/wmr-controller");
  }
  Session warp = session;
  warp.plant.kind = "warp-drive";
  EXPECT_THROW(PlanOf(warp, 140, 14000), PlanError);
  SessionOverrides o;
  o.domain_id = 300;
  EXPECT_THROW(ApplyOverrides(session, o), config::ConfigError);
  o = {};
  o.duration_s = -1;
  EXPECT_THROW(ApplyOverrides(session, o), config::ConfigError);
  o = {};
  o.watchdog_s = 0;
  EXPECT_THROW(ApplyOverrides(session, o), config::ConfigError);
}

// sessions/fleet-3-lockstep.yaml: three robots, each with its plant and its controller, spelt
// out from the session file (robot 2: two overrides; robot 3: the fixed-torch scenario).
TEST(PlanTest, FleetOneProcessPairPerRobot) {
  const Session s = Load("fleet-3-lockstep.yaml");
  PlanInputs in{kOut, kProfiles, 30, 3000, Lookup()};
  in.robots = {{30, 3000}, {30, 3000}, {20, 2000}};  // robot 3 shorter: the run's is the longest
  const Plan plan = MakePlan(s, in);
  ASSERT_EQ(Names(plan),
            (std::vector<std::string>{"recorder", "robot-1/controller", "robot-2/controller",
                                      "robot-3/controller", "robot-1/plant", "robot-2/plant",
                                      "robot-3/plant"}));
  EXPECT_EQ(plan.duration_s, 30);
  EXPECT_EQ(plan.last_seq, 3000u);
  ASSERT_EQ(plan.robots.size(), 3u);
  EXPECT_EQ(plan.robots[2].dir, fs::path(kOut) / "robot-3");
  const std::string sat = Scenario("paper-controllable-sat.yaml");
  const std::string fixed = Scenario("paper-fixed-sat.yaml");
  // Every controller reads every robot's wmr/sensor: each plant waits for 3 of them + the recorder.
  EXPECT_EQ(plan.processes[5].argv, (Argv{"/opt/wmr/bin/wmr-plant",
                                          "--scenario",
                                          sat,
                                          "--set",
                                          "disturbance.seed=7",
                                          "--set",
                                          "initial.phi_deg=12",
                                          "--pacing",
                                          "lockstep",
                                          "--robot-id",
                                          "2",
                                          "--domain",
                                          "0",
                                          "--profiles",
                                          kProfiles,
                                          "--stats-file",
                                          kOut + "/robot-2/plant.stats.json",
                                          "--duration",
                                          "30",
                                          "--startup-timeout",
                                          "10",
                                          "--min-truth-readers",
                                          "2",
                                          "--min-sensor-readers",
                                          "4"}));
  EXPECT_EQ(plan.processes[3].argv,
            (Argv{"/opt/wmr/bin/wmr-controller", "--scenario", fixed, "--set", "disturbance.seed=3",
                  "--pacing", "lockstep", "--robot-id", "3", "--domain", "0", "--profiles",
                  kProfiles, "--stats-file", kOut + "/robot-3/controller.stats.json",
                  "--startup-timeout", "10", "--min-state-readers", "2"}));
  EXPECT_EQ(plan.processes[6].argv[std::find(plan.processes[6].argv.begin(),
                                             plan.processes[6].argv.end(), "--duration") -
                                   plan.processes[6].argv.begin() + 1],
            "20");
  EXPECT_EQ(plan.processes[4].log, fs::path(kOut) / "robot-1/plant.log");
  for (std::size_t i = 0; i < plan.processes.size(); ++i) {
    EXPECT_EQ(plan.processes[i].ends_session, i >= 4) << plan.processes[i].name;
  }
  // A restart keeps the robot's command and folder.
  const PlannedProcess again = RestartOf(plan, 2, 1);
  EXPECT_EQ(again.log, fs::path(kOut) / "robot-2/controller.restart1.log");
  EXPECT_EQ(std::count(again.argv.begin(), again.argv.end(), "disturbance.seed=7"), 1);

  // Robot 2 alone: the recorder, its controller, its plant; its own duration and last seq.
  std::vector<std::size_t> indices;
  const Plan two = RobotPlan(plan, 1, &indices);
  EXPECT_EQ(indices, (std::vector<std::size_t>{0, 2, 5}));
  EXPECT_EQ(Names(two),
            (std::vector<std::string>{"recorder", "robot-2/controller", "robot-2/plant"}));
  EXPECT_EQ(two.ender, 2u);
  EXPECT_EQ(two.session.robot_id, 2);
  const Plan three = RobotPlan(plan, 2, nullptr);
  EXPECT_EQ(three.last_seq, 2000u);
  EXPECT_EQ(three.session.scenario, fs::path(fixed));
}

// fleet_mode: instances: the fleet of sessions/fleet-3-lockstep.yaml served by one controller
// and one plant, named as in a one-robot session; each reads the robots file the launcher writes
// (each robot's id, absolute scenario and set, as its own process would get them in
// process-per-robot) and writes each robot's counters into the robot's folder.
TEST(PlanTest, FleetInstancesOnePlantAndOneControllerForAllRobots) {
  Session s = Load("fleet-3-lockstep.yaml");
  s.fleet_mode = FleetMode::kInstances;
  PlanInputs in{kOut, kProfiles, 30, 3000, Lookup()};
  in.robots = {{30, 3000}, {30, 3000}, {20, 2000}};
  const Plan plan = MakePlan(s, in);
  ASSERT_TRUE(plan.instances());
  ASSERT_EQ(Names(plan), (std::vector<std::string>{"recorder", "controller", "plant"}));
  EXPECT_EQ(plan.ender, 2u);
  EXPECT_EQ(plan.last_seq, 3000u);
  EXPECT_EQ(
      plan.processes[2].argv,
      (Argv{"/opt/wmr/bin/wmr-plant", "--robots", kOut + "/plant.robots.yaml", "--pacing",
            "lockstep", "--domain", "0", "--profiles", kProfiles, "--stats-file",
            kOut + "/plant.stats.json", "--robot-stats-file", kOut + "/robot-{id}/plant.stats.json",
            "--startup-timeout", "10", "--min-truth-readers", "2", "--min-sensor-readers", "2"}));
  EXPECT_EQ(plan.processes[1].argv,
            (Argv{"/opt/wmr/bin/wmr-controller", "--robots", kOut + "/controller.robots.yaml",
                  "--pacing", "lockstep", "--domain", "0", "--profiles", kProfiles, "--stats-file",
                  kOut + "/controller.stats.json", "--robot-stats-file",
                  kOut + "/robot-{id}/controller.stats.json", "--startup-timeout", "10",
                  "--min-state-readers", "2"}));
  const std::string sat = Scenario("paper-controllable-sat.yaml");
  const std::string fixed = Scenario("paper-fixed-sat.yaml");
  const YAML::Node plant = YAML::Load(RobotsFileText(plan, "plant"));
  ASSERT_EQ(plant["robots"].size(), 3u);
  EXPECT_EQ(plant["robots"][1]["robot_id"].as<int>(), 2);
  EXPECT_EQ(plant["robots"][1]["scenario"].as<std::string>(), sat);
  EXPECT_EQ(
      plant["robots"][1]["set"].as<std::vector<std::string>>(),
      (std::vector<std::string>{"disturbance.seed=7", "initial.phi_deg=12", "duration_s=30"}));
  EXPECT_EQ(plant["robots"][2]["scenario"].as<std::string>(), fixed);
  EXPECT_EQ(plant["robots"][2]["set"].as<std::vector<std::string>>(),
            (std::vector<std::string>{"disturbance.seed=3", "duration_s=20"}));
  const YAML::Node controller = YAML::Load(RobotsFileText(plan, "controller"));
  EXPECT_EQ(controller["robots"][0]["set"].size(), 0u);
  EXPECT_EQ(controller["robots"][2]["set"].as<std::vector<std::string>>(),
            (std::vector<std::string>{"disturbance.seed=3"}));
  EXPECT_EQ(RobotsFilePath(plan, "plant"), fs::path(kOut) / "plant.robots.yaml");

  // A restart reads the same robots file, its counters under its own name.
  const PlannedProcess again = RestartOf(plan, 1, 1);
  EXPECT_EQ(again.argv[2], kOut + "/controller.robots.yaml");
  EXPECT_EQ(again.argv.back(), "2");
  EXPECT_NE(std::find(again.argv.begin(), again.argv.end(),
                      kOut + "/robot-{id}/controller.restart1.stats.json"),
            again.argv.end());

  // Robot 3 alone: the shared processes, with its own counters; its own duration.
  std::vector<std::size_t> indices;
  const Plan three = RobotPlan(plan, 2, &indices);
  EXPECT_EQ(indices, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(Names(three), (std::vector<std::string>{"recorder", "controller", "plant"}));
  EXPECT_EQ(three.ender, 2u);
  EXPECT_EQ(three.last_seq, 2000u);
  EXPECT_EQ(three.processes[2].stats_file, fs::path(kOut) / "robot-3/plant.stats.json");
  EXPECT_EQ(three.processes[1].stats_file, fs::path(kOut) / "robot-3/controller.stats.json");
  EXPECT_EQ(three.processes[0].stats_file, plan.processes[0].stats_file);

  // The participants: launcher, recorder, controller, plant, tools, whatever the robot count;
  // process-per-robot: two per robot.
  EXPECT_EQ(CountHostParticipants(plan).total, 4 + kToolParticipants);
  s.robots.clear();
  in.robots.clear();
  for (std::uint16_t id = 1; id <= 32; ++id) {
    s.robots.push_back({id, s.scenario, {}});
    in.robots.emplace_back(30, 3000);
  }
  EXPECT_NO_THROW(CheckParticipantLimit(MakePlan(s, in), 32, kProfiles));
  s.fleet_mode = FleetMode::kProcessPerRobot;
  EXPECT_THROW(CheckParticipantLimit(MakePlan(s, in), 32, kProfiles), PlanError);
}

}  // namespace
}  // namespace wmr::launcher
