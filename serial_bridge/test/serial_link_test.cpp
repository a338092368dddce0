// SerialLink: the in-memory fake, the reconnect backoff, and the Asio link on a real pty.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "wmr/serial/asio_serial_link.hpp"
#include "wmr/serial/baud_rate.hpp"
#include "wmr/serial/codec.h"
#include "wmr/serial/fake_serial_link.hpp"
#include "wmr/serial/stream_decoder.h"

namespace wmr::serial {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

std::vector<std::uint8_t> HeartbeatFrame(std::uint8_t seq) {
  Message m;
  m.seq = seq;
  m.payload = Heartbeat{.cycle = 7, .status = 0, .faults = 0};
  return Encode(m);
}

TEST(FakeSerialLink, CarriesFramesBothWays) {
  FakeLinkPair p = MakeFakeLinkPair();
  ASSERT_FALSE(p.host->Open());
  ASSERT_FALSE(p.board->Open());
  std::error_code ec;
  const auto frame = HeartbeatFrame(3);
  EXPECT_EQ(p.host->Write(frame, ec), frame.size());
  EXPECT_FALSE(ec);
  std::uint8_t buf[64];
  const std::size_t n = p.board->Read(buf, milliseconds(100), ec);
  ASSERT_EQ(n, frame.size());
  StreamDecoder d;
  const auto msgs = d.Push(std::span<const std::uint8_t>(buf, n));
  ASSERT_EQ(msgs.size(), 1u);
  EXPECT_EQ(msgs[0].seq, 3);
  // Nothing the other way: the read times out with no error.
  EXPECT_EQ(p.host->Read(buf, milliseconds(5), ec), 0u);
  EXPECT_FALSE(ec);
}

TEST(FakeSerialLink, WakeEndsARead) {
  FakeLinkPair p = MakeFakeLinkPair();
  ASSERT_FALSE(p.host->Open());
  std::thread waker([&] {
    std::this_thread::sleep_for(milliseconds(20));
    p.host->Wake();
  });
  std::uint8_t buf[8];
  std::error_code ec;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(p.host->Read(buf, std::chrono::seconds(10), ec), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(9));
  waker.join();
}

TEST(FakeSerialLink, UnplugDisconnectsAndServiceLinkReconnectsWithBackoff) {
  FakeLinkPair p = MakeFakeLinkPair();
  ReconnectBackoff backoff(milliseconds(100), milliseconds(400));
  bool reopened = false;
  std::error_code err;
  ASSERT_TRUE(ServiceLink(*p.host, backoff, nanoseconds(0), reopened, err));
  EXPECT_TRUE(reopened);
  p.host->Unplug();
  std::uint8_t buf[8];
  std::error_code ec;
  p.host->Read(buf, milliseconds(1), ec);
  EXPECT_TRUE(ec);
  EXPECT_EQ(p.host->state(), LinkState::kDisconnected);
  // Still unplugged: attempts at 0, then 100 ms, 300 ms (delays 100, 200, 400 capped).
  backoff.Reset(nanoseconds(0));
  EXPECT_FALSE(ServiceLink(*p.host, backoff, milliseconds(0), reopened, err));
  EXPECT_TRUE(err);
  EXPECT_FALSE(backoff.Due(milliseconds(99)));
  EXPECT_FALSE(ServiceLink(*p.host, backoff, milliseconds(100), reopened, err));
  EXPECT_FALSE(backoff.Due(milliseconds(299)));
  EXPECT_FALSE(ServiceLink(*p.host, backoff, milliseconds(300), reopened, err));
  EXPECT_EQ(backoff.delay(), milliseconds(400));
  EXPECT_FALSE(ServiceLink(*p.host, backoff, milliseconds(500), reopened, err));  // not due
  p.host->Plug();
  EXPECT_TRUE(ServiceLink(*p.host, backoff, milliseconds(700), reopened, err));
  EXPECT_TRUE(reopened);
  EXPECT_EQ(p.host->state(), LinkState::kOpen);
  EXPECT_EQ(backoff.delay(), milliseconds(100));
}

// A pty pair standing in for the board: the test holds the master.
struct TestPty {
  TestPty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    grantpt(master);
    unlockpt(master);
    path = ptsname(master);
    // Keep a slave fd open in raw mode so nothing is echoed before the link opens.
    slave = open(path.c_str(), O_RDWR | O_NOCTTY);
    termios t{};
    tcgetattr(slave, &t);
    cfmakeraw(&t);
    tcsetattr(slave, TCSANOW, &t);
  }
  ~TestPty() { CloseAll(); }
  void CloseAll() {
    if (slave >= 0) close(slave);
    if (master >= 0) close(master);
    slave = master = -1;
  }
  int master = -1;
  int slave = -1;
  std::string path;
};

