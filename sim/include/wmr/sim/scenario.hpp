#pragma once
// A scenario: plant, controller, path, disturbance seed and duration, read from a YAML file
// (keys documented in sim/README.md), and the in-process runner that executes it with no DDS.

#include <cstdint>
#include <string>
#include <vector>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/metrics/samples.hpp"
#include "wmr/metrics/summary.hpp"
#include "wmr/plant/plant_simulator.hpp"

namespace wmr::sim {

struct Scenario {
  std::string name;
  std::string description;
  double duration_s{140.0};
  double control_period_s{0.01};
  plant::PlantSetup plant;
  control::ControllerParams controller;

  std::uint64_t Steps() const;  ///< duration / period, rounded
};

/// Reads a scenario from a YAML tree; relative files are resolved against base_dir. Every
/// unknown key is an error. Throws config::ConfigError.
Scenario ReadScenario(const YAML::Node& root, const std::string& file, const std::string& base_dir);

/// Loads a scenario file and applies "key.path=value" overrides before reading it.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Joint times and segment kinds of the scenario's path, for the summary.
metrics::SummaryOptions SummaryOptionsFor(const plant::PlantSetup& plant);

/// One row of the sample table from what a cycle produced.
metrics::SampleRow MakeRow(const plant::GroundTruth& truth, const control::ControllerOutput& out,
                           const plant::StepReport& applied);

struct RunResult {
  std::vector<metrics::SampleRow> rows;  ///< Steps() + 1 rows, t = 0 .. duration
  std::uint64_t rejected_commands{0};
  std::uint64_t invalid_measurements{0};
};

/// Runs the scenario in-process as fast as the CPU allows: Measure -> Update -> Advance.
RunResult Run(const Scenario& scenario);

}  // namespace wmr::sim
