#pragma once

// CPU time of this process and a description of the machine (set-up and report code, not the
// measured path).

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wmr::latency {

struct CpuTimes {
  double user_s = 0;
  double sys_s = 0;
};
// getrusage(RUSAGE_SELF): all threads of this process.
CpuTimes ProcessCpu() noexcept;
nlohmann::json CpuJson(const CpuTimes& begin, const CpuTimes& end, double wall_s);
// CPU seconds (user + system, all threads) another process has used so far, from
// /proc/PID/stat; negative if unreadable.
double ProcCpuSeconds(pid_t pid);
// {"total_s", "wall_s", "percent_of_one_core", "window"} between two ProcCpuSeconds readings;
// null if either was unreadable.
nlohmann::json ChildCpuJson(double cpu0, double cpu1, double wall_s);

// The Fast DDS data-sharing segments this process has mapped: the names (without /dev/shm/) of
// /proc/self/maps entries under /dev/shm/fast_datasharing_*, sorted, each once. A data-sharing
// writer maps its own pool, a data-sharing reader its notification segment and, once matched,
// the pool of every data-sharing writer it receives from (Fast DDS 2.9 behaviour).
std::vector<std::string> MappedDataSharingSegments();

// Packet counters of this network namespace (every process in it, not only ours).
struct NetCounters {
  std::uint64_t udp_out_datagrams = 0;        // /proc/net/snmp, Udp OutDatagrams
  std::uint64_t non_loopback_tx_packets = 0;  // sum of /sys/class/net/*/statistics/tx_packets
                                              // over every interface except lo
  std::uint64_t loopback_tx_bytes = 0;        // /sys/class/net/lo/statistics/tx_bytes
  bool readable = false;
};
NetCounters ReadNetCounters();
// {"udp_out_datagrams", "loopback_tx_bytes", "non_loopback_tx_packets", "scope"}: end - begin,
// null if unreadable.
nlohmann::json NetJson(const NetCounters& begin, const NetCounters& end);

// CPU model, nproc, kernel, governor (null if unreadable), load average.
nlohmann::json MachineJson();

}  // namespace wmr::latency
