// The supervisor with a manual clock and fake children: how a run ends (the plant finished, a
// child failed, the watchdog, an interruption), the messages naming the process and its log
// tail, SIGTERM then SIGKILL after the grace. The expected texts are launcher/README.md's.

#include "wmr/launcher/supervisor.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace wmr::launcher {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = Supervisor::Clock;

const fs::path kOut = "/tmp/wmr-supervisor-out";

// Children that do what the test says: end when told, obey or ignore SIGTERM.
class FakeHost final : public ProcessHost {
 public:
  struct Child {
    bool started{false};
    std::optional<app::ExitStatus> status;
    std::vector<int> signals;
    bool ignores_sigterm{false};
    std::vector<std::string> log;
    int stopped_by{0};
  };
  explicit FakeHost(std::size_t n) : children(n) {}

  int Start(std::size_t i, const PlannedProcess& p) override {
    if (p.name == fail_to_start) throw std::runtime_error("cannot start " + p.name + ": ENOENT");
    Child& c = children.at(i);
    c.started = true;
    c.status.reset();  // a restart is a new child
    c.stopped_by = 0;
    started_order.push_back(p.name);
    started.push_back(p);
    return 100 + static_cast<int>(i) + 10 * static_cast<int>(p.attempt);
  }
  std::optional<app::ExitStatus> Poll(std::size_t i) override { return children.at(i).status; }
  int StoppedBy(std::size_t i) override { return children.at(i).stopped_by; }
  void Signal(std::size_t i, int signal) override {
    Child& c = children.at(i);
    c.signals.push_back(signal);
    if (signal == SIGCONT) c.stopped_by = 0;
    // A stopped child acts on SIGTERM only once continued; SIGKILL always.
    if (signal == SIGKILL || (signal == SIGTERM && !c.ignores_sigterm && c.stopped_by == 0)) {
      c.status = app::ExitStatus{true, signal};
    }
  }
  bool Exists(const fs::path& path) override { return existing.count(path) > 0; }
  std::vector<std::string> LogTail(std::size_t i, std::size_t n) override {
    const auto& log = children.at(i).log;
    return {log.end() - static_cast<std::ptrdiff_t>(std::min(n, log.size())), log.end()};
  }
  void Exit(std::size_t i, int code) { children.at(i).status = app::ExitStatus{false, code}; }

  std::vector<Child> children;
  std::set<fs::path> existing;
  std::string fail_to_start;
  std::vector<std::string> started_order;
  std::vector<PlannedProcess> started;  // what Start was given, in order
};

ExecutableLookup Lookup() {
  return
      [](std::string_view name, std::vector<fs::path>*) { return fs::path("/opt/wmr/bin") / name; };
}

Plan PlanOf(Session session, double duration_s) {
  return MakePlan(session, {kOut, "/etc/wmr/loopback.xml", duration_s,
                            static_cast<std::uint64_t>(duration_s * 100), Lookup()});
}

// paper-controllable-sat-lockstep.yaml without its recorder: controller (0), plant (1).
Plan SilPlan() {
  Session s =
      LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/paper-controllable-sat-lockstep.yaml");
  s.recorder_enabled = false;
  return PlanOf(s, 140);
}

// SilPlan with the controller restarted on failure: at most `max`, back-off 0.5 s doubling to 5 s.
Plan RestartingPlan(std::uint32_t max = 2) {
  Session s =
      LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/paper-controllable-sat-lockstep.yaml");
  s.recorder_enabled = false;
  s.controller.restart = {RestartPolicy::When::kOnFailure, max, 0.5, 5.0};
  return PlanOf(s, 140);
}

class SupervisorTest : public ::testing::Test {
 protected:
  void Make(const Plan& plan) {
    plan_ = plan;
    host_ = std::make_unique<FakeHost>(plan_.processes.size());
    sup_ = std::make_unique<Supervisor>(
        plan_, *host_, t0_, [this](const std::string& l) { said_.push_back(l); }, false);
  }
  bool PollAt(Clock::duration since_start) { return sup_->Poll(t0_ + since_start); }
  bool Said(const std::string& text) const {
    for (const auto& l : said_) {
      if (l.find(text) != std::string::npos) return true;
    }
    return false;
  }
  std::string AllSaid() const {
    std::string all;
    for (const auto& l : said_) all += l + "\n";
    return all;
  }

