// wmr-hil against stand-ins for wmr-plant and wmr-controller (test/stand_in.cpp, through
// --bin-dir): failures name the process and show its log, a child that ignores SIGTERM is
// killed, the watchdog fires, Ctrl-C stops everything, and published samples become the tables.
// No test asserts a maximum latency; the wall-clock bounds are only there so a hang shows.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

struct Result {
  int rc{-1};
  std::string err;
  double wall_s{0};  // lower bounds only (a grace or a watchdog that cannot end early); a hang
                     // is caught by the test's ctest TIMEOUT, not by a wall-clock assertion
};

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class SupervisionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wmr_launcher_supervision_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bin");
    fs::create_symlink(WMR_STAND_IN_EXE, dir_ / "bin" / "wmr-plant");
    fs::create_symlink(WMR_STAND_IN_EXE, dir_ / "bin" / "wmr-controller");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  static std::string List(const std::vector<std::string>& items) {
    std::string s = "[";
    for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", \"" : "\"") + items[i] + "\"";
    return s + "]";
  }
  // A session file over the paper's scenario with the stand-ins' behaviour in args:.
  fs::path Session(const std::string& pacing, const std::vector<std::string>& plant_args,
                   const std::vector<std::string>& controller_args,
                   const std::string& controller_kind = "sim",
                   const std::string& controller_restart = "{policy: never}") {
    const fs::path p = dir_ / "session.yaml";
    std::ofstream(p) << "name: supervision-test\n"
                     << "scenario: " << WMR_SOURCE_DIR << "/scenarios/paper-controllable-sat.yaml\n"
                     << "pacing: " << pacing << "\n"
                     << "domain_id: " << Domain() << "\n"
                     << "duration_s: 0.5\n"
                     << "startup_timeout_s: 2\n"
                     << "components:\n"
                     << "  plant: {kind: sim, args: " << List(plant_args) << "}\n"
                     << "  controller: {kind: " << controller_kind
                     << ", args: " << List(controller_args) << ", restart: " << controller_restart
                     << "}\n";
    return p;
  }
  // A domain of this test process's own, so parallel runs do not see each other.
  static std::string Domain() { return std::to_string(1 + getpid() % 200); }

  // Runs wmr-hil run SESSION --out DIR --bin-dir BIN EXTRA...; SIGINT after `interrupt_after`.
  Result Run(const fs::path& session, std::vector<std::string> extra = {},
             std::optional<std::chrono::milliseconds> interrupt_after = {}) {
    std::vector<std::string> args{WMR_HIL_EXE,
                                  "run",
                                  session.string(),
                                  "--out",
                                  (dir_ / "out").string(),
                                  "--bin-dir",
                                  (dir_ / "bin").string()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const fs::path err = dir_ / "wmr-hil.stderr";
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const auto t0 = Clock::now();
    pid_t pid = -1;
    Result r;
    if (posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ) != 0) {
      ADD_FAILURE() << "cannot start " << args[0];
      return r;
    }
    posix_spawn_file_actions_destroy(&actions);
    if (interrupt_after) {
      std::this_thread::sleep_for(*interrupt_after);
      kill(pid, SIGINT);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.err = ReadText(err);
    return r;
  }
  nlohmann::json Summary() const {
    return nlohmann::json::parse(ReadText(dir_ / "out/summary.json"));
  }

  fs::path dir_;
};

