// `wmr-latency wakeup`: the wake-up lateness of a bare 10 ms wmr::loop::PeriodicExecutor (the
// plant's real-time loop without its work): WallClockPacer, absolute deadlines, timer slack 1 ns
// (PR_SET_TIMERSLACK) unless --default-slack. Lateness = woke - the slot's deadline, every cycle.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "proc_stats.hpp"
#include "stats.hpp"
#include "subcommands.hpp"
#include "wmr/loop/pacer.hpp"
#include "wmr/loop/periodic_executor.hpp"

namespace wmr::latency {

int RunWakeup(const WakeupOptions& o) {
  using namespace std::chrono;
  loop::WallClockPacer pacer;
  loop::ExecutorOptions eo;
  eo.period = duration_cast<nanoseconds>(duration<double, std::milli>(o.period_ms));
  eo.minimal_timer_slack = o.minimal_timer_slack;
  loop::PeriodicExecutor executor(pacer, eo);
  const auto cycles = static_cast<std::uint64_t>(std::llround(o.seconds * 1e3 / o.period_ms));
  std::vector<std::int64_t> lateness;
  lateness.reserve(cycles);
  const nlohmann::json machine = MachineJson();
  executor.Run(
      [&lateness](const loop::CycleInfo& info) {
        lateness.push_back(info.lateness.count());
        return loop::CycleResult::kContinue;
      },
      cycles);
  const loop::ExecutorStats st = executor.stats();
  const RttSummary s = Summarize(lateness);
  const double slots = static_cast<double>(st.cycles + st.skipped);
  nlohmann::json j{
      {"method",
       "bare PeriodicExecutor (WallClockPacer, absolute deadlines), empty body; lateness = "
       "CLOCK_MONOTONIC at wake-up - the slot's deadline, every cycle; nearest-rank"},
      {"period_ms", o.period_ms},
      {"seconds", o.seconds},
      {"timer_slack", o.minimal_timer_slack ? "1 ns (PR_SET_TIMERSLACK)" : "default (50 us)"},
      {"cycles", st.cycles},
      {"overruns", st.overruns},
      {"skipped_slots", st.skipped},
      {"overrun_pct", slots > 0 ? 100.0 * static_cast<double>(st.overruns) / slots : 0.0},
      {"skipped_pct", slots > 0 ? 100.0 * static_cast<double>(st.skipped) / slots : 0.0},
      {"lateness_us", ToJson(s)},
      {"machine", machine},
      {"loadavg_after", MachineJson()["loadavg"]},
  };
  std::printf(
      "wake-up lateness, %.3g ms period, %llu cycles, slack %s: p50 %.1f us, p90 %.1f us, "
      "p99 %.1f us, max %.1f us; overruns %llu (%.3f %%), skipped slots %llu\n",
      o.period_ms, static_cast<unsigned long long>(st.cycles),
      j["timer_slack"].get<std::string>().c_str(), s.p50_us, s.p90_us, s.p99_us, s.max_us,
      static_cast<unsigned long long>(st.overruns), j["overrun_pct"].get<double>(),
      static_cast<unsigned long long>(st.skipped));
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    out << j.dump(2) << '\n';
    if (!out) return 2;
  }
  return 0;
}

}  // namespace wmr::latency
