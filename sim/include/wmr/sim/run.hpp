#pragma once
// The in-process runner: a scenario's plant (plant_server/core) and controller (controller/core)
// in one loop with no DDS, as fast as the CPU allows. The scenario itself is scenario/'s.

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

}  // namespace wmr::sim