TEST(AsioSerialLink, ReadsAndWritesAPtyInRawMode) {
  TestPty pty;
  AsioSerialLink link({.path = pty.path, .baud_rate = 115200});
  ASSERT_FALSE(link.Open());
  EXPECT_EQ(link.state(), LinkState::kOpen);
  // Board -> host: every byte value arrives unchanged (raw mode: no CR/LF mapping, no ^C).
  std::vector<std::uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i);
  ASSERT_EQ(write(pty.master, all.data(), all.size()), 256);
  std::vector<std::uint8_t> got;
  std::error_code ec;
  for (int i = 0; i < 50 && got.size() < 256; ++i) {
    std::uint8_t buf[300];
    const std::size_t n = link.Read(buf, milliseconds(20), ec);
    ASSERT_FALSE(ec) << ec.message();
    got.insert(got.end(), buf, buf + n);
  }
  EXPECT_EQ(got, all);
  // Host -> board, and no echo comes back.
  const auto frame = HeartbeatFrame(9);
  EXPECT_EQ(link.Write(frame, ec), frame.size());
  std::uint8_t rb[64];
  std::this_thread::sleep_for(milliseconds(20));
  const ssize_t n = read(pty.master, rb, sizeof rb);
  ASSERT_EQ(n, static_cast<ssize_t>(frame.size()));
  std::uint8_t buf[8];
  EXPECT_EQ(link.Read(buf, milliseconds(20), ec), 0u);
  EXPECT_FALSE(ec);
}

TEST(AsioSerialLink, WakeEndsARead) {
  TestPty pty;
  AsioSerialLink link({.path = pty.path, .baud_rate = 115200});
  ASSERT_FALSE(link.Open());
  std::thread waker([&] {
    std::this_thread::sleep_for(milliseconds(20));
    link.Wake();
  });
  std::uint8_t buf[8];
  std::error_code ec;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(link.Read(buf, std::chrono::seconds(10), ec), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(9));
  waker.join();
}

TEST(AsioSerialLink, DeviceVanishesAndAnotherComesBack) {
  const std::string link_path = testing::TempDir() + "/wmr_serial_link_test_port";
  auto point = [&](const std::string& target) {
    unlink(link_path.c_str());
    ASSERT_EQ(symlink(target.c_str(), link_path.c_str()), 0);
  };
  auto first = std::make_unique<TestPty>();
  point(first->path);
  AsioSerialLink link({.path = link_path, .baud_rate = 115200});
  ASSERT_FALSE(link.Open());
  first->CloseAll();  // the board (its pty) goes away
  std::uint8_t buf[8];
  std::error_code ec;
  for (int i = 0; i < 20 && !ec; ++i) link.Read(buf, milliseconds(10), ec);
  EXPECT_TRUE(ec);
  EXPECT_EQ(link.state(), LinkState::kDisconnected);
  EXPECT_TRUE(link.Open());  // the old slave is gone
  TestPty second;
  point(second.path);
  ReconnectBackoff backoff(milliseconds(1), milliseconds(1));
  bool reopened = false;
  std::error_code err;
  ASSERT_TRUE(ServiceLink(link, backoff, milliseconds(1000), reopened, err));
  EXPECT_TRUE(reopened);
  const auto frame = HeartbeatFrame(1);
  ASSERT_EQ(write(second.master, frame.data(), frame.size()), static_cast<ssize_t>(frame.size()));
  std::size_t n = 0;
  for (int i = 0; i < 20 && n == 0; ++i) n = link.Read(buf, milliseconds(20), ec);
  EXPECT_GT(n, 0u);
  unlink(link_path.c_str());
}

// The rate classes: Asio's termios B-rates are standard, anything else in range is custom
// (termios2), 0 and above 4 000 000 are refused with a message naming the value.
TEST(BaudRate, ClassifiesStandardCustomAndInvalidRates) {
  for (unsigned b : {9600u, 57600u, 115200u, 230400u, 460800u, 500000u, 921600u, 4000000u}) {
    EXPECT_EQ(ClassifyBaudRate(b), BaudRateKind::kStandard) << b;
    EXPECT_EQ(BaudRateProblem(b), "");
  }
  // 250 000: the firmware's SPBRG 4; 1 500 000 has a termios B-rate but no Asio mapping.
  for (unsigned b : {250000u, 113636u, 625000u, 1500000u, 2500000u, 1u, 3999999u}) {
    EXPECT_EQ(ClassifyBaudRate(b), BaudRateKind::kCustom) << b;
    EXPECT_EQ(BaudRateProblem(b), "");
  }
  for (unsigned b : {0u, 4000001u, 4294967295u}) {
    EXPECT_EQ(ClassifyBaudRate(b), BaudRateKind::kInvalid) << b;
    const std::string why = BaudRateProblem(b);
    EXPECT_NE(why.find("baud rate " + std::to_string(b) + " is out of range"), std::string::npos)
        << why;
    EXPECT_NE(why.find("1..4000000"), std::string::npos) << why;
  }
  EXPECT_STREQ(ToString(BaudRateKind::kStandard), "standard");
  EXPECT_STREQ(ToString(BaudRateKind::kCustom), "custom");
  EXPECT_STREQ(ToString(BaudRateKind::kInvalid), "invalid");
}

