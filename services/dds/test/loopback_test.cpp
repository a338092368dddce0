// What a participant of the shipped profile exposes to the network: its QoS, the locators it
// announces in discovery, the sockets it opens, and the packets the host's other interfaces send.

#include <dirent.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "samples.hpp"
#include "test_support.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/participant_limit.hpp"

namespace wmr::dds {
namespace {

using namespace std::chrono_literals;
namespace fdds = eprosima::fastdds::dds;
namespace mt = wmr::msg::testing;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::LocatorList_t;

class LoopbackTest : public ::testing::Test {
 protected:
  void SetUp() override { testing::UseTransportEvenInProcess(); }
};

bool IsLoopbackV4(const Locator_t& l) {
  return l.kind == LOCATOR_KIND_UDPv4 && IPLocator::toIPv4string(l) == "127.0.0.1";
}

void ExpectAllLoopback(const LocatorList_t& list, const char* what) {
  for (const auto& l : list) EXPECT_TRUE(IsLoopbackV4(l)) << what << ": " << l;
}

TEST_F(LoopbackTest, ParticipantQosIsLoopbackOnly) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node node(factory);
  const fdds::DomainParticipantQos qos = node.participant().get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1U);
  const auto* udp = dynamic_cast<const eprosima::fastdds::rtps::UDPv4TransportDescriptor*>(
      qos.transport().user_transports.front().get());
  ASSERT_NE(udp, nullptr) << "the shipped profile's one transport is UDPv4";
  EXPECT_EQ(udp->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});

  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_FALSE(builtin.metatrafficUnicastLocatorList.empty());
  ExpectAllLoopback(builtin.metatrafficUnicastLocatorList, "metatraffic unicast");
  EXPECT_FALSE(builtin.initialPeersList.empty());
  ExpectAllLoopback(builtin.initialPeersList, "initial peers");
  ExpectAllLoopback(qos.wire_protocol().default_unicast_locator_list, "default unicast");
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
}

// Records the locators that remote participants announce in discovery (what others will send to).
class AnnouncedLocators : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(
      fdds::DomainParticipant*,
      eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      return;
    }
    std::lock_guard lock(mutex_);
    const auto& p = info.info;
    for (const auto& l : p.metatraffic_locators.unicast) unicast_.push_back(l);
    for (const auto& l : p.default_locators.unicast) unicast_.push_back(l);
    for (const auto& l : p.metatraffic_locators.multicast) multicast_.push_back(l);
    for (const auto& l : p.default_locators.multicast) multicast_.push_back(l);
    ++discovered_;
  }
  int discovered() const { return discovered_.load(); }
  std::vector<Locator_t> unicast() const {
    std::lock_guard lock(mutex_);
    return unicast_;
  }
  std::vector<Locator_t> multicast() const {
    std::lock_guard lock(mutex_);
    return multicast_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Locator_t> unicast_;
  std::vector<Locator_t> multicast_;
  std::atomic<int> discovered_{0};
};

// Catches a profile that announces the host's other addresses (measured: with Fast DDS's built-in
// transports the proxies carry 192.0.2.2). Its multicast half is weak: in 2.9.1 the proxy of a
// same-host participant came with no multicast locator even when that participant listened on
// 239.255.0.1, so multicast is caught by ParticipantQosIsLoopbackOnly and the socket test instead.
// The limit the launcher checks a session against (CheckParticipantLimit): the profile file's own
// maxInitialPeersRange, read here from the XML text rather than from Fast DDS.
TEST_F(LoopbackTest, ParticipantLimitIsTheProfilesInitialPeersRange) {
  ParticipantFactory factory(testing::IsolatedOptions());
  std::ifstream xml(factory.profiles().file);
  std::stringstream text;
  text << xml.rdbuf();
  const std::string body = text.str();
  const std::string tag = "<maxInitialPeersRange>";
  const std::size_t at = body.find(tag);
  ASSERT_NE(at, std::string::npos) << factory.profiles().file;
  const std::uint32_t in_file =
      static_cast<std::uint32_t>(std::stoul(body.substr(at + tag.size())));
  EXPECT_EQ(in_file, 32U);
  ASSERT_TRUE(ParticipantLimit(factory).has_value());
  EXPECT_EQ(*ParticipantLimit(factory), in_file);
}

