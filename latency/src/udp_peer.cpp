#include "udp_peer.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "proc_stats.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/stamp.hpp"

namespace wmr::latency {
namespace {

constexpr std::size_t kMaxDatagram = 65507;  // IPv4 UDP payload limit

class Socket {
 public:
  Socket() : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
    if (fd_ < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
    const int size = 4 << 20;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
    sockaddr_in a = Loopback(0);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      throw std::runtime_error(std::string("bind 127.0.0.1: ") + std::strerror(errno));
    }
  }
  ~Socket() { ::close(fd_); }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  int fd() const { return fd_; }
  std::uint16_t port() const {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    return ntohs(a.sin_port);
  }
  static sockaddr_in Loopback(std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
  }
  // True if readable within timeout.
  bool Readable(std::chrono::nanoseconds timeout) const {
    pollfd p{fd_, POLLIN, 0};
    const auto ms = std::max<std::int64_t>(0, (timeout.count() + 999'999) / 1'000'000);
    return ::poll(&p, 1, static_cast<int>(ms)) == 1;
  }

 private:
  int fd_;
};

void WriteJson(const std::string& path, const nlohmann::json& j) {
  if (path.empty()) return;
  std::ofstream out(path);
  out << j.dump(1) << '\n';
}

}  // namespace

int RunUdpPing(const PeerOptions& o, std::size_t bytes) {
  bytes = std::clamp<std::size_t>(bytes, 16, kMaxDatagram);
  Socket s;
  sockaddr_in peer = Socket::Loopback(o.port);
  if (::connect(s.fd(), reinterpret_cast<sockaddr*>(&peer), sizeof peer) != 0) {
    throw std::runtime_error(std::string("connect 127.0.0.1: ") + std::strerror(errno));
  }
  std::vector<std::uint8_t> out(bytes, 0x5a);
  std::vector<std::uint8_t> in(kMaxDatagram);
  const std::uint64_t total = o.warmup + o.count;
  std::vector<std::int64_t> rtt;
  rtt.reserve(o.count);
  std::uint64_t timeouts = 0;
  const auto reply_timeout =
      std::chrono::nanoseconds(static_cast<std::int64_t>(o.reply_timeout_s * 1e9));
  const CpuTimes cpu0 = ProcessCpu();
  const std::int64_t t0 = dds::MonotonicNowNs();
  for (std::uint64_t k = 0; k < total; ++k) {
    const std::int64_t sent = dds::MonotonicNowNs();
    std::memcpy(out.data(), &k, sizeof k);
    if (::send(s.fd(), out.data(), out.size(), 0) < 0) {
      ++timeouts;
      continue;
    }
    bool got = false;
    while (!got) {
      const auto left =
          std::chrono::nanoseconds(sent + reply_timeout.count() - dds::MonotonicNowNs());
      if (left.count() <= 0 || !s.Readable(left)) break;
      const ssize_t n = ::recv(s.fd(), in.data(), in.size(), 0);
      std::uint64_t seq = ~0ULL;
      if (n >= static_cast<ssize_t>(sizeof seq)) std::memcpy(&seq, in.data(), sizeof seq);
      if (seq == k) {
        got = true;
        if (k >= o.warmup) rtt.push_back(dds::MonotonicNowNs() - sent);
      }
    }
    if (!got) ++timeouts;
  }
  const std::int64_t t1 = dds::MonotonicNowNs();
  const double wall_s = static_cast<double>(t1 - t0) / 1e9;
  WriteJson(o.out, {{"payload_bytes", bytes},
                    {"sent", o.count},
                    {"received", rtt.size()},
                    {"lost", o.count - rtt.size()},
                    {"warmup", o.warmup},
                    {"reply_timeouts", timeouts},
                    {"wall_s", wall_s},
                    {"cpu", CpuJson(cpu0, ProcessCpu(), wall_s)},
                    {"deadline_misses", 0},
                    {"loop", {{"overruns", 0}, {"skipped", 0}}},
                    {"rtt_ns", rtt}});
  return 0;
}

int RunUdpEcho(const PeerOptions& o, app::StopSignal& stop) {
  Socket s;
  {
    const std::string tmp = o.port_file + ".tmp";
    std::ofstream(tmp) << s.port() << '\n';
    std::rename(tmp.c_str(), o.port_file.c_str());  // the reader sees a complete file or none
  }
  std::vector<std::uint8_t> buf(kMaxDatagram);
  std::uint64_t echoed = 0;
  std::int64_t first_ns = 0;
  std::int64_t last_ns = 0;
  CpuTimes first_cpu{};
  CpuTimes last_cpu{};
  const std::int64_t end = dds::MonotonicNowNs() + static_cast<std::int64_t>(o.max_seconds * 1e9);
  while (!stop.requested() && dds::MonotonicNowNs() < end) {
    if (!s.Readable(std::chrono::milliseconds(100))) continue;
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(s.fd(), buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0 || from.sin_addr.s_addr != htonl(INADDR_LOOPBACK)) continue;
    ::sendto(s.fd(), buf.data(), static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr*>(&from),
             len);
    const std::int64_t now = dds::MonotonicNowNs();
    const CpuTimes cpu = ProcessCpu();
    if (echoed++ == 0) {
      first_ns = now;
      first_cpu = cpu;
    }
    last_ns = now;
    last_cpu = cpu;
  }
  const double wall_s = static_cast<double>(last_ns - first_ns) / 1e9;
  WriteJson(o.out, {{"echoed", echoed},
                    {"wall_s", wall_s},
                    {"cpu", CpuJson(first_cpu, last_cpu, wall_s)},
                    {"deadline_misses", 0}});
  return 0;
}

}  // namespace wmr::latency
