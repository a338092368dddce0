#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

#include "wmr/app/cli_checks.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/app/stop_signal.hpp"

namespace wmr::app {
namespace {

TEST(StopSignal, SigtermRequestsStopAndRunsTheCallback) {
  StopSignal stop;
  std::atomic<int> called{0};
  stop.OnStop([&] { ++called; });
  EXPECT_FALSE(stop.WaitFor(std::chrono::milliseconds(10)));
  kill(getpid(), SIGTERM);
  ASSERT_TRUE(stop.WaitFor(std::chrono::seconds(5)));
  EXPECT_EQ(stop.signal_number(), SIGTERM);
  EXPECT_EQ(called.load(), 1);
}

TEST(StopSignal, RequestWithoutSignal) {
  StopSignal stop;
  stop.Request();
  EXPECT_TRUE(stop.requested());
  EXPECT_EQ(stop.signal_number(), 0);
}

TEST(Log, ParsesLevels) {
  EXPECT_EQ(ParseLogLevel("warn"), LogLevel::kWarn);
  EXPECT_THROW(ParseLogLevel("loud"), std::invalid_argument);
}

// argv for CLI11 from strings (it wants char**).
struct Argv {
  explicit Argv(std::vector<std::string> a) : args(std::move(a)) {
    for (auto& x : args) ptrs.push_back(x.data());
  }
  int argc() const { return static_cast<int>(ptrs.size()); }
  char** argv() { return ptrs.data(); }
  std::vector<std::string> args;
  std::vector<char*> ptrs;
};

TEST(NodeCli, ParsesTheCommonOptionsIntoANodesOptions) {
  CLI::App app{"test"};
  NodeCli cli;
  cli.security_identity = "plant";  // the process's default identity
  AddNodeOptions(app, cli);
  Argv a({"node", "--scenario", "s.yaml", "--robot-id", "7", "--domain", "42", "--profiles",
          "p.xml", "--stats-file", "out.json", "--startup-timeout", "2.5", "--log-level", "warn",
          "--security", "/pki"});
  EXPECT_FALSE(ParseNodeCli(app, cli, a.argc(), a.argv(), "test", 2).has_value());
  struct {
    std::uint16_t robot_id = 0;
    struct {
      std::string profiles_file;
      std::uint32_t domain_id = 0;
      std::string security_dir;
      std::string security_identity;
    } dds;
    double startup_timeout_s = 0.0;
    std::string stats_file;
  } options;
  ApplyNodeCli(cli, options);
  EXPECT_EQ(options.robot_id, 7);
  EXPECT_EQ(options.dds.domain_id, 42u);
  EXPECT_EQ(options.dds.profiles_file, "p.xml");
  EXPECT_EQ(options.dds.security_dir, "/pki");
  EXPECT_EQ(options.dds.security_identity, "plant");
  EXPECT_EQ(options.startup_timeout_s, 2.5);
  EXPECT_EQ(options.stats_file, "out.json");
}

TEST(NodeCli, ABadOptionEndsWithTheBadConfigCodeAndHelpWithZero) {
  for (const auto& [args, code] : std::vector<std::pair<std::vector<std::string>, int>>{
           {{"node", "--scenario", "s.yaml", "--domain", "300"}, 2},  // domain > 232
           {{"node"}, 2},                                             // --scenario missing
           {{"node", "--help"}, 0}}) {
    CLI::App app{"test"};
    NodeCli cli;
    AddNodeOptions(app, cli);
    Argv a(args);
    const auto got = ParseNodeCli(app, cli, a.argc(), a.argv(), "test", 2);
    ASSERT_TRUE(got.has_value()) << args.back();
    EXPECT_EQ(*got, code) << args.back();
  }
}

// --robots and the one-robot options: exactly one of --scenario and --robots, no --robot-id with
// --robots, --robot-stats-file only with --robots.
TEST(NodeCli, RobotsOptionsAreCheckedTogether) {
  for (const auto& [args, want] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"node", "--scenario", "s.yaml"}, ""},
           {{"node", "--robots", "r.yaml", "--robot-stats-file", "robot-{id}.json"}, ""},
           {{"node"}, "not neither"},
           {{"node", "--scenario", "s.yaml", "--robots", "r.yaml"}, "not both"},
           {{"node", "--robots", "r.yaml", "--robot-id", "2"}, "--robot-id is for one robot"},
           {{"node", "--scenario", "s.yaml", "--robot-stats-file", "x"}, "is for --robots"}}) {
    CLI::App app{"test"};
    NodeCli cli;
    AddNodeOptions(app, cli);
    AddRobotsOptions(app, cli, "README.md", "--set then applies to every robot");
    Argv a(args);
    ASSERT_FALSE(ParseNodeCli(app, cli, a.argc(), a.argv(), "test", 2).has_value()) << args.back();
    const std::optional<std::string> error = RobotsOptionsError(app, cli);
    if (want.empty()) {
      EXPECT_FALSE(error.has_value()) << args.back() << ": " << error.value_or("");
    } else {
      ASSERT_TRUE(error.has_value()) << args.back();
      EXPECT_NE(error->find(want), std::string::npos) << *error;
    }
  }
}