  Clock::time_point t0_{Clock::time_point{} + 1000s};
  Plan plan_;
  std::unique_ptr<FakeHost> host_;
  std::unique_ptr<Supervisor> sup_;
  std::vector<std::string> said_;
};

TEST_F(SupervisorTest, PlantFinishedStopsTheOthers) {
  Make(SilPlan());
  EXPECT_FALSE(PollAt(0s));
  // The controller first: the plant waits for it.
  EXPECT_EQ(host_->started_order, (std::vector<std::string>{"controller", "plant"}));
  EXPECT_TRUE(Said("started controller (pid 100): /opt/wmr/bin/wmr-controller --scenario "))
      << AllSaid();
  EXPECT_FALSE(PollAt(5s));
  EXPECT_TRUE(host_->children[0].signals.empty());
  host_->Exit(1, 0);
  PollAt(6s);
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
  EXPECT_TRUE(sup_->failure().empty());
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_TRUE(host_->children[1].signals.empty());  // it had ended
  EXPECT_TRUE(PollAt(6s + 10ms));
  const auto& out = sup_->outcomes();
  EXPECT_EQ(out[0].status->Describe(), "signal SIGTERM");
  EXPECT_FALSE(out[0].killed_after_grace);
  EXPECT_TRUE(out[1].status->ok());
  EXPECT_EQ(ToString(sup_->end()), "plant-finished");
}

