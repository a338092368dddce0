#include "proc_stats.hpp"

#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace wmr::latency {
namespace {

double Seconds(const timeval& tv) { return static_cast<double>(tv.tv_sec) + tv.tv_usec / 1e6; }

std::string FirstLine(const char* path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace

CpuTimes ProcessCpu() noexcept {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return {Seconds(ru.ru_utime), Seconds(ru.ru_stime)};
}

nlohmann::json CpuJson(const CpuTimes& begin, const CpuTimes& end, double wall_s) {
  const double user = end.user_s - begin.user_s;
  const double sys = end.sys_s - begin.sys_s;
  return {{"user_s", user},
          {"sys_s", sys},
          {"total_s", user + sys},
          {"wall_s", wall_s},
          {"percent_of_one_core", wall_s > 0 ? 100.0 * (user + sys) / wall_s : 0.0}};
}

std::vector<std::string> MappedDataSharingSegments() {
  static constexpr std::string_view kPrefix = "/dev/shm/fast_datasharing_";
  std::vector<std::string> names;
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find(kPrefix);
    if (at == std::string::npos) continue;
    std::string name = line.substr(at + 9);  // after "/dev/shm/"
    if (const auto sp = name.find(' '); sp != std::string::npos) name.resize(sp);  // " (deleted)"
    names.push_back(std::move(name));
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

NetCounters ReadNetCounters() {
  NetCounters c;
  std::ifstream snmp("/proc/net/snmp");
  std::string header;
  for (std::string line; std::getline(snmp, line);) {
    if (line.rfind("Udp: ", 0) != 0) continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    std::istringstream names(header);
    std::istringstream values(line);
    for (std::string name, value; names >> name && values >> value;) {
      if (name == "OutDatagrams") {
        c.udp_out_datagrams = std::stoull(value);
        c.readable = true;
      }
    }
    break;
  }
  std::error_code ec;
  for (const auto& dev : std::filesystem::directory_iterator("/sys/class/net", ec)) {
    if (dev.path().filename() == "lo") {
      std::ifstream bytes(dev.path() / "statistics" / "tx_bytes");
      bytes >> c.loopback_tx_bytes;
      continue;
    }
    std::ifstream in(dev.path() / "statistics" / "tx_packets");
    std::uint64_t n = 0;
    if (in >> n) c.non_loopback_tx_packets += n;
  }
  return c;
}

nlohmann::json NetJson(const NetCounters& begin, const NetCounters& end) {
  const bool ok = begin.readable && end.readable;
  return {{"udp_out_datagrams",
           ok ? nlohmann::json(end.udp_out_datagrams - begin.udp_out_datagrams) : nullptr},
          {"loopback_tx_bytes",
           ok ? nlohmann::json(end.loopback_tx_bytes - begin.loopback_tx_bytes) : nullptr},
          // null too if an interface went away meanwhile (the sum went down)
          {"non_loopback_tx_packets",
           ok && end.non_loopback_tx_packets >= begin.non_loopback_tx_packets
               ? nlohmann::json(end.non_loopback_tx_packets - begin.non_loopback_tx_packets)
               : nullptr},
          {"scope", "this network namespace, every process in it, while the ping side ran"}};
}

nlohmann::json MachineJson() {
  nlohmann::json m;
  std::string model;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) model = line.substr(colon + 2);
      break;
    }
  }
  m["cpu_model"] = model.empty() ? nlohmann::json(nullptr) : nlohmann::json(model);
  m["nproc"] = sysconf(_SC_NPROCESSORS_ONLN);
  utsname u{};
  if (uname(&u) == 0) {
    m["kernel"] = std::string(u.sysname) + " " + u.release;
    m["arch"] = u.machine;
  }
  const std::string governor = FirstLine("/sys/devices/system/cpu/cpu0/cpufreq/scaling_governor");
  m["governor"] = governor.empty() ? nlohmann::json(nullptr) : nlohmann::json(governor);
  m["loadavg"] = FirstLine("/proc/loadavg");
  return m;
}

// CPU seconds (user + system, all threads) another process has used so far, from
// /proc/PID/stat; negative if unreadable.
double ProcCpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto paren = stat.rfind(')');  // the command name may hold spaces
  if (paren == std::string::npos) return -1;
  std::istringstream fields(stat.substr(paren + 2));
  std::string f;
  double utime = 0;
  double stime = 0;
  for (int i = 3; fields >> f; ++i) {  // field 3 is the state; utime is 14, stime 15
    if (i == 14) utime = std::stod(f);
    if (i == 15) {
      stime = std::stod(f);
      return (utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
    }
  }
  return -1;
}

nlohmann::json ChildCpuJson(double cpu0, double cpu1, double wall_s) {
  if (cpu0 < 0 || cpu1 < 0) return nullptr;
  return {{"total_s", cpu1 - cpu0},
          {"wall_s", wall_s},
          {"percent_of_one_core", wall_s > 0 ? 100.0 * (cpu1 - cpu0) / wall_s : 0.0},
          {"window", "the ping process's whole life (start-up included), from /proc/PID/stat"}};
}

}  // namespace wmr::latency