TEST(BaudRate, AppliedWithinTwoPercent) {
  EXPECT_TRUE(BaudRateApplied(250000, 250000));
  EXPECT_TRUE(BaudRateApplied(250000, 245000));  // -2 %
  EXPECT_TRUE(BaudRateApplied(250000, 255000));  // +2 %
  EXPECT_FALSE(BaudRateApplied(250000, 244999));
  EXPECT_FALSE(BaudRateApplied(250000, 255001));
  EXPECT_FALSE(BaudRateApplied(250000, 0));  // a driver that reports nothing
  EXPECT_FALSE(BaudRateApplied(0, 0));
}

TEST(BaudRate, ErrorsSayWhatFailedAndWhatToDo) {
  const std::error_code refused = make_error_code(BaudRateErrc::kCustomRateRefused);
  EXPECT_EQ(refused.category().name(), std::string("wmr-serial-baud"));
  EXPECT_NE(refused.message().find("refused a custom"), std::string::npos);
  EXPECT_NE(refused.message().find("termios2 BOTHER"), std::string::npos);
  EXPECT_NE(refused.message().find("use a standard rate"), std::string::npos);
  const std::error_code not_applied = make_error_code(BaudRateErrc::kCustomRateNotApplied);
  EXPECT_NE(not_applied.message().find("did not apply"), std::string::npos);
  EXPECT_NE(not_applied.message().find("2 %"), std::string::npos);
  EXPECT_NE(make_error_code(BaudRateErrc::kInvalidRate).message().find("1..4000000"),
            std::string::npos);
  EXPECT_NE(refused, not_applied);
}

// Not a terminal (a pipe): the ioctl fails and the errno comes back with the error.
TEST(BaudRate, ACustomRateOnANonTerminalIsRefusedWithItsErrno) {
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  unsigned applied = 1;
  int os_error = 0;
  EXPECT_EQ(ApplyCustomBaudRate(fds[1], 250000, applied, os_error),
            make_error_code(BaudRateErrc::kCustomRateRefused));
  EXPECT_EQ(os_error, ENOTTY);
  EXPECT_EQ(applied, 0u);
  EXPECT_FALSE(IsPseudoTerminal(fds[1]));
  EXPECT_EQ(ApplyCustomBaudRate(fds[1], 0, applied, os_error),
            make_error_code(BaudRateErrc::kInvalidRate));
  close(fds[0]);
  close(fds[1]);
}

// A pty stores any rate (and ignores it: no wire): 250 000 opens through termios2, the rate reads
// back on another fd of the same terminal, bytes pass both ways; reopened at 115200 the B-rate
// replaces BOTHER.
TEST(AsioSerialLink, OpensAPtyAtACustomRateAndBackAtAStandardOne) {
  TestPty pty;
  {
    AsioSerialLink link({.path = pty.path, .baud_rate = 250000});
    ASSERT_FALSE(link.Open()) << link.detail();
    EXPECT_EQ(link.state(), LinkState::kOpen);
    EXPECT_NE(link.detail().find("250000 baud (custom, termios2 BOTHER)"), std::string::npos)
        << link.detail();
    EXPECT_NE(link.detail().find("pseudo-terminal"), std::string::npos) << link.detail();
    EXPECT_TRUE(IsPseudoTerminal(pty.slave));
    unsigned baud = 0;
    int os_error = 0;
    ASSERT_FALSE(ReadBaudRate(pty.slave, baud, os_error)) << os_error;
    EXPECT_EQ(baud, 250000u);
    const auto frame = HeartbeatFrame(3);
    std::error_code ec;
    EXPECT_EQ(link.Write(frame, ec), frame.size());
    std::this_thread::sleep_for(milliseconds(20));
    std::uint8_t rb[64];
    EXPECT_EQ(read(pty.master, rb, sizeof rb), static_cast<ssize_t>(frame.size()));
    ASSERT_EQ(write(pty.master, frame.data(), frame.size()), static_cast<ssize_t>(frame.size()));
    std::vector<std::uint8_t> got;
    for (int i = 0; i < 50 && got.size() < frame.size(); ++i) {
      std::uint8_t buf[64];
      const std::size_t n = link.Read(buf, milliseconds(20), ec);
      ASSERT_FALSE(ec) << ec.message();
      got.insert(got.end(), buf, buf + n);
    }
    EXPECT_EQ(got, std::vector<std::uint8_t>(frame.begin(), frame.end()));
  }
  AsioSerialLink link({.path = pty.path, .baud_rate = 115200});
  ASSERT_FALSE(link.Open());
  EXPECT_NE(link.detail().find("115200 baud (standard)"), std::string::npos) << link.detail();
  unsigned baud = 0;
  int os_error = 0;
  ASSERT_FALSE(ReadBaudRate(pty.slave, baud, os_error));
  EXPECT_EQ(baud, 115200u);
}

TEST(AsioSerialLink, AnInvalidRateFailsTheOpenWithoutTouchingThePort) {
  TestPty pty;
  AsioSerialLink link({.path = pty.path, .baud_rate = 0});
  EXPECT_EQ(link.Open(), make_error_code(BaudRateErrc::kInvalidRate));
  EXPECT_EQ(link.state(), LinkState::kDisconnected);
  EXPECT_NE(link.detail().find("baud rate 0 is out of range"), std::string::npos) << link.detail();
}

}  // namespace
}  // namespace wmr::serial