TEST_F(LoopbackTest, AnnouncedLocatorsAreLoopbackOnly) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node observed(factory);
  // The observer is a bare participant of the same profile with a listener for discovery only
  // (StatusMask::none(): no QoS event can reach a participant listener).
  AnnouncedLocators listener;
  auto* dpf = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* observer = dpf->create_participant_with_profile(
      testing::TestDomainId(), std::string{msg::kParticipantProfile}, &listener,
      fdds::StatusMask::none());
  ASSERT_NE(observer, nullptr);
  EXPECT_TRUE(WaitUntil([&] { return listener.discovered() >= 1; }, 5s));
  const auto unicast = listener.unicast();
  std::cout << "announced locators: " << unicast.size() << " unicast, "
            << listener.multicast().size() << " multicast\n";
  EXPECT_FALSE(unicast.empty());
  for (const auto& l : unicast) EXPECT_TRUE(IsLoopbackV4(l)) << l;
  for (const auto& l : listener.multicast()) ADD_FAILURE() << "announced multicast locator " << l;
  dpf->delete_participant(observer);
}

// The inodes of this process's sockets.
std::set<std::string> OwnSocketInodes() {
  std::set<std::string> inodes;
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) return inodes;
  while (dirent* e = readdir(dir)) {
    char target[256] = {};
    const std::string path = std::string("/proc/self/fd/") + e->d_name;
    const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
    if (n <= 0) continue;
    const std::string t(target, static_cast<std::size_t>(n));
    if (t.rfind("socket:[", 0) == 0) inodes.insert(t.substr(8, t.size() - 9));
  }
  closedir(dir);
  return inodes;
}

struct UdpSocket {
  std::string local;  // hex "0100007F:1CE9" as in /proc/net/udp
  std::string inode;
};

std::vector<UdpSocket> OwnUdpSockets(const char* table) {
  const std::set<std::string> own = OwnSocketInodes();
  std::vector<UdpSocket> result;
  std::ifstream in(table);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string sl, local, remote, st, queues, tr, retrnsmt, uid, timeout, inode;
    fields >> sl >> local >> remote >> st >> queues >> tr >> retrnsmt >> uid >> timeout >> inode;
    if (own.contains(inode)) result.push_back({local, inode});
  }
  return result;
}

// Every UDP socket the process holds is bound to 127.0.0.1 (0100007F in /proc/net/udp), none to
// 0.0.0.0 (which would receive multicast or traffic from any interface), none is IPv6. This could
// fail: without the whitelist Fast DDS binds its unicast and multicast inputs to 0.0.0.0.
TEST_F(LoopbackTest, UdpSocketsAreBoundToLoopbackOnly) {
  ParticipantFactory factory(testing::IsolatedOptions());
  Node a(factory);
  Node b(factory);
  auto writer = a.CreateWriter<msg::SensorSample>();
  auto reader = b.CreateReader<msg::SensorSample>();
  ASSERT_TRUE(writer.WaitForMatched(1, 5s));
  ASSERT_TRUE(reader.WaitForMatched(1, 5s));

  const auto v4 = OwnUdpSockets("/proc/net/udp");
  EXPECT_FALSE(v4.empty()) << "no UDP socket found: the check below would be vacuous";
  for (const auto& s : v4) {
    EXPECT_EQ(s.local.substr(0, 8), "0100007F")
        << "socket inode " << s.inode << " bound to " << s.local;
  }
  EXPECT_TRUE(OwnUdpSockets("/proc/net/udp6").empty());
}

std::uint64_t ReadCounter(const std::string& path) {
  std::ifstream in(path);
  std::uint64_t v = 0;
  in >> v;
  return v;
}

// tx_packets summed over every interface except lo.
std::uint64_t NonLoopbackTxPackets() {
  std::uint64_t sum = 0;
  DIR* dir = opendir("/sys/class/net");
  if (dir == nullptr) return 0;
  while (dirent* e = readdir(dir)) {
    const std::string name = e->d_name;
    if (name == "." || name == ".." || name == "lo") continue;
    sum += ReadCounter("/sys/class/net/" + name + "/statistics/tx_packets");
  }
  closedir(dir);
  return sum;
}

std::uint64_t LoopbackTxPackets() { return ReadCounter("/sys/class/net/lo/statistics/tx_packets"); }

