// The report from fixed inputs: summary.json's keys (launcher/README.md, "Outputs"), the exit
// code and the console lines for each way a run ends. No process, no participant.

#include "wmr/launcher/report.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <string>
#include <vector>

namespace wmr::launcher {
namespace {

namespace fs = std::filesystem;
const fs::path kOut = "/tmp/wmr-report-out";

Plan SilPlan(Pacing pacing = Pacing::kLockstep) {
  Session s =
      LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/paper-controllable-sat-lockstep.yaml");
  s.recorder_enabled = false;
  s.pacing = pacing;
  return MakePlan(s, {kOut, "/etc/wmr/loopback.xml", 0.02, 2,
                      [](std::string_view name, std::vector<fs::path>*) {
                        return fs::path("/opt/wmr/bin") / name;
                      }});
}

// Ground truth seq 0..2 (last_seq 2), every controller state but the last.
scoring::JoinResult Rows(std::size_t n) {
  scoring::JoinResult j;
  for (std::size_t k = 0; k < n; ++k) {
    metrics::SampleRow r{};
    r.t = 0.01 * static_cast<double>(k);
    r.e2 = 0.001;
    j.rows.push_back(r);
  }
  j.ground_truth_received = n;
  j.ground_truth_missing = 3 - n;
  if (n < 3) j.missing_seqs = {2};
  j.controller_state_missing = n > 0 ? 1 : 0;
  return j;
}

struct Fixture {
  Plan plan = SilPlan();
  std::vector<ProcessOutcome> outcomes{
      {true, app::ExitStatus{true, SIGTERM}, false},  // controller: stopped by the launcher
      {true, app::ExitStatus{false, 0}, false}};      // plant: finished
  std::vector<nlohmann::json> stats{
      {{"deadline_misses", 2}, {"late_commands", 0}},
      {{"deadline_misses", 3}, {"late_commands", 7}, {"safe_state_entries", 1}}};
  std::map<std::string, HealthView> health{
      {"plant_server", {msg::STOPPING, 14001, 40, 50, "done"}}};
  scoring::JoinResult join = Rows(3);
  std::vector<Fault> faults;
  std::vector<nlohmann::json> fault_stats;