TEST_F(SupervisionTest, ControllerExitingEarlyFailsTheRunNamingItWithItsLogTail) {
  const Result r =
      Run(Session("lockstep", {}, {"--stand-in-exit", "1", "--stand-in-after", "0.3"}));
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("controller ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ended before the plant finished: exit code 1 (error)"), std::string::npos)
      << r.err;
  // The last 5 lines of controller.log, not more.
  EXPECT_NE(r.err.find("    [stand-in controller] INFO log line 6"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ending by itself with exit code 1"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("INFO log line 2"), std::string::npos) << r.err;
  const auto j = Summary();
  EXPECT_EQ(j["processes"]["controller"]["exit_code"], 1);
  // The plant was stopped with SIGTERM, which the stand-in takes as a clean stop.
  EXPECT_EQ(j["processes"]["plant"]["exit_code"], 0);
  EXPECT_EQ(j["processes"]["plant"]["stats"]["exit_reason"], "signal");
  EXPECT_EQ(j["runner"]["end"], "process-failed");
}

TEST_F(SupervisionTest, RestartOnFailureThenTheLimitFailsTheRun) {
  // The controller exits 1 after 0.3 s each time; max_restarts 1: one restart, then the run fails.
  const Result r = Run(Session("lockstep", {}, {"--stand-in-exit", "1", "--stand-in-after", "0.3"},
                               "sim", "{policy: on-failure, max_restarts: 1, backoff_s: 0.1}"));
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("died at t="), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": exit code 1 (error); restart 1 of 1 after 0.1 s (restart: on-failure)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("restarted controller (pid "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ended before the plant finished: exit code 1 (error); restarted 1 times "
                       "already (max_restarts 1)"),
            std::string::npos)
      << r.err;
  // Each attempt has its own log; both ran to their own end.
  for (const char* log : {"out/controller.log", "out/controller.restart1.log"}) {
    EXPECT_NE(ReadText(dir_ / log).find("ending by itself with exit code 1"), std::string::npos)
        << log;
  }
  const auto j = Summary();
  ASSERT_EQ(j["faults"].size(), 2u) << j["faults"].dump(2);
  EXPECT_EQ(j["faults"][0]["action"], "restarted");
  EXPECT_EQ(j["faults"][0]["exit_code"], 1);
  EXPECT_EQ(j["faults"][0]["restarted_pid"], j["faults"][1]["pid"]);
  EXPECT_EQ(j["faults"][1]["attempt"], 1);
  EXPECT_EQ(j["faults"][1]["action"], "ended-session");
  EXPECT_EQ(j["processes"]["controller"]["restarts"], 1);
  EXPECT_EQ(j["processes"]["controller"]["log"], (dir_ / "out/controller.restart1.log").string());
  EXPECT_EQ(j["runner"]["end"], "process-failed");
}

TEST_F(SupervisionTest, ChildIgnoringSigtermIsKilledAfterTheGrace) {
  const Result r =
      Run(Session("realtime", {"--stand-in-after", "0.3"}, {"--stand-in-ignore-sigterm"}));
  EXPECT_NE(r.err.find("controller did not stop within 3 s of SIGTERM: killed (SIGKILL)"),
            std::string::npos)
      << r.err;
  EXPECT_GE(r.wall_s, 3.0);
  const auto j = Summary();
  EXPECT_EQ(j["processes"]["controller"]["signal"], "SIGKILL");
  EXPECT_EQ(j["processes"]["controller"]["killed_after_sigterm_timeout"], true);
  EXPECT_EQ(j["processes"]["plant"]["exit_code"], 0);
  // The stand-ins published nothing: a run without ground truth fails.
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("no ground-truth sample"), std::string::npos) << r.err;
}

TEST_F(SupervisionTest, WatchdogStopsAHungSession) {
  const Result r = Run(Session("lockstep", {}, {}), {"--watchdog", "1.5"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("watchdog: the session ran past its wall-clock bound of 1.5 s"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("plant still running"), std::string::npos) << r.err;
  EXPECT_GE(r.wall_s, 1.5);
  EXPECT_EQ(Summary()["runner"]["end"], "watchdog");
}

TEST_F(SupervisionTest, ControllerNoneFailsWhenThePlantGivesUp) {
  // The stand-in plant does what wmr-plant does without a controller: exit 3 after a while.
  const Result r =
      Run(Session("lockstep", {"--stand-in-exit", "3", "--stand-in-after", "0.5"}, {}, "none"));
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("plant ("), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("failed: exit code 3 (a peer never appeared within the startup timeout)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the controller is kind: none"), std::string::npos) << r.err;
  EXPECT_EQ(Summary()["processes"]["controller"]["kind"], "none");
}

TEST_F(SupervisionTest, MissingExecutableIsABadInstallationAndStartsNothing) {
  fs::remove(dir_ / "bin" / "wmr-controller");
  const Result r = Run(Session("lockstep", {}, {}));
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("controller: no executable wmr-controller"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "plant.log"));
}

