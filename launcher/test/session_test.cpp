// Session files: what a good one yields, and the errors a bad one gives.

#include "wmr/launcher/session.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <utility>

namespace wmr::launcher {
namespace {

namespace fs = std::filesystem;

class SessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wmr_launcher_session_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  static std::string Scenario() {
    return std::string(WMR_SOURCE_DIR) + "/scenarios/paper-controllable-sat.yaml";
  }
  std::string Good() const {
    return "name: test-session\n"
           "description: a session of the tests\n"
           "scenario: " +
           Scenario() +
           "\n"
           "pacing: realtime\n"
           "robot_id: 3\n"
           "domain_id: 7\n"
           "duration_s: 2.5\n"
           "startup_timeout_s: 4\n"
           "realtime: {command_timeout_cycles: 9, stall_hold_cycles: 40}\n"
           "components:\n"
           "  plant: {kind: sim, set: [disturbance.enabled=false], args: [--log-level, debug]}\n"
           "  controller: {kind: sim}\n"
           "  recorder: {enabled: false}\n";
  }
  static std::string ErrorOf(const fs::path& file) {
    try {
      LoadSession(file);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }

  fs::path dir_;
};

TEST_F(SessionTest, GoodFileYieldsEveryKey) {
  const Session s = LoadSession(Write("good.yaml", Good()));
  EXPECT_EQ(s.name, "test-session");
  EXPECT_EQ(s.description, "a session of the tests");
  EXPECT_EQ(s.scenario, fs::path(Scenario()).lexically_normal());
  EXPECT_EQ(s.pacing, Pacing::kRealtime);
  EXPECT_EQ(s.robot_id, 3);
  EXPECT_EQ(s.domain_id, 7U);
  ASSERT_TRUE(s.duration_s.has_value());
  EXPECT_EQ(*s.duration_s, 2.5);
  EXPECT_EQ(s.startup_timeout_s, 4.0);
  EXPECT_EQ(s.command_timeout_cycles, 9U);
  EXPECT_EQ(s.stall_hold_cycles, 40U);
  EXPECT_EQ(s.plant.kind, "sim");
  EXPECT_EQ(s.plant.set, std::vector<std::string>{"disturbance.enabled=false"});
  EXPECT_EQ(s.plant.args, (std::vector<std::string>{"--log-level", "debug"}));
  EXPECT_EQ(s.controller.kind, "sim");
  EXPECT_TRUE(s.controller.set.empty());
  EXPECT_FALSE(s.recorder_enabled);
  EXPECT_FALSE(s.watchdog_s.has_value());
  EXPECT_DOUBLE_EQ(WatchdogSeconds(s, 2.5), 4 + 2.5 * 1.5 + 30);
}

TEST_F(SessionTest, DdsSecurityIsAPkiFolderRelativeToTheFileAndReadsBack) {
  // Relative to the session file, like dds_profiles; it must hold the PKI's shared files.
  const std::string missing = ErrorOf(Write("nopki.yaml", Good() + "dds_security: pki\n"));
  EXPECT_NE(missing.find("dds_security = '" + (dir_ / "pki").string() +
                         "': no such folder (make the PKI with scripts/make-pki.sh DIR)"),
            std::string::npos)
      << missing;
  fs::create_directories(dir_ / "pki");
  EXPECT_NE(ErrorOf(Write("empty.yaml", Good() + "dds_security: pki\n")).find("no identity_ca.pem"),
            std::string::npos);
  for (const char* f : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) {
    Write("pki/" + std::string{f}, "x");
  }
  const Session s = LoadSession(Write("secured.yaml", Good() + "dds_security: pki\n"));
  EXPECT_EQ(fs::absolute(s.dds_security).lexically_normal(), (dir_ / "pki").lexically_normal());
  const fs::path again = Write("again.yaml", YAML::Dump(ToYaml(s, 2.5)));
  EXPECT_EQ(LoadSession(again).dds_security, fs::absolute(dir_ / "pki").lexically_normal());
  EXPECT_TRUE(LoadSession(Write("plain.yaml", Good())).dds_security.empty());
}

TEST_F(SessionTest, DefaultsAndPathsRelativeToTheSessionFile) {
  fs::create_directories(dir_ / "sessions");
  fs::create_directories(dir_ / "scenarios");
  fs::copy_file(Scenario(), dir_ / "scenarios" / "s.yaml");
  const Session s =
      LoadSession(Write("sessions/min.yaml",
                        "name: min\nscenario: ../scenarios/s.yaml\npacing: lockstep\n"
                        "components: {plant: {kind: sim}, controller: {kind: none}}\n"));
  EXPECT_EQ(s.scenario, (dir_ / "scenarios" / "s.yaml").lexically_normal());
  // The same through a relative name of the session file (as `wmr-hil run sessions/x.yaml`).
  const fs::path relative = fs::relative(dir_ / "sessions" / "min.yaml");
  ASSERT_TRUE(relative.is_relative());
  const Session r = LoadSession(relative);
  EXPECT_EQ(fs::weakly_canonical(r.scenario), fs::weakly_canonical(dir_ / "scenarios" / "s.yaml"));
  EXPECT_EQ(s.pacing, Pacing::kLockstep);
  EXPECT_EQ(s.robot_id, 1);
  EXPECT_EQ(s.domain_id, 0U);
  EXPECT_FALSE(s.duration_s.has_value());
  EXPECT_EQ(s.startup_timeout_s, 10.0);
  EXPECT_EQ(s.controller.kind, "none");
  EXPECT_DOUBLE_EQ(WatchdogSeconds(s, 140), 10 + 140 * 2 + 30);
}

TEST_F(SessionTest, ResolvedYamlReadsBackTheSame) {
  const Session s = LoadSession(Write("good.yaml", Good()));
  std::ofstream(dir_ / "resolved.yaml") << ToYaml(s, 2.5);
  const Session r = LoadSession(dir_ / "resolved.yaml");
  EXPECT_EQ(r.name, s.name);
  EXPECT_EQ(r.scenario, s.scenario);
  EXPECT_EQ(r.pacing, s.pacing);
  EXPECT_EQ(r.robot_id, s.robot_id);
  EXPECT_EQ(r.domain_id, s.domain_id);
  EXPECT_EQ(r.duration_s, s.duration_s);
  EXPECT_EQ(r.command_timeout_cycles, s.command_timeout_cycles);
  EXPECT_EQ(r.stall_hold_cycles, s.stall_hold_cycles);
  EXPECT_EQ(r.plant.set, s.plant.set);
  EXPECT_EQ(r.plant.args, s.plant.args);
}

// The processes turn these times into integer counts of ms or ns: 1e300 s would overflow them.
TEST_F(SessionTest, TimesAreBounded) {
  std::string huge = Good();
  huge.replace(huge.find("duration_s: 2.5"), 15, "duration_s: 1e300");
  EXPECT_NE(ErrorOf(Write("d.yaml", huge)).find("duration_s: = 1e+300: must be <= 1e+06 s"),
            std::string::npos)
      << ErrorOf(Write("d.yaml", huge));
  std::string slow = Good();
  slow.replace(slow.find("startup_timeout_s: 4"), 20, "startup_timeout_s: 3601");
  EXPECT_NE(ErrorOf(Write("s.yaml", slow)).find("startup_timeout_s: = 3601: must be <= 3600 s"),
            std::string::npos)
      << ErrorOf(Write("s.yaml", slow));
  EXPECT_NE(ErrorOf(Write("w.yaml", Good() + "watchdog_s: 2e6\n"))
                .find("watchdog_s: = 2e+06: must be <= 1e+06 s"),
            std::string::npos);
  EXPECT_EQ(*LoadSession(Write("ok.yaml", Good() + "watchdog_s: 1e6\n")).watchdog_s, 1e6);
}

TEST_F(SessionTest, CommandGateSettingsArePassedToThePlantAndCheckedAtLoad) {
  Session s = LoadSession(
      Write("g.yaml", Good() + "command_gate: {on_invalid: safe, max_abs_torque_nm: 2.5}\n"));
  EXPECT_EQ(s.command_gate, (std::vector<std::string>{"on_invalid=safe", "max_abs_torque_nm=2.5"}));
  std::ofstream(dir_ / "resolved.yaml") << ToYaml(s, 2.5);
  EXPECT_EQ(LoadSession(dir_ / "resolved.yaml").command_gate, s.command_gate);
  std::string e = ErrorOf(Write("b.yaml", Good() + "command_gate: {on_invalid: maybe}\n"));
  EXPECT_NE(e.find("command_gate.on_invalid"), std::string::npos) << e;
  EXPECT_NE(e.find("hold or safe"), std::string::npos) << e;
  e = ErrorOf(Write("c.yaml", Good() + "command_gate: {window: 3}\n"));
  EXPECT_NE(e.find("command_gate.window"), std::string::npos) << e;
  e = ErrorOf(Write("d.yaml", Good() + "command_gate: {window_samples: 0}\n"));
  EXPECT_NE(e.find("command_gate.window_samples"), std::string::npos) << e;
}

// scheduled_changes (issue 15): passed to wmr-controller as --change, kept by ToYaml, the syntax
// checked at load, and only for a controller that is wmr-controller.
TEST_F(SessionTest, ScheduledChangesGoToTheControllerAndAreCheckedAtLoad) {
  const std::string changes =
      "scheduled_changes: ['300:controller.gains.k1=4.0,controller.gains.q1=3', "
      "'900:controller.switching=sgn']\n";
  const Session s = LoadSession(Write("c.yaml", Good() + changes));
  EXPECT_EQ(s.scheduled_changes,
            (std::vector<std::string>{"300:controller.gains.k1=4.0,controller.gains.q1=3",
                                      "900:controller.switching=sgn"}));
  const KindRow* controller = FindKind("controller", "sim");
  ASSERT_NE(controller, nullptr);
  LaunchContext ctx{s, "/p/loopback.xml", 2.5, "/out/controller.stats.json"};
  const std::vector<std::string> args = controller->processes[0].make_args(ctx, s.controller);
  const auto at = std::find(args.begin(), args.end(), "--change");
  ASSERT_NE(at, args.end());
  ASSERT_LT(at + 3, args.end());
  EXPECT_EQ(at[1], s.scheduled_changes[0]);
  EXPECT_EQ(at[2], "--change");
  EXPECT_EQ(at[3], s.scheduled_changes[1]);
  std::ofstream(dir_ / "resolved.yaml") << ToYaml(s, 2.5);
  EXPECT_EQ(LoadSession(dir_ / "resolved.yaml").scheduled_changes, s.scheduled_changes);
  EXPECT_TRUE(LoadSession(Write("none.yaml", Good())).scheduled_changes.empty());

  std::string e =
      ErrorOf(Write("b.yaml", Good() + "scheduled_changes: ['x:controller.gains.k1=2']\n"));
  EXPECT_NE(e.find("scheduled_changes"), std::string::npos) << e;
  EXPECT_NE(e.find("'x' is not a seq"), std::string::npos) << e;
  e = ErrorOf(Write("d.yaml", Good() + "scheduled_changes: ['10:controller.gains.k1']\n"));
  EXPECT_NE(e.find("expected name=value"), std::string::npos) << e;
  std::string none = Good() + changes;
  none.replace(none.find("controller: {kind: sim}"), 23, "controller: {kind: none}");
  e = ErrorOf(Write("n.yaml", none));
  EXPECT_NE(e.find("scheduled_changes: need components.controller.kind: sim"), std::string::npos)
      << e;
}

TEST_F(SessionTest, UnknownKeyIsAnErrorNamingIt) {
  std::string text = Good() + "pacnig: lockstep\n";
  EXPECT_NE(ErrorOf(Write("a.yaml", text)).find("unknown key(s): pacnig"), std::string::npos)
      << ErrorOf(dir_ / "a.yaml");
  text = Good();
  text.replace(text.find("controller: {kind: sim}"), 23, "controller: {kind: sim, gains: 1}");
  EXPECT_NE(ErrorOf(Write("b.yaml", text)).find("components.controller.gains"), std::string::npos)
      << ErrorOf(dir_ / "b.yaml");
}

TEST_F(SessionTest, BadPacingNamesTheKeyTheValueAndTheChoices) {
  std::string text = Good();
  text.replace(text.find("pacing: realtime"), 16, "pacing: fast");
  const std::string e = ErrorOf(Write("p.yaml", text));
  EXPECT_NE(e.find("p.yaml: pacing: = 'fast': must be one of lockstep, realtime"),
            std::string::npos)
      << e;
}

TEST_F(SessionTest, MissingScenarioFileIsAnError) {
  std::string text = Good();
  text.replace(text.find(Scenario()), Scenario().size(), "no/such/scenario.yaml");
  const std::string e = ErrorOf(Write("m.yaml", text));
  EXPECT_NE(e.find("m.yaml: scenario: = '"), std::string::npos) << e;
  EXPECT_NE(e.find("no/such/scenario.yaml': no such file"), std::string::npos) << e;
}

TEST_F(SessionTest, BadComponentKindListsTheKinds) {
  std::string text = Good();
  text.replace(text.find("controller: {kind: sim}"), 23, "controller: {kind: hardware}");
  const std::string e = ErrorOf(Write("k.yaml", text));
  EXPECT_NE(e.find("components.controller.kind: = 'hardware': must be one of sim, serial-emulated, "
                   "serial, serial-gpsim, none"),
            std::string::npos)
      << e;
}

TEST_F(SessionTest, BadSetEntryAndEnabledRecorderAreErrors) {
  std::string text = Good();
  text.replace(text.find("[disturbance.enabled=false]"), 27, "[nonsense]");
  EXPECT_NE(ErrorOf(Write("s.yaml", text)).find("expected key.path=value"), std::string::npos);
  text = Good();
  text.replace(text.find("enabled: false"), 14, "enabled: maybe");
  EXPECT_NE(ErrorOf(Write("r.yaml", text)).find("recorder.enabled"), std::string::npos);
  text = Good();
  text.replace(text.find("enabled: false"), 14, "enabled: true, extra: 1");
  EXPECT_NE(ErrorOf(Write("r2.yaml", text)).find("unknown key(s): components.recorder.extra"),
            std::string::npos);
}

TEST_F(SessionTest, RestartPolicyKeysAndDefaults) {
  // README "Faults and restarts": never by default; on-failure with max_restarts 3, backoff_s
  // 0.5, backoff_max_s 5 unless given.
  const Session plain = LoadSession(Write("plain.yaml", Good()));
  EXPECT_EQ(plain.controller.restart.when, RestartPolicy::When::kNever);
  EXPECT_EQ(plain.recorder.restart.when, RestartPolicy::When::kNever);
  std::string text = Good();
  text.replace(text.find("controller: {kind: sim}"), 23,
               "controller: {kind: sim, restart: {policy: on-failure, max_restarts: 2, "
               "backoff_s: 0.25, backoff_max_s: 0.75}}");
  text.replace(text.find("recorder: {enabled: false}"), 26,
               "recorder: {enabled: true, restart: {policy: on-failure}}");
  const Session s = LoadSession(Write("r.yaml", text));
  const auto expect_on_failure = [](const RestartPolicy& p, std::uint32_t max, double backoff_s,
                                    double backoff_max_s) {
    EXPECT_EQ(p.when, RestartPolicy::When::kOnFailure);
    EXPECT_EQ(p.max_restarts, max);
    EXPECT_EQ(p.backoff_s, backoff_s);
    EXPECT_EQ(p.backoff_max_s, backoff_max_s);
  };
  expect_on_failure(s.controller.restart, 2, 0.25, 0.75);
  expect_on_failure(s.recorder.restart, 3, 0.5, 5.0);
  // backoff_s x 2^(n-1), at most backoff_max_s.
  EXPECT_EQ(s.controller.restart.BackoffBefore(1), 0.25);
  EXPECT_EQ(s.controller.restart.BackoffBefore(2), 0.5);
  EXPECT_EQ(s.controller.restart.BackoffBefore(3), 0.75);
  EXPECT_EQ(s.controller.restart.BackoffBefore(40), 0.75);
  EXPECT_EQ(s.recorder.restart.BackoffBefore(4), 4.0);
  EXPECT_EQ(s.recorder.restart.BackoffBefore(5), 5.0);
  // session.yaml spells the policy out and reads back the same.
  std::ofstream(dir_ / "resolved.yaml") << ToYaml(s, 2.5);
  const Session back = LoadSession(dir_ / "resolved.yaml");
  expect_on_failure(back.controller.restart, 2, 0.25, 0.75);
  expect_on_failure(back.recorder.restart, 3, 0.5, 5.0);
  EXPECT_EQ(back.plant.restart.when, RestartPolicy::When::kNever);
}

TEST_F(SessionTest, BadRestartPolicyIsAnErrorNamingTheKey) {
  const auto error_with = [this](const std::string& component_line) {
    std::string text = Good();
    const std::string old = component_line.rfind("plant", 0) == 0
                                ? "plant: {kind: sim, set: [disturbance.enabled=false], args: "
                                  "[--log-level, debug]}"
                                : "controller: {kind: sim}";
    text.replace(text.find(old), old.size(), component_line);
    return ErrorOf(Write("bad.yaml", text));
  };
  // The component's entry, and what its error says.
  const std::pair<std::string, std::string> cases[] = {
      {"controller: {kind: sim, restart: {policy: always}}",
       "components.controller.restart.policy: = 'always': must be one of never, on-failure"},
      {"controller: {kind: sim, restart: {policy: on-failure, max_restarts: 0}}",
       "components.controller.restart.max_restarts: = 0: must be 1..100"},
      {"controller: {kind: sim, restart: {policy: on-failure, backoff_s: -1}}",
       "components.controller.restart.backoff_s"},
      {"controller: {kind: sim, restart: {policy: on-failure, backoff_s: 2, backoff_max_s: 1}}",
       "components.controller.restart.backoff_max_s: = 1: must be backoff_s (2) .. 600"},
      {"controller: {kind: sim, restart: {policy: never, max_restarts: 2}}",
       "components.controller.restart.max_restarts: is only for policy: on-failure"},
      {"controller: {kind: sim, restart: {policy: on-failure, limit: 2}}",
       "unknown key(s): components.controller.restart.limit"},
      {"controller: {kind: none, restart: {policy: on-failure}}",
       "components.controller.restart: policy: on-failure: kind none starts no process"},
      // The plant owns robot time: its death ends the session, whatever the file says.
      {"plant: {kind: sim, restart: {policy: on-failure}}",
       "components.plant.restart: policy: on-failure: the plant cannot be restarted: it owns "
       "robot time"},
  };
  for (const auto& [line, expected] : cases) {
    const std::string e = error_with(line);
    EXPECT_NE(e.find(expected), std::string::npos) << line << "\n" << e;
  }
  EXPECT_EQ(error_with("plant: {kind: sim, restart: {policy: never}}"), "(no error)");
}

// Kind external (launcher/README.md): started on another host, watched through wmr/health.
TEST_F(SessionTest, ExternalKindTakesAHealthNameAndNoRestart) {
  const auto with = [this](const std::string& controller_line) {
    std::string text = Good();
    const std::string old = "controller: {kind: sim}";
    text.replace(text.find(old), old.size(), controller_line);
    return Write("external.yaml", text);
  };
  const Session plain = LoadSession(with("controller: {kind: external}"));
  EXPECT_EQ(plain.controller.kind, "external");
  EXPECT_EQ(plain.controller.health_name, "");  // the kind's default, below
  const KindRow* row = FindKind("controller", "external");
  ASSERT_NE(row, nullptr);
  EXPECT_TRUE(row->external);
  EXPECT_TRUE(row->processes.empty());
  EXPECT_EQ(row->health_name, "wmr-controller");
  ASSERT_NE(FindKind("plant", "external"), nullptr);
  EXPECT_EQ(FindKind("plant", "external")->health_name, "wmr-plant");
  EXPECT_EQ(FindKind("plant", "external")->truth, TruthSource::kSimulator);

  const Session named =
      LoadSession(with("controller: {kind: external, health_name: rt-pc-controller}"));
  EXPECT_EQ(named.controller.health_name, "rt-pc-controller");
  // session.yaml keeps it.
  const Session again = ReadSession(ToYaml(named, 2.5), dir_ / "again.yaml");
  EXPECT_EQ(again.controller.kind, "external");
  EXPECT_EQ(again.controller.health_name, "rt-pc-controller");
  EXPECT_EQ(ErrorOf(with("controller: {kind: external, restart: {policy: never}}")), "(no error)");

  const std::pair<std::string, std::string> errors[] = {
      {"controller: {kind: external, restart: {policy: on-failure}}",
       "external.yaml: components.controller.restart: policy: on-failure: kind external is "
       "started on its own host, not by the launcher, so the launcher cannot restart it"},
      {"controller: {kind: sim, health_name: x}",
       "external.yaml: components.controller.health_name: = 'x': only kind external takes a "
       "health_name"},
      {"controller: {kind: external, health_name: ''}",
       "components.controller.health_name: = '': must be the 1..64-character process name"},
      {"controller: {kind: external, port: /dev/ttyUSB0}",
       "components.controller.port: = '/dev/ttyUSB0': only the serial kinds take a port"},
      {"controller: {kind: remote}",
       "must be one of sim, serial-emulated, serial, serial-gpsim, "
       "none, external"},
  };
  for (const auto& [line, expected] : errors) {
    const std::string e = ErrorOf(with(line));
    EXPECT_NE(e.find(expected), std::string::npos) << line << "\n" << e;
  }
}

TEST_F(SessionTest, RecorderStartsFirstAndWritesTheSessionsMcap) {
  std::string text = Good();
  text.replace(text.find("enabled: false"), 14, "enabled: true");
  const Session s = LoadSession(Write("rec.yaml", text));
  ASSERT_TRUE(s.recorder_enabled);
  const KindRow* rec = FindKind("recorder", s.recorder.kind);
  ASSERT_NE(rec, nullptr);
  ASSERT_EQ(rec->processes.size(), 1u);
  EXPECT_EQ(rec->processes[0].executable, "wmr-record");
  LaunchContext ctx{s, "/p/loopback.xml", 2.5, "/out/recorder.stats.json", 1};
  const std::vector<std::string> args = rec->processes[0].make_args(ctx, s.recorder);
  ASSERT_GE(args.size(), 2u);
  EXPECT_EQ(args[0], "--out");
  EXPECT_EQ(args[1], "/out/" + s.name + ".mcap");
  // With a recorder the plant and the controller wait for two readers of their outputs.
  const auto plant_args = FindKind("plant", "sim")->processes[0].make_args(ctx, s.plant);
  for (const char* option : {"--min-truth-readers", "--min-sensor-readers"}) {
    const auto it = std::find(plant_args.begin(), plant_args.end(), option);
    ASSERT_NE(it, plant_args.end()) << option;
    EXPECT_EQ(*(it + 1), "2") << option;
  }
}

TEST_F(SessionTest, KindTableBuildsTheContractsCommandLine) {
  const Session s = LoadSession(Write("good.yaml", Good()));
  const KindRow* plant = FindKind("plant", "sim");
  ASSERT_NE(plant, nullptr);
  ASSERT_EQ(plant->processes.size(), 1u);
  EXPECT_EQ(plant->processes[0].executable, "wmr-plant");
  EXPECT_TRUE(plant->processes[0].ends_session);
  LaunchContext ctx{s, "/p/loopback.xml", 2.5, "/out/plant.stats.json"};
  const std::vector<std::string> args = plant->processes[0].make_args(ctx, s.plant);
  const std::vector<std::string> expected{"--scenario",
                                          fs::path(Scenario()).lexically_normal().string(),
                                          "--set",
                                          "disturbance.enabled=false",
                                          "--pacing",
                                          "realtime",
                                          "--robot-id",
                                          "3",
                                          "--domain",
                                          "7",
                                          "--profiles",
                                          "/p/loopback.xml",
                                          "--stats-file",
                                          "/out/plant.stats.json",
                                          "--duration",
                                          "2.5",
                                          "--startup-timeout",
                                          "4",
                                          "--min-truth-readers",
                                          "1",
                                          "--min-sensor-readers",
                                          "1",
                                          "--command-timeout-cycles",
                                          "9",
                                          "--stall-hold-cycles",
                                          "40",
                                          "--log-level",
                                          "debug"};
  EXPECT_EQ(args, expected);
  const KindRow* none = FindKind("controller", "none");
  ASSERT_NE(none, nullptr);
  EXPECT_TRUE(none->processes.empty());
  EXPECT_EQ(FindKind("plant", "none"), nullptr);
  EXPECT_EQ(FormatDouble(140.0), "140");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
}

TEST_F(SessionTest, SerialEmulatedPlantStartsTheEmulatorThenTheBridge) {
  std::string text = Good();
  text.replace(text.find("plant: {kind: sim,"), 18, "plant: {kind: serial-emulated,");
  const Session s = LoadSession(Write("hil.yaml", text));
  EXPECT_EQ(s.plant.kind, "serial-emulated");
  EXPECT_TRUE(s.plant.port.empty());
  const KindRow* row = FindKind("plant", s.plant.kind);
  ASSERT_NE(row, nullptr);
  EXPECT_TRUE(row->serial);
  EXPECT_EQ(row->truth, TruthSource::kEmulator);
  ASSERT_EQ(row->processes.size(), 2u);
  const ProcessRow& board = row->processes[0];
  const ProcessRow& bridge = row->processes[1];
  EXPECT_EQ(board.executable, "wmr-board-sim");
  EXPECT_TRUE(board.makes_port);
  EXPECT_TRUE(board.ends_session);  // the emulated robot owns robot time
  EXPECT_EQ(bridge.executable, "wmr-serial-bridge");
  EXPECT_FALSE(bridge.ends_session);
  LaunchContext ctx{s, "/p/loopback.xml", 2.5, "/out/plant.board.stats.json", 0, "/out/plant.pty"};
  const auto b = board.make_args(ctx, s.plant);
  const auto has = [](const std::vector<std::string>& a, const std::string& k,
                      const std::string& v) {
    const auto it = std::find(a.begin(), a.end(), k);
    return it != a.end() && it + 1 != a.end() && *(it + 1) == v;
  };
  EXPECT_TRUE(has(b, "--role", "robot"));
  EXPECT_TRUE(has(b, "--pty-link", "/out/plant.pty"));
  EXPECT_TRUE(has(b, "--duration", "2.5"));
  EXPECT_TRUE(has(b, "--domain", "7"));
  EXPECT_TRUE(has(b, "--min-truth-readers", "1"));
  EXPECT_TRUE(has(b, "--set", "disturbance.enabled=false"));
  EXPECT_NE(std::find(b.begin(), b.end(), "--publish-truth"), b.end());
  ctx.stats_file = "/out/plant.bridge.stats.json";
  const auto g = bridge.make_args(ctx, s.plant);
  EXPECT_TRUE(has(g, "--port", "/out/plant.pty"));
  EXPECT_TRUE(has(g, "--role", "robot"));
  EXPECT_TRUE(has(g, "--pacing", "realtime"));
  EXPECT_TRUE(has(g, "--profiles", "/p/loopback.xml"));
  EXPECT_TRUE(has(g, "--stats-file", "/out/plant.bridge.stats.json"));
  EXPECT_EQ(std::find(g.begin(), g.end(), "--duration"), g.end());  // stopped by the launcher
  EXPECT_EQ(g.back(), "debug");                                     // args: go to the bridge, last
}

TEST_F(SessionTest, SerialPlantNeedsAPortAndEndsTheSessionThroughTheBridge) {
  std::string text = Good();
  text.replace(text.find("plant: {kind: sim,"), 18, "plant: {kind: serial,");
  EXPECT_NE(ErrorOf(Write("noport.yaml", text)).find("components.plant.port: missing"),
            std::string::npos)
      << ErrorOf(Write("noport.yaml", text));
  text.replace(text.find("kind: serial,"), 13, "kind: serial, port: /dev/ttyUSB0,");
  const Session s = LoadSession(Write("port.yaml", text));
  EXPECT_EQ(s.plant.port, "/dev/ttyUSB0");
  const KindRow* row = FindKind("plant", "serial");
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->truth, TruthSource::kNone);
  ASSERT_EQ(row->processes.size(), 1u);
  EXPECT_TRUE(row->processes[0].ends_session);
  LaunchContext ctx{s, "", 2.5, "/out/plant.bridge.stats.json", 0, s.plant.port};
  const auto a = row->processes[0].make_args(ctx, s.plant);
  EXPECT_EQ(a[0], "--port");
  EXPECT_EQ(a[1], "/dev/ttyUSB0");
  const auto it = std::find(a.begin(), a.end(), "--duration");
  ASSERT_NE(it, a.end());
  EXPECT_EQ(*(it + 1), "2.5");
  // session.yaml keeps the port.
  const YAML::Node y = ToYaml(s, 2.5);
  EXPECT_EQ(y["components"]["plant"]["port"].as<std::string>(), "/dev/ttyUSB0");
}

TEST_F(SessionTest, SerialKindsNeedRealtimeAndOnlyTheyTakeAPort) {
  std::string text = Good();
  text.replace(text.find("pacing: realtime"), 16, "pacing: lockstep");
  text.replace(text.find("controller: {kind: sim}"), 23, "controller: {kind: serial-emulated}");
  EXPECT_NE(ErrorOf(Write("ls.yaml", text)).find("needs pacing: realtime"), std::string::npos)
      << ErrorOf(Write("ls.yaml", text));
  text = Good();
  text.replace(text.find("controller: {kind: sim}"), 23, "controller: {kind: sim, port: /x}");
  EXPECT_NE(ErrorOf(Write("p.yaml", text)).find("only the serial kinds take a port"),
            std::string::npos);
  const KindRow* c = FindKind("controller", "serial-emulated");
  ASSERT_NE(c, nullptr);
  ASSERT_EQ(c->processes.size(), 2u);
  EXPECT_FALSE(c->processes[0].ends_session);  // the simulated plant ends the session
  EXPECT_EQ(c->truth, TruthSource::kNotPlant);
  // The firmware in gpsim: the same shape, the board process wmr-board-gpsim, which makes the
  // pty link as wmr-board-sim does.
  const KindRow* g = FindKind("controller", "serial-gpsim");
  ASSERT_NE(g, nullptr);
  EXPECT_TRUE(g->serial);
  ASSERT_EQ(g->processes.size(), 2u);
  EXPECT_EQ(g->processes[0].executable, "wmr-board-gpsim");
  EXPECT_TRUE(g->processes[0].makes_port);
  EXPECT_FALSE(g->processes[0].ends_session);
  EXPECT_EQ(g->processes[1].executable, "wmr-serial-bridge");
  EXPECT_EQ(g->truth, TruthSource::kNotPlant);
}

TEST(ShippedSessionsTest, EveryFileInSessionsLoads) {
  int n = 0;
  int hil = 0;
  for (const auto& e : fs::directory_iterator(fs::path(WMR_SOURCE_DIR) / "sessions")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Session s = LoadSession(e.path());
    EXPECT_EQ(s.name + ".yaml", e.path().filename().string());
    EXPECT_TRUE(fs::is_regular_file(s.scenario));
    if (e.path().filename().string().rfind("hil-", 0) == 0) {
      // The HIL sessions: one component is a serial kind, and they run in real time.
      EXPECT_TRUE(FindKind("plant", s.plant.kind)->serial ||
                  FindKind("controller", s.controller.kind)->serial);
      EXPECT_EQ(s.pacing, Pacing::kRealtime);
      ++hil;
      continue;
    }
    EXPECT_EQ(s.plant.kind, "sim");
    EXPECT_EQ(s.controller.kind, "sim");
    EXPECT_EQ(s.pacing, e.path().string().find("realtime") != std::string::npos
                            ? Pacing::kRealtime
                            : Pacing::kLockstep);
    ++n;
  }
  EXPECT_GE(n, 7);
  EXPECT_EQ(hil, 5);  // robot and controller, emulated and serial; the controller in gpsim
}

}  // namespace
}  // namespace wmr::launcher

