#pragma once

// One cycle skeleton (STYLE.md 5): a component is read, updated and written once per cycle,
// in that order, and the PeriodicExecutor (STYLE.md 4) decides when a cycle runs through its
// pacer: WallClockPacer (real time), AsFastAsPossiblePacer (in-process batch runs, and lockstep,
// where the component's Read waits for the peer through a LockstepWaiter, lockstep.hpp), or
// ManualClock (tests). The skeleton knows nothing of DDS, scenarios or plants.

#include <cstdint>
#include <optional>

#include "wmr/loop/periodic_executor.hpp"

namespace wmr::loop {

enum class CyclePhase : std::uint8_t { kRead, kUpdate, kWrite };
const char* ToString(CyclePhase phase);

// What one cycle does, in three phases with the same CycleInfo (t = info.deadline,
// dt = info.dt; info.skipped says how many slots passed unrun just before this one). Any phase
// may return kStop: the later phases of that cycle are not run and the loop ends. The phases
// must not throw (STYLE.md 7); whatever they find goes into the component's own status.
class CycleComponent {
 public:
  virtual ~CycleComponent() = default;
  // Take the inputs of this cycle (a sensor sample, a command, a peer's answer).
  virtual CycleResult Read(const CycleInfo& info) = 0;
  // Compute from them (the control law, the plant's integration).
  virtual CycleResult Update(const CycleInfo& info) = 0;
  // Put the outputs out (publish, record, send).
  virtual CycleResult Write(const CycleInfo& info) = 0;
};

// How a RunCycles ended.
struct CycleRunResult {
  std::uint64_t cycles = 0;              // cycles started by this call (Read was called)
  std::optional<CyclePhase> stopped_in;  // the phase that returned kStop; empty when the loop
                                         // ended by max_cycles or RequestStop()
};

// Runs one cycle: Read, then Update, then Write, each only if the one before returned
// kContinue. Sets *stopped_in to the phase that returned kStop. Allocates nothing.
CycleResult RunCycle(CycleComponent& component, const CycleInfo& info,
                     std::optional<CyclePhase>* stopped_in = nullptr);

// Drives `component` with `executor` (its period and pacer) until a phase returns kStop,
// executor.RequestStop() is called, or `max_cycles` cycles have run (0: no limit). Allocates
// nothing per cycle.
CycleRunResult RunCycles(PeriodicExecutor& executor, CycleComponent& component,
                         std::uint64_t max_cycles = 0);

}  // namespace wmr::loop