TEST_F(SupervisorTest, ChildEndingEarlyFailsTheRunNamingIt) {
  Make(SilPlan());
  PollAt(0s);
  host_->children[0].log = {"a", "b", "c", "d", "e", "f", "controller: fatal"};
  host_->Exit(0, 1);
  PollAt(2s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_EQ(sup_->failure(),
            "controller (/opt/wmr/bin/wmr-controller) ended before the plant finished: exit code 1 "
            "(error); last lines of " +
                (kOut / "controller.log").string() +
                ":\n    c\n    d\n    e\n    f\n    controller: fatal");
  EXPECT_TRUE(Said("ended before the plant finished: exit code 1 (error)"));
  EXPECT_EQ(host_->children[1].signals, (std::vector<int>{SIGTERM}));
  EXPECT_TRUE(PollAt(2s + 10ms));
  EXPECT_EQ(ToString(sup_->end()), "process-failed");
}

TEST_F(SupervisorTest, DeathWithoutRestartIsAFaultThatEndsTheSession) {
  Make(SilPlan());
  PollAt(0s);
  PollAt(4100ms);  // seen running
  sup_->SetPlantCycle(412);
  host_->children[0].status = app::ExitStatus{true, SIGKILL};
  PollAt(4130ms);
  ASSERT_EQ(sup_->faults().size(), 1u);
  const Fault& f = sup_->faults()[0];
  EXPECT_EQ(f.kind, Fault::Kind::kDied);
  EXPECT_EQ(f.process, 0u);
  EXPECT_EQ(f.pid, 100);
  EXPECT_EQ(f.status.Describe(), "signal SIGKILL");
  EXPECT_DOUBLE_EQ(f.session_s, 4.13);
  EXPECT_EQ(f.at, t0_ + 4130ms);
  EXPECT_EQ(f.since, t0_ + 4100ms);  // it died in between
  EXPECT_EQ(f.plant_cycle, std::optional<std::uint64_t>(412));
  EXPECT_EQ(f.action, Fault::Action::kEndedSession);
  EXPECT_EQ(f.detail, "stopped every process: restart: never");
  EXPECT_EQ(f.running, (std::vector<std::size_t>{1}));  // the plant was running
  EXPECT_EQ(f.log, kOut / "controller.log");
  EXPECT_TRUE(
      Said("controller (/opt/wmr/bin/wmr-controller) ended before the plant finished: "
           "signal SIGKILL"))
      << AllSaid();
  EXPECT_EQ(sup_->end(), End::kFailed);
}

TEST_F(SupervisorTest, OnFailureRestartsAfterTheBackoffUpToTheLimit) {
  Make(RestartingPlan(2));
  PollAt(0s);
  // Death 1 at 1 s: said at once, with the signal; restart 1 of 2 after 0.5 s.
  sup_->SetPlantCycle(100);
  host_->children[0].log = {"controller: serving"};
  host_->children[0].status = app::ExitStatus{true, SIGKILL};
  EXPECT_FALSE(PollAt(1s));
  ASSERT_EQ(sup_->faults().size(), 1u);
  EXPECT_EQ(sup_->faults()[0].action, Fault::Action::kRestarted);
  EXPECT_EQ(sup_->faults()[0].detail, "restart 1 of 2 after 0.5 s (restart: on-failure)");
  EXPECT_TRUE(
      Said("controller (pid 100, /opt/wmr/bin/wmr-controller) died at t=1.00 s (plant "
           "cycle 100): signal SIGKILL; restart 1 of 2 after 0.5 s (restart: on-failure); "
           "last lines of " +
           (kOut / "controller.log").string() + ":\n    controller: serving"))
      << AllSaid();
  EXPECT_TRUE(host_->children[1].signals.empty());  // the plant goes on
  PollAt(1499ms);
  EXPECT_EQ(host_->started.size(), 2u);  // not yet
  PollAt(1500ms);
  ASSERT_EQ(host_->started.size(), 3u);
  const PlannedProcess& again = host_->started[2];
  EXPECT_EQ(again.name, "controller");
  EXPECT_EQ(again.attempt, 1u);
  EXPECT_EQ(again.log, kOut / "controller.restart1.log");
  EXPECT_EQ(again.stats_file, kOut / "controller.restart1.stats.json");
  EXPECT_EQ(sup_->faults()[0].restarted_s, std::optional<double>(1.5));
  EXPECT_EQ(sup_->faults()[0].restarted_pid, 110);
  EXPECT_EQ(sup_->outcomes()[0].restarts, 1u);
  EXPECT_EQ(sup_->outcomes()[0].log, kOut / "controller.restart1.log");
  EXPECT_FALSE(sup_->outcomes()[0].status.has_value());
  EXPECT_TRUE(Said("restarted controller (pid 110, restart 1 of 2) at t=1.5 s; its log: " +
                   (kOut / "controller.restart1.log").string()))
      << AllSaid();
  // Death 2 (exit 1) at 3 s: the back-off doubles, 1 s.
  host_->Exit(0, 1);
  PollAt(3s);
  EXPECT_EQ(sup_->faults()[1].detail, "restart 2 of 2 after 1 s (restart: on-failure)");
  EXPECT_EQ(sup_->faults()[1].attempt, 1u);
  EXPECT_EQ(sup_->faults()[1].log, kOut / "controller.restart1.log");
  PollAt(3999ms);
  EXPECT_EQ(host_->started.size(), 3u);
  PollAt(4s);
  ASSERT_EQ(host_->started.size(), 4u);
  EXPECT_EQ(host_->started[3].log, kOut / "controller.restart2.log");
  // Death 3: max_restarts used up, the run fails and every process is stopped.
  host_->children[0].status = app::ExitStatus{true, SIGSEGV};
  PollAt(6s);
  ASSERT_EQ(sup_->faults().size(), 3u);
  EXPECT_EQ(sup_->faults()[2].action, Fault::Action::kEndedSession);
  EXPECT_EQ(sup_->faults()[2].detail, "stopped every process: max_restarts (2) used up");
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_NE(sup_->failure().find("controller (/opt/wmr/bin/wmr-controller) ended before the plant "
                                 "finished: signal SIGSEGV; restarted 2 times already "
                                 "(max_restarts 2)"),
            std::string::npos)
      << sup_->failure();
  EXPECT_EQ(host_->children[1].signals, (std::vector<int>{SIGTERM}));
  EXPECT_TRUE(PollAt(6s + 10ms));
}

TEST_F(SupervisorTest, CleanExitIsNotRestartedAndNotAFault) {
  Make(RestartingPlan());
  PollAt(0s);
  host_->Exit(0, 0);
  PollAt(1s);
  PollAt(10s);
  EXPECT_TRUE(sup_->faults().empty());
  EXPECT_EQ(host_->started.size(), 2u);
  host_->Exit(1, 0);
  EXPECT_TRUE(PollAt(11s));
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
}

TEST_F(SupervisorTest, ThePlantIsNeverRestarted) {
  Make(RestartingPlan());
  PollAt(0s);
  host_->children[1].status = app::ExitStatus{true, SIGKILL};
  PollAt(2s);
  ASSERT_EQ(sup_->faults().size(), 1u);
  EXPECT_EQ(sup_->faults()[0].process, 1u);
  EXPECT_EQ(sup_->faults()[0].action, Fault::Action::kEndedSession);
  EXPECT_EQ(sup_->faults()[0].detail,
            "stopped every process: the plant owns robot time and is never restarted, so the "
            "session ends");
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_TRUE(Said("plant (/opt/wmr/bin/wmr-plant) failed: signal SIGKILL")) << AllSaid();
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_EQ(host_->started.size(), 2u);
}

TEST_F(SupervisorTest, ARestartDueWhenTheSessionEndsIsCancelled) {
  Make(RestartingPlan());
  PollAt(0s);
  host_->Exit(0, 1);
  PollAt(1s);
  host_->Exit(1, 0);  // the plant finishes within the back-off
  PollAt(1200ms);
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
  EXPECT_EQ(sup_->faults()[0].action, Fault::Action::kRestartCancelled);
  EXPECT_EQ(sup_->faults()[0].detail,
            "restart 1 of 2 after 0.5 s (restart: on-failure), not done: the session ended first");
  EXPECT_TRUE(PollAt(2s));
  EXPECT_EQ(host_->started.size(), 2u);
}

TEST_F(SupervisorTest, AFailedRestartEndsTheRun) {
  Make(RestartingPlan());
  PollAt(0s);
  host_->Exit(0, 1);
  PollAt(1s);
  host_->fail_to_start = "controller";
  PollAt(1500ms);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_EQ(sup_->failure(), "controller: restart 1 failed: cannot start controller: ENOENT");
  EXPECT_EQ(sup_->faults()[0].action, Fault::Action::kEndedSession);
  EXPECT_EQ(host_->children[1].signals, (std::vector<int>{SIGTERM}));
}

TEST_F(SupervisorTest, AStoppedProcessIsReportedAndWaitedFor) {
  Make(RestartingPlan());
  PollAt(0s);
  sup_->SetPlantCycle(200);
  host_->children[0].stopped_by = SIGSTOP;
  PollAt(2s);
  ASSERT_EQ(sup_->faults().size(), 1u);
  const Fault& f = sup_->faults()[0];
  EXPECT_EQ(f.kind, Fault::Kind::kStopped);
  EXPECT_EQ(f.stop_signal, SIGSTOP);
  EXPECT_EQ(f.action, Fault::Action::kWaited);
  EXPECT_TRUE(
      Said("controller (pid 100) stopped by SIGSTOP at t=2.00 s (plant cycle 200); "
           "waited: a stopped process is not restarted (it may be continued)"))
      << AllSaid();
  PollAt(2500ms);
  EXPECT_EQ(sup_->faults().size(), 1u);  // one fault per stop
  EXPECT_TRUE(host_->children[0].signals.empty());
  host_->children[0].stopped_by = 0;
  PollAt(3010ms);
  EXPECT_EQ(sup_->faults()[0].continued_s, std::optional<double>(3.01));
  EXPECT_TRUE(Said("controller (pid 100) runs again, 1.01 s after it was seen stopped"))
      << AllSaid();
  // Stopped again when the plant finishes: SIGCONT, so it can act on the SIGTERM.
  host_->children[0].stopped_by = SIGSTOP;
  PollAt(4s);
  host_->Exit(1, 0);
  PollAt(5s);
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGCONT, SIGTERM}));
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
  EXPECT_EQ(sup_->faults().size(), 2u);
}

