#pragma once
// A scenario: the experiment a session runs (plant, controller, path, disturbance seed, duration)
// read from a YAML file (keys documented in scenario/README.md), and the slices of it each
// process needs: the plant's truth, the controller's parameters and nominal model. No I/O but
// reading the file; no DDS; no runner (sim/ runs a scenario in-process).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/model/robot.hpp"
#include "wmr/plant/plant_simulator.hpp"

namespace wmr::scenario {

/// The longest control period a scenario may have (the plant integrates a period in sub-steps of
/// at most 1 ms, inside one cycle).
inline constexpr double kMaxControlPeriodS = 1.0;

/// The longest duration (11.6 days; 1e8 periods of 10 ms): every process turns it into integer
/// counts of cycles, ms or ns, and the session's duration_s has the same bound.
inline constexpr double kMaxDurationS = 1e6;

struct Scenario {
  std::string name;
  std::string description;
  double duration_s{140.0};
  double control_period_s{0.01};
  plant::PlantSetup plant;  ///< the truth: what the simulated robot is
  control::ControllerParams controller;
  /// `controller.nominal_robot`: the model the controller is designed with, when it differs from
  /// the plant's (a model-mismatch experiment); empty: the plant's own parameters.
  std::optional<model::RobotParams> controller_nominal_robot;

  std::uint64_t Steps() const;  ///< duration / period, rounded
};

/// Reads a scenario from a YAML tree; relative files are resolved against base_dir. Every
/// unknown key is an error. Throws config::ConfigError.
Scenario ReadScenario(const YAML::Node& root, const std::string& file, const std::string& base_dir);

/// Loads a scenario file and applies "key.path=value" overrides before reading it.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
/// The same for a scenario's text held in memory, read as if it were the file `path` (which need
/// not exist): `base:` and `robot:` resolve against its folder, messages name it.
Scenario LoadScenarioFromString(std::string_view yaml, const std::string& path,
                                const std::vector<std::string>& overrides = {});

/// The controller's slice: its parameters (period included) and the robot model it assumes.
struct ControllerSlice {
  control::ControllerParams params;
  model::RobotModel nominal_robot;
};
ControllerSlice ControllerSliceOf(const Scenario& s);

}  // namespace wmr::scenario
