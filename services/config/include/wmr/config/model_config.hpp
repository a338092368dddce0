#pragma once
// Reading the robot model's parameters from configuration (keys in services/config/README.md).

#include <string>

#include "wmr/config/yaml_reader.hpp"
#include "wmr/model/disturbance.hpp"
#include "wmr/model/path.hpp"
#include "wmr/model/robot.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/model/torch.hpp"

namespace wmr::config {

/// Table 1; every key required.
model::RobotParams ReadRobot(MapReader& map);
/// `robot:` is either a map or the path of a YAML file holding one (relative to base_dir).
model::RobotParams ReadRobotEntry(MapReader& parent, const std::string& key,
                                  const std::string& base_dir);
model::TorchParams ReadTorch(MapReader& map);
/// A path: start_m [x, y], heading_deg, segments: a list of {line_m: L} or
/// {arc: {radius_m: R, angle_deg: A}} (A > 0 turns left). The welding speed is read apart.
model::Path ReadPath(MapReader& map);
model::DisturbanceParams ReadDisturbance(MapReader& map);
model::PotentiometerParams ReadPotentiometer(MapReader& map);

}  // namespace wmr::config