TEST_F(SupervisorTest, SigtermThenSigkillAfterTheGrace) {
  Make(SilPlan());
  PollAt(0s);
  host_->children[0].ignores_sigterm = true;
  host_->Exit(1, 0);
  PollAt(10s);
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_FALSE(PollAt(10s + 2999ms));  // within the 3 s grace: still waiting
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_FALSE(Said("killed"));
  PollAt(13s);
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM, SIGKILL}));
  EXPECT_TRUE(Said("controller did not stop within 3 s of SIGTERM: killed (SIGKILL)")) << AllSaid();
  EXPECT_TRUE(PollAt(13s + 10ms));
  EXPECT_TRUE(sup_->outcomes()[0].killed_after_grace);
  EXPECT_EQ(sup_->outcomes()[0].status->Describe(), "signal SIGKILL");
  EXPECT_FALSE(sup_->outcomes()[1].killed_after_grace);
  EXPECT_EQ(sup_->end(), End::kPlantFinished);  // a hung controller does not change the end
}

TEST_F(SupervisorTest, Watchdog) {
  Make(SilPlan());
  host_->children[1].log = {"plant: waiting"};
  // README: startup_timeout_s + duration_s x 2 + 30 = 10 + 280 + 30 = 320 s (lockstep).
  PollAt(0s);
  EXPECT_FALSE(PollAt(319s));
  EXPECT_TRUE(host_->children[0].signals.empty());
  PollAt(320s);
  EXPECT_EQ(sup_->end(), End::kWatchdog);
  EXPECT_EQ(sup_->failure(),
            "watchdog: the session ran past its wall-clock bound of 320 s (startup_timeout_s + "
            "duration_s x 2 + 30, or watchdog_s): stopping every process\n  controller still "
            "running; last lines of " +
                (kOut / "controller.log").string() +
                ": (empty)\n  plant still running; last lines of " + (kOut / "plant.log").string() +
                ":\n    plant: waiting");
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_EQ(host_->children[1].signals, (std::vector<int>{SIGTERM}));
  EXPECT_TRUE(PollAt(320s + 10ms));
}