// The error CLI11 gives for `--t VALUE` under `check`, or "" if it is accepted.
std::string CheckError(const CLI::Validator& check, const std::string& value) {
  CLI::App app;
  double t = 0.0;
  app.add_option("--t", t)->check(check);
  std::vector<std::string> args{"--t", value};
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(CliChecks, AFiniteNumberWithinTheBounds) {
  EXPECT_EQ(CheckError(PositiveUpTo(3600), "2.5"), "");
  EXPECT_EQ(CheckError(PositiveUpTo(3600), "3600"), "");
  EXPECT_EQ(CheckError(PositiveUpTo(3600), "+1e3"), "");
  EXPECT_EQ(CheckError(PositiveUpTo(3600), "0"), "--t: must be a number in (0, 3600], got '0'");
  EXPECT_EQ(CheckError(NonNegativeUpTo(60), "0"), "");
  EXPECT_EQ(CheckError(NonNegativeUpTo(60), "-0.5"),
            "--t: must be a number in [0, 60], got '-0.5'");
  EXPECT_EQ(CheckError(NumberIn(0.01, 60), "0.01"), "");
  EXPECT_EQ(CheckError(NumberIn(0.01, 60), "60.5"),
            "--t: must be a number in [0.01, 60], got '60.5'");
  // What CLI11's PositiveNumber and Range(double, double) let through: a later conversion to an
  // integer count of nanoseconds would be undefined behaviour.
  for (const char* bad : {"nan", "NaN", "-nan", "inf", "1e300", "1e400", "0x10", "1s", ""}) {
    EXPECT_EQ(CheckError(PositiveUpTo(3600), bad),
              "--t: must be a number in (0, 3600], got '" + std::string(bad) + "'")
        << bad;
  }
}

TEST(CliChecks, FiniteNumberReadsTheWholeText) {
  EXPECT_EQ(FiniteNumber(" 0.25 "), 0.25);
  EXPECT_EQ(FiniteNumber("-3"), -3.0);
  EXPECT_EQ(FiniteNumber("1e-3"), 1e-3);
  EXPECT_FALSE(FiniteNumber("1.5.2"));
  EXPECT_FALSE(FiniteNumber("+"));
  EXPECT_FALSE(FiniteNumber("++1"));
  EXPECT_FALSE(FiniteNumber("infinity"));
}

TEST(NodeCli, RunNodeTurnsAnExceptionIntoTheErrorCode) {
  EXPECT_EQ(RunNode([] { return 0; }, 1), 0);
  EXPECT_EQ(RunNode([]() -> int { throw std::runtime_error("no participant"); }, 1), 1);
}

}  // namespace
}  // namespace wmr::app
