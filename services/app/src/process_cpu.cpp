#include "wmr/app/process_cpu.hpp"

#include <sys/resource.h>

namespace wmr::app {

CpuSeconds ProcessCpuSeconds() noexcept {
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) != 0) return {};
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
  };
  return {seconds(u.ru_utime), seconds(u.ru_stime)};
}

}  // namespace wmr::app