TEST_F(SupervisorTest, Interrupted) {
  Make(SilPlan());
  PollAt(0s);
  sup_->Interrupt(SIGINT);
  PollAt(1s);
  EXPECT_EQ(sup_->end(), End::kInterrupted);
  EXPECT_EQ(sup_->failure(), "interrupted by SIGINT: stopping every process");
  EXPECT_TRUE(PollAt(1s + 10ms));
}

TEST_F(SupervisorTest, ControllerNonePlantGivesUp) {
  Session s =
      LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/paper-controllable-sat-lockstep.yaml");
  s.recorder_enabled = false;
  s.controller.kind = "none";
  Make(PlanOf(s, 140));
  PollAt(0s);
  host_->Exit(0, 3);
  PollAt(10s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_EQ(sup_->failure(),
            "plant (/opt/wmr/bin/wmr-plant) failed: exit code 3 (a peer never appeared within the "
            "startup timeout); the controller is kind: none, so nothing answered wmr/sensor; "
            "last lines of " +
                (kOut / "plant.log").string() + ": (empty)");
}

TEST_F(SupervisorTest, PlantExitingNonZeroFails) {
  Make(SilPlan());
  PollAt(0s);
  host_->Exit(1, 4);
  PollAt(1s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_TRUE(
      Said("plant (/opt/wmr/bin/wmr-plant) failed: exit code 4 (a peer was lost during "
           "the run)"))
      << AllSaid();
}

TEST_F(SupervisorTest, SerialEmulatorPortBeforeTheBridge) {
  // hil-robot-emulated.yaml: controller (0), plant.board (1) makes DIR/plant.pty, plant.bridge (2).
  Make(PlanOf(LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/hil-robot-emulated.yaml"), 20));
  PollAt(0s);
  EXPECT_EQ(host_->started_order, (std::vector<std::string>{"controller", "plant.board"}));
  PollAt(500ms);
  EXPECT_EQ(host_->started_order.size(), 2u);
  host_->existing.insert(kOut / "plant.pty");
  PollAt(600ms);
  EXPECT_EQ(host_->started_order,
            (std::vector<std::string>{"controller", "plant.board", "plant.bridge"}));
  EXPECT_TRUE(Said("plant.board: " + (kOut / "plant.pty").string() +
                   " is there; starting the next process"));
  // The emulator ends the session; the bridge is then stopped.
  host_->Exit(1, 0);
  PollAt(30s);
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
  EXPECT_EQ(host_->children[2].signals, (std::vector<int>{SIGTERM}));
}

TEST_F(SupervisorTest, SerialEmulatorWithoutPortFails) {
  Make(PlanOf(LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/hil-robot-emulated.yaml"), 20));
  PollAt(0s);
  EXPECT_FALSE(PollAt(9999ms));  // startup_timeout_s: 10
  EXPECT_EQ(host_->started_order.size(), 2u);
  PollAt(10s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_EQ(sup_->failure(), "plant.board (/opt/wmr/bin/wmr-board-sim) did not create " +
                                 (kOut / "plant.pty").string() +
                                 " within 10 s (startup_timeout_s); last lines of " +
                                 (kOut / "plant.board.log").string() + ": (empty)");
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_EQ(host_->children[1].signals, (std::vector<int>{SIGTERM}));
  EXPECT_FALSE(host_->children[2].started);
  EXPECT_TRUE(PollAt(10s + 10ms));
  EXPECT_FALSE(sup_->outcomes()[2].started);
}

TEST_F(SupervisorTest, SerialEmulatorEndingBeforeItsPortFails) {
  Make(PlanOf(LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/hil-robot-emulated.yaml"), 20));
  PollAt(0s);
  host_->Exit(1, 3);
  PollAt(2s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_TRUE(Said("did not create " + (kOut / "plant.pty").string() +
                   " within 10 s (startup_timeout_s): it ended with exit code 3 (a peer never "
                   "appeared within the startup timeout)"))
      << AllSaid();
}

TEST_F(SupervisorTest, StartFailureStopsWhatStarted) {
  Make(SilPlan());
  host_->fail_to_start = "plant";
  PollAt(0s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_EQ(sup_->failure(), "cannot start plant: ENOENT");
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_TRUE(PollAt(10ms));
  EXPECT_FALSE(sup_->outcomes()[1].started);
}

TEST_F(SupervisorTest, QuietSaysFailuresOnly) {
  plan_ = SilPlan();
  host_ = std::make_unique<FakeHost>(plan_.processes.size());
  sup_ = std::make_unique<Supervisor>(
      plan_, *host_, t0_, [this](const std::string& l) { said_.push_back(l); }, true);
  PollAt(0s);
  EXPECT_TRUE(said_.empty()) << AllSaid();
  host_->Exit(0, 2);
  PollAt(1s);
  ASSERT_EQ(said_.size(), 1u);
  EXPECT_NE(said_[0].find("exit code 2 (bad configuration or usage)"), std::string::npos);
}

// A fleet of two robots (sessions/fleet-3-lockstep.yaml's first two, no recorder): controllers
// 0, 1, plants 2, 3. The run ends when both plants have finished, not at the first.
TEST_F(SupervisorTest, FleetEndsWhenEveryPlantHasFinished) {
  Session s = LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/fleet-3-lockstep.yaml");
  s.recorder_enabled = false;
  s.robots.resize(2);
  PlanInputs in{kOut, "/etc/wmr/loopback.xml", 30, 3000, Lookup()};
  in.robots = {{30, 3000}, {20, 2000}};
  Make(MakePlan(s, in));
  PollAt(0s);
  EXPECT_EQ(host_->started_order,
            (std::vector<std::string>{"robot-1/controller", "robot-2/controller", "robot-1/plant",
                                      "robot-2/plant"}));
  host_->Exit(3, 0);  // robot 2's shorter run is done
  EXPECT_FALSE(PollAt(2s));
  EXPECT_TRUE(sup_->faults().empty());
  for (std::size_t i : {0, 1, 2}) EXPECT_TRUE(host_->children[i].signals.empty()) << i;
  host_->Exit(2, 0);
  PollAt(3s);
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
  EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
  EXPECT_EQ(host_->children[1].signals, (std::vector<int>{SIGTERM}));
  EXPECT_TRUE(PollAt(3s + 10ms));
}

// One robot's plant failing ends the whole fleet's run, naming it.
TEST_F(SupervisorTest, FleetPlantFailureEndsTheRun) {
  Session s = LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/fleet-3-lockstep.yaml");
  s.recorder_enabled = false;
  PlanInputs in{kOut, "/etc/wmr/loopback.xml", 30, 3000, Lookup()};
  in.robots = {{30, 3000}, {30, 3000}, {30, 3000}};
  Make(MakePlan(s, in));
  PollAt(0s);
  host_->Exit(4, 4);  // robot-2/plant: a peer lost
  PollAt(1s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_EQ(sup_->failure().rfind("robot-2/plant (/opt/wmr/bin/wmr-plant) failed: exit code 4", 0),
            0u)
      << sup_->failure();
  ASSERT_EQ(sup_->faults().size(), 1u);
  EXPECT_EQ(sup_->faults()[0].process, 4u);
}

// What wmr/health says of the external components, as the test sets it.
class FakeMonitor final : public ExternalMonitor {
 public:
  ExternalStatus Status(const std::string& health_name) override {
    asked.insert(health_name);
    const auto it = states.find(health_name);
    return it == states.end() ? ExternalStatus{} : it->second;
  }
  std::map<std::string, ExternalStatus> states;
  std::set<std::string> asked;
};

// SilPlan with the controller of kind external: controller (0, not started), plant (1).
Plan ExternalControllerPlan() {
  Session s =
      LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/paper-controllable-sat-lockstep.yaml");
  s.recorder_enabled = false;
  s.controller.kind = "external";
  s.domain_id = 67;
  return PlanOf(s, 140);
}

TEST_F(SupervisorTest, ExternalIsWaitedForThenThePlantStarts) {
  Make(ExternalControllerPlan());
  FakeMonitor monitor;
  sup_->WatchExternal(&monitor);
  EXPECT_FALSE(PollAt(0s));
  EXPECT_TRUE(host_->started_order.empty());  // nothing started for it, the plant waits
  EXPECT_TRUE(Said("waiting for controller (kind external, wmr/health 'wmr-controller')"))
      << AllSaid();
  PollAt(3s);
  EXPECT_TRUE(host_->started_order.empty());
  monitor.states["wmr-controller"] = {ExternalStatus::State::kAlive, ""};
  PollAt(4s);
  EXPECT_EQ(host_->started_order, (std::vector<std::string>{"plant"}));
  EXPECT_TRUE(Said("its health is there after 4 s; starting the next process")) << AllSaid();
  PollAt(20s);
  host_->Exit(1, 0);
  PollAt(21s);
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
  EXPECT_TRUE(PollAt(21s + 10ms));  // done: the external one is not ours to stop
  EXPECT_TRUE(host_->children[0].signals.empty());
  EXPECT_FALSE(sup_->outcomes()[0].status.has_value());  // still alive
  ASSERT_TRUE(sup_->outcomes()[0].external_seen_s.has_value());
  EXPECT_EQ(*sup_->outcomes()[0].external_seen_s, 4.0);
  EXPECT_EQ(sup_->outcomes()[0].external.state, ExternalStatus::State::kAlive);
  EXPECT_TRUE(sup_->faults().empty());
}

TEST_F(SupervisorTest, ExternalNeverSeenFailsAfterTheStartupTimeout) {
  Make(ExternalControllerPlan());
  FakeMonitor monitor;
  sup_->WatchExternal(&monitor);
  PollAt(0s);
  EXPECT_FALSE(PollAt(9s));
  PollAt(10s);  // startup_timeout_s: 10
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_TRUE(host_->started_order.empty());
  EXPECT_EQ(sup_->failure().rfind(
                "controller (kind external, wmr/health 'wmr-controller') never appeared: no "
                "wmr/health sample with process 'wmr-controller' and robot_id 1 on domain 67 "
                "within 10 s (startup_timeout_s).",
                0),
            0u)
      << sup_->failure();
  EXPECT_TRUE(PollAt(10s + 10ms));
  EXPECT_EQ(sup_->outcomes()[0].status->code, 3);
}

// A lost external component is a fault like a dead local one: it ends the session.
TEST_F(SupervisorTest, ExternalLostIsAFaultThatEndsTheSession) {
  Make(ExternalControllerPlan());
  FakeMonitor monitor;
  monitor.states["wmr-controller"] = {ExternalStatus::State::kAlive, ""};
  sup_->WatchExternal(&monitor);
  PollAt(0s);    // waits for its health from now on
  PollAt(10ms);  // seen: the plant starts
  EXPECT_EQ(host_->started_order, (std::vector<std::string>{"plant"}));
  sup_->SetPlantCycle(512);
  PollAt(5s);
  monitor.states["wmr-controller"] = {ExternalStatus::State::kLost,
                                      "its wmr/health writer's liveliness was lost"};
  PollAt(6s);
  EXPECT_EQ(sup_->end(), End::kFailed);
  EXPECT_EQ(sup_->failure(),
            "controller (kind external, wmr/health 'wmr-controller') was lost before the plant "
            "finished at t=6.00 s (plant cycle 512): its wmr/health writer's liveliness was lost; "
            "no log here: kind external runs on its own host (see its log there)");
  ASSERT_EQ(sup_->faults().size(), 1u);
  const Fault& f = sup_->faults()[0];
  EXPECT_EQ(f.kind, Fault::Kind::kDied);
  EXPECT_EQ(f.status.code, 4);  // a peer was lost
  EXPECT_EQ(f.action, Fault::Action::kEndedSession);
  EXPECT_EQ(f.detail, "stopped every process: kind external is not restarted by the launcher");
  EXPECT_EQ(host_->children[1].signals, (std::vector<int>{SIGTERM}));
  EXPECT_TRUE(PollAt(6s + 10ms));
}

TEST_F(SupervisorTest, ExternalStoppingCleanlyIsNotAFault) {
  Make(ExternalControllerPlan());
  FakeMonitor monitor;
  monitor.states["wmr-controller"] = {ExternalStatus::State::kAlive, ""};
  sup_->WatchExternal(&monitor);
  PollAt(0s);
  monitor.states["wmr-controller"] = {ExternalStatus::State::kStopped, "stopped by signal"};
  PollAt(1s);
  EXPECT_TRUE(sup_->faults().empty());
  EXPECT_FALSE(sup_->done());
  monitor.states["wmr-controller"] = {ExternalStatus::State::kFailed, "later"};
  host_->Exit(1, 0);
  PollAt(2s);
  EXPECT_EQ(sup_->end(), End::kPlantFinished);
  EXPECT_TRUE(sup_->outcomes()[0].status->ok());  // its first word stands
}

// An external plant ends the session by its STOPPING health, fails it by FAULT.
TEST_F(SupervisorTest, ExternalPlantEndsTheSession) {
  for (const auto state : {ExternalStatus::State::kStopped, ExternalStatus::State::kFailed}) {
    Session s =
        LoadSession(fs::path(WMR_SOURCE_DIR) / "sessions/paper-controllable-sat-lockstep.yaml");
    s.recorder_enabled = false;
    s.plant.kind = "external";
    Make(PlanOf(s, 140));
    FakeMonitor monitor;
    monitor.states["wmr-plant"] = {ExternalStatus::State::kAlive, ""};
    sup_->WatchExternal(&monitor);
    PollAt(0s);
    EXPECT_EQ(host_->started_order, (std::vector<std::string>{"controller"}));
    monitor.states["wmr-plant"] = {state, "plant detail"};
    PollAt(3s);
    EXPECT_EQ(sup_->end(),
              state == ExternalStatus::State::kStopped ? End::kPlantFinished : End::kFailed);
    EXPECT_EQ(host_->children[0].signals, (std::vector<int>{SIGTERM}));
    EXPECT_TRUE(PollAt(3s + 10ms));
  }
}

}  // namespace
}  // namespace wmr::launcher
