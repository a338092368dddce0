// The supervisor with a manual clock and fake children: how a run ends (the plant finished, a
// child failed, the watchdog, an interruption), the messages naming the process and its log
// tail, SIGTERM then SIGKILL after the grace. The expected texts are launcher/README.md's.

#include "wmr/launcher/supervisor.hpp"

#include <gtest/gtest.h>
#include <signal.h>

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
  };
  explicit FakeHost(std::size_t n) : children(n) {}

  int Start(std::size_t i, const PlannedProcess& p) override {
    if (p.name == fail_to_start) throw std::runtime_error("cannot start " + p.name + ": ENOENT");
    children.at(i).started = true;
    started_order.push_back(p.name);
    return 100 + static_cast<int>(i);
  }
  std::optional<app::ExitStatus> Poll(std::size_t i) override { return children.at(i).status; }
  void Signal(std::size_t i, int signal) override {
    Child& c = children.at(i);
    c.signals.push_back(signal);
    if (signal == SIGKILL || (signal == SIGTERM && !c.ignores_sigterm)) {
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

}  // namespace
}  // namespace wmr::launcher