TEST_F(SupervisionTest, BadSessionExits2) {
  const fs::path p = dir_ / "bad.yaml";
  std::ofstream(p) << "name: x\nscenario: nowhere.yaml\npacing: lockstep\ncomponents: {}\n";
  const Result r = Run(p);
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("bad session: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nowhere.yaml': no such file"), std::string::npos) << r.err;
}

TEST_F(SupervisionTest, InterruptStopsEveryProcessAndExits130) {
  const Result r = Run(Session("lockstep", {}, {}), {}, 1500ms);
  EXPECT_EQ(r.rc, 130) << r.err;
  EXPECT_NE(r.err.find("interrupted by SIGINT"), std::string::npos) << r.err;
  const auto j = Summary();
  EXPECT_EQ(j["runner"]["end"], "interrupted");
  // Both got SIGTERM (once: the children are in their own process groups) and ended cleanly.
  EXPECT_EQ(j["processes"]["plant"]["exit_code"], 0);
  EXPECT_EQ(j["processes"]["controller"]["exit_code"], 0);
}

TEST_F(SupervisionTest, PublishedSamplesBecomeTheTables) {
  const Result r = Run(Session("lockstep", {"--stand-in-publish"},
                               {"--stand-in-publish", "--stand-in-duration", "0.5"}),
                       {"--quiet"});
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream csv(dir_ / "out" / "samples.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "t,x,y,phi,xw,yw,l,v,w,w_rw,w_lw,e1,e2,e3,s1,s2,tau_r,tau_l,ldot,v_weld");
  std::vector<std::string> lines;
  for (std::string l; std::getline(csv, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 51U);  // seq 0..50 for 0.5 s
  // Row 10: t = 0.1, x = 0.1 + 1e-4 * 10, s1 = 5, s2 = -10 (stand_in.cpp).
  EXPECT_EQ(lines[10].rfind("0.1,0.101,0.2,", 0), 0U) << lines[10];
  EXPECT_NE(lines[10].find(",5,-10,0.1,-0.1,0,0.0075"), std::string::npos) << lines[10];
  const auto j = Summary();
  EXPECT_EQ(j["dds"]["ground_truth_received"], 51);
  EXPECT_EQ(j["dds"]["ground_truth_missing"], 0);
  EXPECT_EQ(j["dds"]["controller_state_missing"], 0);
  EXPECT_EQ(j["dds"]["controller_state_received"], 51);
  EXPECT_EQ(j["dds"]["deadline_misses"], 4);  // 2 from each stats file
  EXPECT_EQ(j["dds"]["late_commands"], 3);
  EXPECT_EQ(j["dds"]["safe_state_entries"], 2);
  EXPECT_EQ(j["processes"]["plant"]["stats"]["process"], "plant");
  EXPECT_EQ(j["session"]["pacing"], "lockstep");
  EXPECT_EQ(j["runner"]["kind"], "dds-session");
  EXPECT_TRUE(j.contains("final_error"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "session.yaml"));
}

TEST_F(SupervisionTest, MissingGroundTruthFailsALockstepRunButWritesTheFiles) {
  const Result r = Run(
      Session("lockstep", {"--stand-in-publish", "--stand-in-skip", "7"}, {"--stand-in-publish"}),
      {"--quiet"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find("1 of 51 ground-truth samples missing (seq 7)"), std::string::npos) << r.err;
  EXPECT_EQ(Summary()["dds"]["ground_truth_missing"], 1);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "samples.csv"));
}

}  // namespace