  Report Make(End end, bool quiet = false) const {
    dds::EndpointCounts gt;
    gt.samples_lost = 4;
    dds::EndpointCounts cs;
    cs.incompatible_qos = 1;
    return MakeReport({plan, "sessions/x.yaml", "paper-controllable-sat", metrics::SummaryOptions{},
                       false, end, outcomes, stats, join, health, gt, cs, 2.0, 0.5, quiet, faults,
                       fault_stats});
  }
};

TEST(ReportTest, PlantFinishedEverySample) {
  const Fixture f;
  const Report r = f.Make(End::kPlantFinished);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.lines.empty());
  const auto& j = r.summary;
  EXPECT_EQ(j["session"]["name"], "paper-controllable-sat-lockstep");
  EXPECT_EQ(j["session"]["file"], "sessions/x.yaml");
  EXPECT_EQ(j["session"]["scenario_name"], "paper-controllable-sat");
  EXPECT_EQ(j["session"]["pacing"], "lockstep");
  EXPECT_EQ(j["session"]["domain"], 0);
  EXPECT_EQ(j["session"]["robot_id"], 1);
  EXPECT_EQ(j["session"]["profiles"], "/etc/wmr/loopback.xml");
  EXPECT_EQ(j["runner"]["kind"], "dds-session");
  EXPECT_EQ(j["runner"]["end"], "plant-finished");
  EXPECT_DOUBLE_EQ(j["runner"]["wall_time_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["runner"]["speed_vs_real_time"].get<double>(), 0.02 / 2.0);
  EXPECT_EQ(j["ground_truth_source"], "simulator");
  const auto& c = j["processes"]["controller"];
  EXPECT_EQ(c["component"], "controller");
  EXPECT_EQ(c["kind"], "sim");
  EXPECT_EQ(c["executable"], "/opt/wmr/bin/wmr-controller");
  EXPECT_EQ(c["log"], (kOut / "controller.log").string());
  EXPECT_TRUE(c["exit_code"].is_null());
  EXPECT_EQ(c["signal"], "SIGTERM");
  EXPECT_EQ(c["killed_after_sigterm_timeout"], false);
  EXPECT_EQ(c["command"][0], "/opt/wmr/bin/wmr-controller");
  EXPECT_EQ(j["processes"]["plant"]["exit_code"], 0);
  EXPECT_TRUE(j["processes"]["plant"]["signal"].is_null());
  EXPECT_EQ(j["health"]["plant_server"]["cycles"], 14001);
  const auto& d = j["dds"];
  EXPECT_EQ(d["ground_truth_expected"], 3);
  EXPECT_EQ(d["ground_truth_received"], 3);
  EXPECT_EQ(d["ground_truth_missing"], 0);
  EXPECT_EQ(d["controller_state_received"], 2);
  EXPECT_EQ(d["controller_state_missing"], 1);
  EXPECT_EQ(d["deadline_misses"], 2 + 3);  // summed over the stats files
  EXPECT_EQ(d["late_commands"], 7);
  EXPECT_EQ(d["safe_state_entries"], 1);
  EXPECT_EQ(d["counters_from"], "stats-files");
  EXPECT_EQ(d["launcher_readers"]["ground_truth_samples_lost"], 4);
  EXPECT_EQ(d["launcher_readers"]["incompatible_qos"], 1);
  EXPECT_TRUE(j.contains("convergence_time_s"));  // metrics::ToJson's keys are there
  EXPECT_FALSE(j.contains("convergence_observable"));
  EXPECT_EQ(FinalLine(f.plan, f.join, 3.14, true),
            "paper-controllable-sat-lockstep: done: 3 samples (0.02 s of robot time) in 3.1 s; "
            "wrote " +
                kOut.string());
}

TEST(ReportTest, CountersFromHealthWithoutStatsFiles) {
  Fixture f;
  f.stats = {nullptr, nullptr};
  const Report r = f.Make(End::kPlantFinished);
  EXPECT_EQ(r.summary["dds"]["counters_from"], "health");
  EXPECT_EQ(r.summary["dds"]["deadline_misses"], 40);
  EXPECT_EQ(r.summary["dds"]["late_commands"], 50);
  EXPECT_TRUE(r.summary["processes"]["plant"]["stats"].is_null());
}

TEST(ReportTest, LockstepMissingSampleFails) {
  Fixture f;
  f.join = Rows(2);
  const Report r = f.Make(End::kPlantFinished);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.lines, (std::vector<std::string>{
                         "lockstep run incomplete: 1 of 3 ground-truth samples missing (seq 2)"}));
  EXPECT_FALSE(FinalLine(f.plan, f.join, 1, false).find("FAILED: 2 samples") == std::string::npos);
}

TEST(ReportTest, RealtimeMissingSampleIsCounted) {
  Fixture f;
  f.plan = SilPlan(Pacing::kRealtime);
  f.join = Rows(2);
  EXPECT_EQ(f.Make(End::kPlantFinished).exit_code, 0);
  EXPECT_EQ(f.Make(End::kPlantFinished).lines,
            (std::vector<std::string>{"note: 1 of 3 ground-truth samples missing (seq 2) "
                                      "(realtime: counted, not an error)"}));
  EXPECT_TRUE(f.Make(End::kPlantFinished, /*quiet=*/true).lines.empty());
  EXPECT_EQ(f.Make(End::kPlantFinished).summary["session"]["pacing"], "realtime");
}

TEST(ReportTest, NoGroundTruthFails) {
  Fixture f;
  f.join = Rows(0);
  const Report r = f.Make(End::kPlantFinished);
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_FALSE(r.lines.empty());
  EXPECT_EQ(r.lines[0],
            "no ground-truth sample of robot 1 was received on wmr/ground_truth (domain 0)");
  EXPECT_FALSE(r.summary.contains("convergence_time_s"));
}

TEST(ReportTest, HowTheRunEnded) {
  const Fixture f;
  EXPECT_EQ(f.Make(End::kFailed).exit_code, 1);
  EXPECT_EQ(f.Make(End::kFailed).summary["runner"]["end"], "process-failed");
  EXPECT_EQ(f.Make(End::kWatchdog).exit_code, 1);
  EXPECT_EQ(f.Make(End::kWatchdog).summary["runner"]["end"], "watchdog");
  EXPECT_EQ(f.Make(End::kInterrupted).exit_code, 130);
  EXPECT_EQ(f.Make(End::kInterrupted).summary["runner"]["end"], "interrupted");
}

TEST(ReportTest, KilledAndNotStarted) {
  Fixture f;
  f.outcomes[0] = {true, app::ExitStatus{true, SIGKILL}, true};
  f.outcomes[1] = {false, std::nullopt, false};  // the plant never started
  const Report r = f.Make(End::kFailed);
  EXPECT_EQ(r.summary["processes"]["controller"]["signal"], "SIGKILL");
  EXPECT_EQ(r.summary["processes"]["controller"]["killed_after_sigterm_timeout"], true);
  // Planned but not started: what it would have been, no command or exit.
  EXPECT_EQ(r.summary["processes"]["plant"]["executable"], "/opt/wmr/bin/wmr-plant");
  EXPECT_FALSE(r.summary["processes"]["plant"].contains("command"));
}

// A controller SIGKILLed at t = 5.23 s and restarted, then the plant stopped (SIGSTOP) at 7.23 s;
// the plant's stats file has safe-state events before, after the first and after the second.
TEST(ReportTest, FaultsWithWhatTheOthersDid) {
  using std::chrono::milliseconds;
  Fixture f;
  const auto t = std::chrono::steady_clock::time_point{} + std::chrono::seconds(1000);
  const auto ns = [&t](milliseconds after) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>((t + after).time_since_epoch())
        .count();
  };
  Fault killed;
  killed.process = 0;
  killed.pid = 321;
  killed.status = app::ExitStatus{true, SIGKILL};
  killed.at = t;
  killed.since = t - milliseconds(10);  // the launcher's previous poll saw it running
  killed.session_s = 5.23;
  killed.plant_cycle = 523;
  killed.log = kOut / "controller.log";
  killed.running = {1};
  killed.action = Fault::Action::kRestarted;
  killed.detail = "restart 1 of 3 after 0.5 s (restart: on-failure)";
  killed.restarted_s = 5.73;
  killed.restarted_pid = 330;
  Fault stopped;
  stopped.kind = Fault::Kind::kStopped;
  stopped.process = 1;
  stopped.pid = 322;
  stopped.stop_signal = SIGSTOP;
  stopped.at = t + milliseconds(2000);
  stopped.since = t + milliseconds(1990);
  stopped.session_s = 7.23;
  stopped.running = {0};
  stopped.action = Fault::Action::kWaited;
  stopped.detail = "waited: a stopped process is not restarted (it may be continued)";
  stopped.continued_s = 8.25;
  f.faults = {killed, stopped};
  f.fault_stats = {nullptr, nullptr};
  f.outcomes[0].restarts = 1;
  f.outcomes[0].log = kOut / "controller.restart1.log";
  f.stats[1]["safe_state_events"] = {
      {{"event", "enter"}, {"sample", 100}, {"stamp_ns", ns(milliseconds(-3000))}},
      {{"event", "enter"},
       {"sample", 528},
       {"stamp_ns", ns(milliseconds(52))},
       {"reason", "no fresh command for 5 cycles"}},
      {{"event", "resume"}, {"sample", 590}, {"stamp_ns", ns(milliseconds(630))}},
      {{"event", "enter"}, {"sample", 650}, {"stamp_ns", ns(milliseconds(1200))}},
      {{"event", "resume"}, {"sample", 660}, {"stamp_ns", ns(milliseconds(1300))}},
      {{"event", "enter"}, {"sample", 740}, {"stamp_ns", ns(milliseconds(2100))}}};
  const Report r = f.Make(End::kPlantFinished);
  EXPECT_EQ(r.exit_code, 0);  // the faults were handled
  const auto& j = r.summary["faults"];
  ASSERT_EQ(j.size(), 2u);
  const auto& k = j[0];
  EXPECT_EQ(k["process"], "controller");
  EXPECT_EQ(k["event"], "died");
  EXPECT_EQ(k["signal"], "SIGKILL");
  EXPECT_TRUE(k["exit_code"].is_null());
  EXPECT_EQ(k["pid"], 321);
  EXPECT_EQ(k["session_time_s"], 5.23);
  EXPECT_EQ(k["plant_cycle"], 523);
  EXPECT_EQ(k["action"], "restarted");
  EXPECT_EQ(k["restarted_at_s"], 5.73);
  EXPECT_EQ(k["restarted_pid"], 330);
  EXPECT_EQ(k["log"], (kOut / "controller.log").string());
  EXPECT_TRUE(k["stats"].is_null());
  // The episode the fault caused (up to the first resumption) from the launcher's last sight of
  // the process running to the next fault's, with their delay; the rest of that window only
  // counted.
  ASSERT_EQ(k["others"]["plant"]["safe_state_events"].size(), 2u);
  EXPECT_EQ(k["others"]["plant"]["later_safe_state_events"], 2);
  EXPECT_DOUBLE_EQ(k["others"]["plant"]["safe_state_events"][0]["after_fault_ms"].get<double>(),
                   52.0);
  EXPECT_EQ(k["others"]["plant"]["running_at_fault"], true);
  EXPECT_EQ(k["consequences"],
            (std::vector<std::string>{
                "controller died (signal SIGKILL) at t=5.23 s (plant cycle 523); the launcher: "
                "restart 1 of 3 after 0.5 s (restart: on-failure)",
                "plant: safe state at sample 528, 52 ms after the fault was seen (no fresh "
                "command for 5 cycles)",
                "plant: left its safe state at sample 590, 630 ms after the fault was seen",
                "plant: 2 later safe-state event(s), not attributed to this fault",
                "plant: kept running until it was stopped by SIGSTOP at t=7.23 s"}));
  const auto& s = j[1];
  EXPECT_EQ(s["event"], "stopped");
  EXPECT_EQ(s["signal"], "SIGSTOP");
  EXPECT_EQ(s["action"], "waited");
  EXPECT_DOUBLE_EQ(s["stopped_for_s"].get<double>(), 8.25 - 7.23);
  EXPECT_FALSE(s.contains("stats"));
  EXPECT_EQ(s["consequences"][0],
            "plant was stopped by SIGSTOP at t=7.23 s; the launcher: waited: a stopped process is "
            "not restarted (it may be continued)");
  EXPECT_EQ(s["consequences"][1],
            "controller: kept running to the end of the session (signal "
            "SIGTERM)");
  // The restarted controller: its last attempt's log, and how many restarts.
  EXPECT_EQ(r.summary["processes"]["controller"]["restarts"], 1);
  EXPECT_EQ(r.summary["processes"]["controller"]["log"],
            (kOut / "controller.restart1.log").string());
  // The console lists them after the run (not with --quiet: the supervisor said them at once).
  ASSERT_EQ(r.lines.size(), 2u);
  EXPECT_EQ(r.lines[0].rfind("fault 1 of 2\n    controller died (signal SIGKILL)", 0), 0u)
      << r.lines[0];
  EXPECT_TRUE(f.Make(End::kPlantFinished, /*quiet=*/true).lines.empty());