namespace wmr::launcher {
namespace {

// robots: (launcher/README.md "Several robots"): each robot's id, scenario and set:.
class FleetSessionTest : public SessionTest {
 protected:
  std::string Fleet(const std::string& robots, const std::string& plant_kind = "sim") const {
    return "name: fleet\nscenario: " + Scenario() +
           "\npacing: lockstep\n"
           "components:\n"
           "  plant: {kind: " +
           plant_kind +
           ", set: [disturbance.enabled=false]}\n"
           "  controller: {kind: sim}\n"
           "robots:\n" +
           robots;
  }
  // The error of a fleet session file with these robots (and plant kind).
  std::string FleetError(const std::string& robots, const std::string& plant_kind = "sim") {
    return ErrorOf(Write("bad.yaml", Fleet(robots, plant_kind)));
  }
};

TEST_F(FleetSessionTest, RobotsWithTheirOwnScenarioAndOverrides) {
  fs::copy_file(Scenario(), dir_ / "other.yaml");
  const Session s =
      LoadSession(Write("fleet.yaml", Fleet("  - robot_id: 4\n"
                                            "  - {robot_id: 9, set: [a.b=1, c=2]}\n"
                                            "  - {robot_id: 2, scenario: other.yaml}\n")));
  ASSERT_TRUE(s.fleet());
  ASSERT_EQ(s.robots.size(), 3U);
  EXPECT_EQ(s.robots[0].robot_id, 4);
  EXPECT_EQ(s.robots[0].scenario, s.scenario);
  EXPECT_TRUE(s.robots[0].set.empty());
  EXPECT_EQ(s.robots[1].robot_id, 9);
  EXPECT_EQ(s.robots[1].set, (std::vector<std::string>{"a.b=1", "c=2"}));
  EXPECT_EQ(s.robots[2].scenario, (dir_ / "other.yaml").lexically_normal());  // file-relative
  EXPECT_EQ(s.fleet_mode, FleetMode::kInstances);                             // the default

  // Robot 9 runs as robot 9, its set: after the component's.
  const Session nine = RobotSession(s, s.robots[1]);
  EXPECT_FALSE(nine.fleet());
  EXPECT_EQ(nine.robot_id, 9);
  EXPECT_EQ(nine.plant.set,
            (std::vector<std::string>{"disturbance.enabled=false", "a.b=1", "c=2"}));
  EXPECT_EQ(nine.controller.set, (std::vector<std::string>{"a.b=1", "c=2"}));

  // session.yaml reads back to the same robots.
  const Session again = LoadSession(Write("again.yaml", YAML::Dump(ToYaml(s, 3))));
  ASSERT_EQ(again.robots.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again.robots[i].robot_id, s.robots[i].robot_id);
    EXPECT_EQ(again.robots[i].scenario, fs::absolute(s.robots[i].scenario).lexically_normal());
    EXPECT_EQ(again.robots[i].set, s.robots[i].set);
  }
}

TEST_F(FleetSessionTest, BadRobotsAreErrorsNamingTheEntry) {
  const auto has = [](const std::string& error, const std::string& part) {
    return error.find(part) != std::string::npos;
  };
  std::string e = FleetError("  - robot_id: 1\n  - robot_id: 1\n");
  EXPECT_TRUE(has(e, "robots[1].robot_id: = 1: named twice")) << e;
  e = FleetError("  - {scenario: x.yaml}\n");
  EXPECT_TRUE(has(e, "robots[0].robot_id") && has(e, "missing")) << e;
  e = FleetError("  - {robot_id: 1, scenario: nowhere.yaml}\n");
  EXPECT_TRUE(has(e, "robots[0].scenario") && has(e, "nowhere.yaml': no such file")) << e;
  e = FleetError("  - {robot_id: 1, set: [novalue]}\n");
  EXPECT_TRUE(has(e, "robots[0].set: 'novalue': expected key.path=value")) << e;
  e = FleetError("  - {robot_id: 1, seam: 3}\n");
  EXPECT_TRUE(has(e, "unknown key(s): robots[0].seam")) << e;
  e = FleetError("  - {robot_id: 70000}\n");
  EXPECT_TRUE(has(e, "robots[0].robot_id") && has(e, "65535")) << e;
  e = FleetError("  []\n");
  EXPECT_TRUE(has(e, "robots") && has(e, "at least one robot")) << e;
  e = ErrorOf(Write("both.yaml", Fleet("  - robot_id: 1\n") + "robot_id: 2\n"));
  EXPECT_TRUE(has(e, "robot_id") && has(e, "each entry has its robot_id")) << e;
  e = ErrorOf(Write("mode.yaml", Fleet("  - robot_id: 1\n") + "fleet_mode: threads\n"));
  EXPECT_TRUE(has(e, "fleet_mode") && has(e, "process-per-robot") && has(e, "instances")) << e;
  e = ErrorOf(Write("single.yaml", Good() + "fleet_mode: process-per-robot\n"));
  EXPECT_TRUE(has(e, "fleet_mode") && has(e, "is for a session with robots:")) << e;
}

// fleet_mode: instances (one plant and one controller serve every robot) is the default,
// process-per-robot is chosen by name, and the mode reads back from session.yaml.
TEST_F(FleetSessionTest, FleetModeInstances) {
  const Session def = LoadSession(Write("def.yaml", Fleet("  - robot_id: 1\n")));
  EXPECT_EQ(def.fleet_mode, FleetMode::kInstances);
  const Session per = LoadSession(
      Write("per.yaml", Fleet("  - robot_id: 1\n") + "fleet_mode: process-per-robot\n"));
  EXPECT_EQ(per.fleet_mode, FleetMode::kProcessPerRobot);
  const Session s = LoadSession(
      Write("inst.yaml", Fleet("  - robot_id: 1\n  - robot_id: 2\n") + "fleet_mode: instances\n"));
  EXPECT_EQ(s.fleet_mode, FleetMode::kInstances);
  EXPECT_EQ(ToString(s.fleet_mode), "instances");
  EXPECT_EQ(ToString(FleetMode::kProcessPerRobot), "process-per-robot");
  const Session again = LoadSession(Write("again.yaml", YAML::Dump(ToYaml(s, 3))));
  EXPECT_EQ(again.fleet_mode, FleetMode::kInstances);
  EXPECT_EQ(again.robots.size(), 2U);
  const std::string e = ErrorOf(Write("one.yaml", Good() + "fleet_mode: instances\n"));
  EXPECT_NE(e.find("is for a session with robots:"), std::string::npos) << e;
}

TEST_F(FleetSessionTest, AFleetRunsTheSimKindsOnly) {
  std::string text = Fleet("  - robot_id: 1\n", "serial-emulated");
  text.replace(text.find("pacing: lockstep"), 16, "pacing: realtime");  // the serial kinds' pacing
  const std::string e = ErrorOf(Write("serial.yaml", text));
  EXPECT_NE(e.find("plant.kind: = 'serial-emulated': a session with robots: runs kind sim only"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace wmr::launcher
