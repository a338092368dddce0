#pragma once
// Reading a PlantSetup from the keys of a scenario or session file (sim/README.md lists them):
// robot, plant, initial, path, disturbance, sensor.

#include <string>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/plant/plant_simulator.hpp"

namespace wmr::plant {

/// Reads the plant's keys from `root` (which may hold other keys too: the caller calls Finish()).
/// Relative file names (robot: FILE) are resolved against base_dir. Throws config::ConfigError.
PlantSetup ReadPlantSetup(config::MapReader& root, const std::string& base_dir);

}  // namespace wmr::plant
