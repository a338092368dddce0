// The SHM-only profile (config/dds/shm.xml): discovery and data over shared memory, no socket.
// Its own binary: Fast DDS's profile store is per process and this one holds shm.xml.

#include <dirent.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "samples.hpp"
#include "test_support.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/participant_limit.hpp"

namespace wmr::dds {
namespace {

using namespace std::chrono_literals;
namespace mt = wmr::msg::testing;

// Number of IPv4 and IPv6 UDP sockets this process holds.
int OwnUdpSocketCount() {
  std::set<std::string> own;
  if (DIR* dir = opendir("/proc/self/fd")) {
    while (dirent* e = readdir(dir)) {
      char target[256] = {};
      const std::string path = std::string("/proc/self/fd/") + e->d_name;
      const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
      const std::string t(target, n > 0 ? static_cast<std::size_t>(n) : 0U);
      if (t.rfind("socket:[", 0) == 0) own.insert(t.substr(8, t.size() - 9));
    }
    closedir(dir);
  }
  int count = 0;
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream f(line);
      std::string field;
      for (int i = 0; i < 10; ++i) f >> field;  // the 10th column is the inode
      if (own.contains(field)) ++count;
    }
  }
  return count;
}

TEST(ShmTest, SamplesFlowOverSharedMemoryWithoutSockets) {
  testing::UseTransportEvenInProcess();
  ParticipantOptions options;
  options.profiles_file = FindShippedProfilesFile("shm.xml");
  ParticipantFactory factory(testing::IsolatedOptions(options));
  EXPECT_EQ(factory.profiles().source, ProfileSource::kExplicit);
  // SHM discovery announces to every participant of the host: no initial-peers limit.
  EXPECT_FALSE(ParticipantLimit(factory).has_value());
  Node a(factory);
  Node b(factory);

  const auto qos = a.participant().get_qos();
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 1U);
  EXPECT_NE(dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
                qos.transport().user_transports.front().get()),
            nullptr);

  auto writer = a.CreateWriter<msg::ControllerState>();  // RELIABLE
  auto reader = b.CreateReader<msg::ControllerState>();
  ASSERT_TRUE(writer.WaitForMatched(1, 5s));
  ASSERT_TRUE(reader.WaitForMatched(1, 5s));
  const msg::ControllerState sent = mt::MakeControllerState(4, 99);
  ASSERT_TRUE(writer.Write(sent));
  ASSERT_TRUE(reader.WaitForData(5s));
  msg::ControllerState got;
  ASSERT_TRUE(reader.Take(got));
  mt::ExpectBitEqual(got, sent);

  EXPECT_EQ(OwnUdpSocketCount(), 0);
}

}  // namespace
}  // namespace wmr::dds
