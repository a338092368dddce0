#pragma once
// The robots file: which robots one wmr-plant or wmr-controller serves as instances of the same
// topics (launcher/README.md "Several robots", fleet_mode: instances). Written by the launcher
// (DIR/plant.robots.yaml, DIR/controller.robots.yaml), read by the process (--robots FILE):
//
//   robots:
//     - robot_id: 1                       # the DDS key of its samples, 0..65535, each once
//       scenario: /abs/scenarios/a.yaml   # its scenario file (relative: to the robots file)
//       set: [duration_s=20, disturbance.seed=7]   # its scenario overrides, in order
//
// Pure: reads YAML, checks the entries (no scenario is loaded here), no DDS.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wmr/scenario/scenario.hpp"

namespace wmr::scenario {

struct RobotEntry {
  std::uint16_t robot_id{1};
  std::string scenario;          // as written, made relative to the robots file's folder
  std::vector<std::string> set;  // key.path=value overrides, applied in order
};

/// The entries of a robots file held in memory, read as if it were `file` (relative scenario
/// paths resolve against its folder). Throws config::ConfigError naming the file, the entry and
/// the key: not a map, no or empty `robots`, a missing or out-of-range or repeated robot_id, a
/// missing scenario, a `set` that is not a list of key.path=value, an unknown key.
std::vector<RobotEntry> ParseRobotsFile(std::string_view yaml, const std::string& file);
/// The same, from the file (a file that cannot be read is a ConfigError too).
std::vector<RobotEntry> LoadRobotsFile(const std::string& file);

struct RobotScenario {
  std::uint16_t robot_id{1};
  Scenario scenario;
};
/// What wmr-plant and wmr-controller serve with --robots: each entry's scenario loaded with its
/// own set, then `overrides` (the process's --set and the like). Throws std::runtime_error
/// "robot N: ..." for a bad scenario, the robots file's ConfigError as it is.
std::vector<RobotScenario> LoadRobotScenarios(const std::string& file,
                                              const std::vector<std::string>& overrides);

}  // namespace wmr::scenario
