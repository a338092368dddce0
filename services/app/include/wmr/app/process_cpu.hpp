#pragma once
// This process's CPU time so far (getrusage RUSAGE_SELF: every thread, user and system), for
// the stats files: the benchmarks divide it by the work done (bench/lockstep_speed.py).

namespace wmr::app {

struct CpuSeconds {
  double user_s = 0.0;
  double system_s = 0.0;
  double total() const noexcept { return user_s + system_s; }
};

CpuSeconds ProcessCpuSeconds() noexcept;

}  // namespace wmr::app
