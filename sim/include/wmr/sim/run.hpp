#pragma once
// The in-process runner: a scenario's plant (plant_server/core) and controller (controller/core)
// in one loop with no DDS, as fast as the CPU allows. The scenario itself is scenario/'s.

#include <cstdint>
#include <vector>

#include "wmr/metrics/samples.hpp"
#include "wmr/scenario/scenario.hpp"

namespace wmr::sim {

struct RunResult {
  std::vector<metrics::SampleRow> rows;  ///< Steps() + 1 rows, t = 0 .. duration
  std::uint64_t rejected_commands{0};
  std::uint64_t invalid_measurements{0};
};

/// Runs the scenario in-process as fast as the CPU allows: Measure -> Update -> Advance.
RunResult Run(const scenario::Scenario& scenario);

}  // namespace wmr::sim
