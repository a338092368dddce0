// ChildProcess against real programs whose exit is known from POSIX and the shell: /bin/true
// exits 0, /bin/false 1, `sh -c 'exit 3'` 3, a shell that traps TERM survives SIGTERM.

#include "wmr/app/child_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "wmr/app/exit_code.hpp"

namespace wmr::app {
namespace {

using namespace std::chrono_literals;

std::filesystem::path TempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("wmr_child_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(ExitCodeTest, NumbersUsersSee) {
  // The numbers the processes' READMEs and the integration tests name.
  EXPECT_EQ(ToInt(ExitCode::kOk), 0);
  EXPECT_EQ(ToInt(ExitCode::kError), 1);
  EXPECT_EQ(ToInt(ExitCode::kBadInput), 2);
  EXPECT_EQ(ToInt(ExitCode::kMissingPeer), 3);
  EXPECT_EQ(ToInt(ExitCode::kPeerLost), 4);
  EXPECT_EQ(ToInt(ExitCode::kTeardownHung), 70);
  EXPECT_EQ(ToInt(ExitCode::kInterrupted), 130);
  EXPECT_STREQ(DescribeExit(3), "a peer never appeared within the startup timeout");
  EXPECT_STREQ(DescribeExit(2), "bad configuration or usage");
  EXPECT_EQ(DescribeExit(5), nullptr);
  EXPECT_EQ(DescribeExit(127), nullptr);
}

TEST(ChildProcessTest, TrueExitsZero) {
  ChildProcess c("true", {"/bin/true"});
  const auto st = c.Wait(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_TRUE(st->ok());
  EXPECT_EQ(st->Describe(), "exit code 0");
  EXPECT_FALSE(c.running());
}

TEST(ChildProcessTest, FalseExitsOne) {
  ChildProcess c("false", {"/bin/false"});
  const auto st = c.Wait(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_FALSE(st->signaled);
  EXPECT_EQ(st->code, 1);
  EXPECT_EQ(st->Describe(true), "exit code 1 (error)");
}

TEST(ChildProcessTest, ShellExitCodeAndOutputFile) {
  const auto log = TempFile("exit3.log");
  ChildOptions o;
  o.stdout_file = log;
  o.stderr_file = log;
  o.set_env = {{"WMR_CHILD_TEST", "hello"}};
  ChildProcess c("sh", {"/bin/sh", "-c", "echo out $WMR_CHILD_TEST; echo err >&2; exit 3"}, o);
  const auto st = c.Wait(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 3);
  EXPECT_EQ(st->ShellCode(), 3);
  EXPECT_EQ(st->Describe(true), "exit code 3 (a peer never appeared within the startup timeout)");
  const auto lines = TailLines(log, 5);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0], "out hello");
  EXPECT_EQ(lines[1], "err");
  std::filesystem::remove(log);
}

TEST(ChildProcessTest, UnsetEnvironment) {
  ::setenv("WMR_CHILD_TEST_GONE", "1", 1);
  ChildOptions o;
  o.unset_env = {"WMR_CHILD_TEST_GONE"};
  ChildProcess c("sh", {"/bin/sh", "-c", "test -z \"$WMR_CHILD_TEST_GONE\""}, o);
  const auto st = c.Wait(10s);
  ::unsetenv("WMR_CHILD_TEST_GONE");
  ASSERT_TRUE(st.has_value());
  EXPECT_TRUE(st->ok());
}

TEST(ChildProcessTest, ADieWithParentChildKnowsItsParent) {
  // WMR_PARENT_PID is this process's pid in a die_with_parent child (whatever this process has),
  // and absent otherwise: never inherited (this process has it set to 1234).
  ::setenv(kParentPidVariable, "1234", 1);
  const auto printed = [](bool die_with_parent) {
    const auto out = std::filesystem::temp_directory_path() /
                     ("wmr-child-parent-" + std::to_string(::getpid()) + ".txt");
    ChildOptions o;
    o.die_with_parent = die_with_parent;
    o.stdout_file = out;
    ChildProcess c("sh", {"/bin/sh", "-c", "printf %s \"${WMR_PARENT_PID:-none}\""}, o);
    const auto st = c.Wait(10s);
    EXPECT_TRUE(st.has_value() && st->ok());
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::filesystem::remove(out);
    return text;
  };
  EXPECT_EQ(printed(true), std::to_string(::getpid()));
  EXPECT_EQ(printed(false), "none");
  ::unsetenv(kParentPidVariable);
}

TEST(ChildProcessTest, ParentDiedRule) {
  EXPECT_FALSE(ParentDied(nullptr, 42));  // not started by a launcher
  EXPECT_FALSE(ParentDied("42", 42));     // the launcher is still the parent
  EXPECT_TRUE(ParentDied("42", 1));       // reparented to init
  EXPECT_TRUE(ParentDied("42", 977));     // reparented to a subreaper
  EXPECT_FALSE(ParentDied("", 1));        // unreadable values: not a launcher's child
  EXPECT_FALSE(ParentDied("42x", 1));
  EXPECT_FALSE(ParentDied("1", 7));
  EXPECT_FALSE(ParentDied("-5", 7));
  EXPECT_FALSE(ParentDied("99999999999999999999", 7));
  // This test binary was not started with die_with_parent: the waits are kept.
  if (std::getenv(kParentPidVariable) == nullptr) {
    EXPECT_FALSE(ParentDied());
    EXPECT_EQ(StopAckWait(std::chrono::milliseconds(700)), std::chrono::milliseconds(700));
  }
}

TEST(ChildProcessTest, SearchPath) {
  ChildOptions o;
  o.search_path = true;
  ChildProcess c("true", {"true"}, o);
  const auto st = c.Wait(10s);
  ASSERT_TRUE(st.has_value());
  EXPECT_TRUE(st->ok());
}

TEST(ChildProcessTest, SigtermEndsASleeper) {
  ChildProcess c("sleep", {"/bin/sleep", "30"});
  EXPECT_FALSE(c.Wait(50ms).has_value());
  const ExitStatus st = c.Stop(5s);
  EXPECT_TRUE(st.signaled);
  EXPECT_EQ(st.code, SIGTERM);
  EXPECT_EQ(st.Describe(), "signal SIGTERM");
  EXPECT_EQ(st.ShellCode(), 128 + SIGTERM);
  EXPECT_FALSE(c.killed_after_grace());
}

TEST(ChildProcessTest, IgnoringSigtermIsKilledAfterTheGrace) {
  const auto ready = TempFile("trap.ready");
  std::filesystem::remove(ready);
  // The shell ignores TERM and says so through a file, so the SIGTERM cannot arrive before the
  // trap is set; `sleep` in the background would get the signal too (same group): wait on it.
  ChildProcess c(
      "trap",
      {"/bin/sh", "-c", "trap '' TERM; : > " + ready.string() + "; while :; do sleep 0.05; done"});
  for (int i = 0; i < 400 && !std::filesystem::exists(ready); ++i) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(std::filesystem::exists(ready));
  const auto t0 = std::chrono::steady_clock::now();
  const ExitStatus st = c.Stop(300ms);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 300ms);  // it had the whole grace
  EXPECT_TRUE(c.killed_after_grace());
  EXPECT_TRUE(st.signaled);
  EXPECT_EQ(st.code, SIGKILL);
  EXPECT_EQ(SignalName(st.code), "SIGKILL");
  std::filesystem::remove(ready);
}

TEST(ChildProcessTest, MissingExecutableIsAClearError) {
  try {
    ChildProcess c("ghost", {"/nonexistent/wmr-ghost", "--flag"});
    FAIL() << "started a missing executable";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ghost"), std::string::npos) << what;
    EXPECT_NE(what.find("/nonexistent/wmr-ghost"), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
  ChildOptions o;
  o.search_path = true;
  EXPECT_THROW(ChildProcess("ghost", {"wmr-no-such-program-anywhere"}, o), std::runtime_error);
  EXPECT_THROW(ChildProcess("empty", {}), std::invalid_argument);
}

TEST(ChildProcessTest, UnwritableLogIsAClearError) {
  ChildOptions o;
  o.stdout_file = "/nonexistent/dir/x.log";
  EXPECT_THROW(ChildProcess("log", {"/bin/true"}, o), std::runtime_error);
}

TEST(ChildProcessTest, StopAllStopsEveryChild) {
  ChildProcess a("a", {"/bin/sleep", "30"});
  ChildProcess b("b", {"/bin/sleep", "30"});
  ChildProcess* both[] = {&a, &b};
  StopAll(both, 5s);
  ASSERT_TRUE(a.status().has_value());
  ASSERT_TRUE(b.status().has_value());
  EXPECT_EQ(a.status()->code, SIGTERM);
  EXPECT_EQ(b.status()->code, SIGTERM);
}

TEST(ChildProcessTest, StoppedAndContinuedAreSeen) {
  ChildProcess c("sleep", {"/bin/sleep", "30"});
  EXPECT_EQ(c.stopped_by(), 0);
  const auto until = [&c](auto done) {
    for (int i = 0; i < 400 && !done(); ++i) {
      c.Poll();
      std::this_thread::sleep_for(5ms);
    }
    return done();
  };
  ASSERT_EQ(::kill(c.pid(), SIGSTOP), 0);
  EXPECT_TRUE(until([&c] { return c.stopped_by() == SIGSTOP; }));
  EXPECT_TRUE(c.running());  // stopped is not ended
  ASSERT_EQ(::kill(c.pid(), SIGCONT), 0);
  EXPECT_TRUE(until([&c] { return c.stopped_by() == 0; }));
  EXPECT_TRUE(c.running());
  EXPECT_EQ(c.Stop(5s).code, SIGTERM);
  EXPECT_EQ(c.stopped_by(), 0);
}

// What became of a `sleep 30` that a parent started through ChildProcess, once that parent is
// SIGKILLed: the signal that ended it, or 0 if it was still running 1 s later (it is then killed;
// the kernel's SIGTERM comes at the parent's death, and `sleep` dies of it at once).
// A harness process (a child subreaper, so the orphan is reparented to it and can be waited for
// by pid) forks the parent, reads the sleeper's pid from it, kills it and watches the orphan.
int OrphanFate(bool die_with_parent) {
  const pid_t harness = ::fork();
  if (harness == 0) {
    ::prctl(PR_SET_CHILD_SUBREAPER, 1);
    int pid_pipe[2];
    if (::pipe(pid_pipe) != 0) ::_exit(200);
    const pid_t parent = ::fork();
    if (parent == 0) {
      ChildOptions o;
      o.die_with_parent = die_with_parent;
      ChildProcess sleeper("sleeper", {"/bin/sleep", "30"}, o);
      const pid_t pid = sleeper.pid();
      if (::write(pid_pipe[1], &pid, sizeof pid) != sizeof pid) ::_exit(201);
      for (;;) ::pause();
    }
    pid_t orphan = 0;
    if (::read(pid_pipe[0], &orphan, sizeof orphan) != sizeof orphan) ::_exit(202);
    ::kill(parent, SIGKILL);
    int st = 0;
    ::waitpid(parent, &st, 0);
    for (int i = 0; i < 100; ++i) {
      if (::waitpid(orphan, &st, WNOHANG) == orphan) {
        ::_exit(WIFSIGNALED(st) ? WTERMSIG(st) : 203);
      }
      ::usleep(10'000);
    }
    ::kill(orphan, SIGKILL);
    ::waitpid(orphan, &st, 0);
    ::_exit(0);
  }
  int st = 0;
  ::waitpid(harness, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(ChildProcessTest, DieWithParentEndsTheChildWhenTheParentIsKilled) {
  // Without the option the orphan outlives its killed parent (what the option is for).
  EXPECT_EQ(OrphanFate(false), 0);
  EXPECT_EQ(OrphanFate(true), SIGTERM);
}

TEST(TailLinesTest, LastLines) {
  const auto f = TempFile("tail.txt");
  std::ofstream(f) << "1\n2\n3\n4\n5\n6\n7\n";
  EXPECT_EQ(TailLines(f, 3), (std::vector<std::string>{"5", "6", "7"}));
  EXPECT_TRUE(TailLines(TempFile("absent"), 3).empty());
  std::filesystem::remove(f);
}

}  // namespace
}  // namespace wmr::app
