#pragma once

// CPU time of this process and a description of the machine (set-up and report code, not the
// measured path).

#include <cstdint>

#include <nlohmann/json.hpp>

namespace wmr::latency {

struct CpuTimes {
  double user_s = 0;
  double sys_s = 0;
};
// getrusage(RUSAGE_SELF): all threads of this process.
CpuTimes ProcessCpu() noexcept;
nlohmann::json CpuJson(const CpuTimes& begin, const CpuTimes& end, double wall_s);

// CPU model, nproc, kernel, governor (null if unreadable), load average.
nlohmann::json MachineJson();

}  // namespace wmr::latency
