#pragma once
// The in-process runner: a scenario's plant (plant_server/core) and controller (controller/core)
// in one loop with no DDS, as fast as the CPU allows. The scenario itself is scenario/'s.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wmr/control/parameter_change.hpp"
#include "wmr/metrics/samples.hpp"
#include "wmr/scenario/scenario.hpp"

namespace wmr::sim {

struct RunResult {
  std::vector<metrics::SampleRow> rows;  ///< Steps() + 1 rows, t = 0 .. duration
  std::uint64_t rejected_commands{0};
  std::uint64_t invalid_measurements{0};
  std::vector<control::ChangeOutcome> applied_changes;  ///< in the order applied
};

/// Runs the scenario in-process as fast as the CPU allows: Measure -> Update -> Advance.
/// `changes` (CheckedScheduledChanges) apply before the update of their cycle, as in
/// wmr-controller, so a lockstep session with the same changes gives the same rows.
RunResult Run(const scenario::Scenario& scenario,
              const std::vector<control::ParameterChange>& changes = {});

/// The same into `result`, whose rows are reserved here (Steps() + 1; a caller that reserved as
/// many already keeps its buffer, so the rows never move). When `rows_done` is given it is raised
/// (release) after each row and notified every 256 rows and at the end, so another thread may read
/// rows.data()[0, rows_done) while the run goes on (wmr-sim writes samples.csv that way). The rows
/// are those of Run, bit for bit.
void RunInto(const scenario::Scenario& scenario, RunResult& result,
             std::atomic<std::size_t>* rows_done = nullptr,
             const std::vector<control::ParameterChange>& changes = {});

}  // namespace wmr::sim