// Publishes every topic for two robots at 500 Hz between two fresh nodes for `duration`, then
// tears the nodes down (discovery start-up and teardown traffic included).
void ExchangeEverything(const ParticipantFactory& factory, std::chrono::milliseconds duration) {
  Node a(factory);
  Node b(factory);
  auto w1 = a.CreateWriter<msg::SensorSample>();
  auto w2 = a.CreateWriter<msg::GroundTruth>();
  auto w3 = a.CreateWriter<msg::Health>();
  auto w4 = b.CreateWriter<msg::Command>();
  auto w5 = b.CreateWriter<msg::ControllerState>();
  auto r1 = b.CreateReader<msg::SensorSample>();
  auto r2 = b.CreateReader<msg::GroundTruth>();
  auto r3 = b.CreateReader<msg::Health>();
  auto r4 = a.CreateReader<msg::Command>();
  auto r5 = a.CreateReader<msg::ControllerState>();
  ASSERT_TRUE(r1.WaitForMatched(1, 5s));
  ASSERT_TRUE(r2.WaitForMatched(1, 5s));
  ASSERT_TRUE(r3.WaitForMatched(1, 5s));
  ASSERT_TRUE(r4.WaitForMatched(1, 5s));
  ASSERT_TRUE(r5.WaitForMatched(1, 5s));
  const auto end = std::chrono::steady_clock::now() + duration;
  std::uint64_t seq = 0;
  while (std::chrono::steady_clock::now() < end) {
    for (std::uint16_t robot = 1; robot <= 2; ++robot) {
      w1.Write(mt::MakeSensorSample(robot, seq));
      w2.Write(mt::MakeGroundTruth(robot, seq));
      w3.Write(mt::MakeHealth(robot, "test", seq));
      w4.Write(mt::MakeCommand(robot, seq));
      w5.Write(mt::MakeControllerState(robot, seq));
    }
    ++seq;
    std::this_thread::sleep_for(2ms);
  }
}

// Sums tx_packets of every non-lo interface over a window of DDS traffic and compares it with an
// equally long DDS-idle window measured just before, in the same test.
//
// Why this can fail: the window holds three start-ups of two participants each (discovery is what
// a wrong profile sends off the machine: with Fast DDS's built-in transports, the multicast
// announcements to 239.255.0.1 leave on eth0, ~18 packets per start-up measured here, while
// unicast to the host's own address is routed through lo and does not show) and thousands of
// user-data datagrams, which the lo counter must show (so the test notices if it measured
// nothing). The margin of 10 packets absorbs unrelated host traffic (other users, DHCP, NDP) that
// differs between the windows; unrelated traffic that bursts only in the DDS window could still
// make it fail spuriously, so the idle/DDS pair is retried up to three times.
TEST_F(LoopbackTest, NoDdsTrafficLeavesLoopback) {
  constexpr auto kRound = 500ms;
  constexpr int kRounds = 3;
  constexpr std::uint64_t kMargin = 10;
  ParticipantFactory factory(testing::IsolatedOptions());
  std::uint64_t idle = 0, active = 0, lo = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const auto dds_start = std::chrono::steady_clock::now();
    const std::uint64_t lo_start = LoopbackTxPackets();
    const std::uint64_t active_start = NonLoopbackTxPackets();
    for (int round = 0; round < kRounds; ++round) ExchangeEverything(factory, kRound);
    active = NonLoopbackTxPackets() - active_start;
    lo = LoopbackTxPackets() - lo_start;
    const auto dds_window = std::chrono::steady_clock::now() - dds_start;

    // The idle window after the DDS one (nothing of ours is alive then), of the same length.
    const std::uint64_t idle_start = NonLoopbackTxPackets();
    std::this_thread::sleep_for(dds_window);
    idle = NonLoopbackTxPackets() - idle_start;
    if (active <= idle + kMargin) break;
  }
  RecordProperty("non_lo_tx_idle", std::to_string(idle));
  RecordProperty("non_lo_tx_active", std::to_string(active));
  RecordProperty("lo_tx_active", std::to_string(lo));
  std::cout << "non-lo tx packets: idle window " << idle << ", DDS window " << active
            << "; lo tx packets in the DDS window " << lo << '\n';
  EXPECT_GT(lo, 1000U) << "the DDS traffic did not show on lo: the comparison would be vacuous";
  EXPECT_LE(active, idle + kMargin);
}

}  // namespace
}  // namespace wmr::dds
