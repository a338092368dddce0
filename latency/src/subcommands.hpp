#pragma once

// The two analysis subcommands of wmr-latency that run no ping-pong:
// - `budget FILE.mcap`: the real-time loop's per-cycle budget from a recording (budget.hpp);
// - `wakeup`: the 10 ms loop's wake-up lateness, a bare wmr::loop::PeriodicExecutor run.

#include <cstdint>
#include <string>

namespace wmr::latency {

struct BudgetOptions {
  std::string file;
  std::string json;
  std::string plot;
  std::uint16_t robot_id{1};
  double period_ms{10.0};
  bool allow_incomplete{false};
};
// 0 ok, 2 unreadable recording or no cycle to measure.
int RunBudget(const BudgetOptions& o);

struct WakeupOptions {
  double seconds{10.0};
  double period_ms{10.0};
  bool minimal_timer_slack{true};
  std::string json;
};
int RunWakeup(const WakeupOptions& o);

}  // namespace wmr::latency