  // A process that logs entries only (wmr-board-sim, controller role): the episode ends before
  // its second entry.
  f.faults = {killed};
  f.fault_stats = {nullptr};
  f.stats[1]["safe_state_events"] = {
      {{"event", "enter"}, {"tick", 598}, {"stamp_ns", ns(milliseconds(-11))}},  // before
      {{"event", "enter"}, {"tick", 599}, {"stamp_ns", ns(milliseconds(-5))}},
      {{"event", "enter"}, {"tick", 1529}, {"stamp_ns", ns(milliseconds(9329))}}};
  const Report one = f.Make(End::kPlantFinished);
  const auto& only = one.summary["faults"][0]["others"]["plant"];
  ASSERT_EQ(only["safe_state_events"].size(), 1u);
  EXPECT_EQ(only["safe_state_events"][0]["tick"], 599);
  EXPECT_EQ(only["later_safe_state_events"], 1);
  EXPECT_EQ(one.summary["faults"][0]["consequences"][1],
            "plant: safe state at tick 599, 5 ms before the launcher saw it");
}

TEST(ReportTest, RealRobotHasNoGroundTruth) {
  Fixture f;
  Session s = LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/hil-robot-serial.yaml");
  f.plan = MakePlan(s, {kOut, "/etc/wmr/loopback.xml", 20, 2000,
                        [](std::string_view name, std::vector<fs::path>*) {
                          return fs::path("/opt/wmr/bin") / name;
                        }});
  f.join = Rows(0);
  const Report r = f.Make(End::kPlantFinished);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.summary["ground_truth_source"], "none");
  EXPECT_EQ(r.summary["ground_truth_note"], "a real robot: no wmr/ground_truth, so no samples.csv");
  EXPECT_EQ(r.summary["processes"]["plant.bridge"]["port"], "/dev/ttyUSB0");
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_NE(r.lines[0].find("a real robot publishes no wmr/ground_truth"), std::string::npos);
}

