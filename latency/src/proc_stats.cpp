#include "proc_stats.hpp"

#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <fstream>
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

}  // namespace wmr::latency
