#include "wmr/loop/cycle.hpp"

namespace wmr::loop {

const char* ToString(CyclePhase phase) {
  switch (phase) {
    case CyclePhase::kRead:
      return "read";
    case CyclePhase::kUpdate:
      return "update";
    case CyclePhase::kWrite:
      return "write";
  }
  return "?";
}

CycleResult RunCycle(CycleComponent& component, const CycleInfo& info,
                     std::optional<CyclePhase>* stopped_in) {
  auto stop = [stopped_in](CyclePhase phase) {
    if (stopped_in != nullptr) *stopped_in = phase;
    return CycleResult::kStop;
  };
  if (component.Read(info) == CycleResult::kStop) return stop(CyclePhase::kRead);
  if (component.Update(info) == CycleResult::kStop) return stop(CyclePhase::kUpdate);
  if (component.Write(info) == CycleResult::kStop) return stop(CyclePhase::kWrite);
  return CycleResult::kContinue;
}

CycleRunResult RunCycles(PeriodicExecutor& executor, CycleComponent& component,
                         std::uint64_t max_cycles) {
  CycleRunResult result;
  // One std::function for the whole run (two references: no allocation per cycle).
  executor.Run(
      [&result, &component](const CycleInfo& info) {
        ++result.cycles;
        return RunCycle(component, info, &result.stopped_in);
      },
      max_cycles);
  return result;
}

}  // namespace wmr::loop