// A fleet's faults per robot: those of its processes only, renumbered as in its RobotPlan, with
// the others running at the time that are its own.
TEST(ReportTest, RobotFaultsAreRenumbered) {
  Fault a;  // the recorder (0) died; 1..4 running
  a.process = 0;
  a.running = {1, 2, 3, 4};
  Fault b;  // robot 2's controller (2) died; 0, 1, 3, 4 running
  b.process = 2;
  b.running = {0, 1, 3, 4};
  Fault c;  // robot 1's plant (3)
  c.process = 3;
  const std::vector<nlohmann::json> stats{{{"n", "a"}}, {{"n", "b"}}, nullptr};
  std::vector<nlohmann::json> mine;
  // Robot 2 is processes 0 (recorder), 2 (controller), 4 (plant) of the whole plan.
  const std::vector<Fault> f = RobotFaults({a, b, c}, {0, 2, 4}, stats, &mine);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0].process, 0u);
  EXPECT_EQ(f[0].running, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(f[1].process, 1u);
  EXPECT_EQ(f[1].running, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(mine, (std::vector<nlohmann::json>{{{"n", "a"}}, {{"n", "b"}}}));
}

// The fleet table: one row per robot from its summary.json, the CSV cells from those rows.
TEST(ReportTest, FleetTableFromEachRobotsSummary) {
  RobotReport one{1, "paper-controllable-sat", "/out/robot-1", {}};
  one.report.summary = {
      {"samples", 3001},
      {"convergence_time_s", 4.25},
      {"max_abs_error_after_convergence", {{"e1_mm", 0.125}, {"e2_mm", 0.5}, {"e3_deg", 0.25}}},
      {"dds",
       {{"late_commands", 3},
        {"safe_state_entries", 1},
        {"deadline_misses", 0},
        {"ground_truth_missing", 0}}}};
  RobotReport two{7, "paper-fixed-sat", "/out/robot-7", {}};
  two.report.exit_code = 1;
  two.report.summary = {{"samples", 12},
                        {"convergence_time_s", nullptr},
                        {"max_abs_error_after_convergence", nullptr},
                        {"dds", {{"late_commands", 0}, {"safe_state_entries", 0}}}};
  const nlohmann::json rows = {FleetRow(one), FleetRow(two)};
  EXPECT_EQ(rows[0]["robot_id"], 1);
  EXPECT_EQ(rows[0]["ok"], true);
  EXPECT_EQ(rows[1]["ok"], false);
  EXPECT_EQ(rows[1]["deadline_misses"], nullptr);  // not in its summary: not made up
  EXPECT_EQ(FleetCsv(rows),
            "robot_id,scenario_name,ok,samples,convergence_time_s,e1_after_convergence_mm,"
            "e2_after_convergence_mm,e3_after_convergence_deg,late_commands,safe_state_entries,"
            "deadline_misses,ground_truth_missing\n"
            "1,paper-controllable-sat,true,3001,4.25,0.125,0.5,0.25,3,1,0,0\n"
            "7,paper-fixed-sat,false,12,,,,,0,0,,\n");
}

}  // namespace
}  // namespace wmr::launcher
