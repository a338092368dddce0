#pragma once
// Reading ControllerParams from the `controller:` map of a scenario or session file.

#include "wmr/config/yaml_reader.hpp"
#include "wmr/control/sliding_mode.hpp"

namespace wmr::control {

/// law: fixed-torch | controllable-torch | fixed-torch-e2; switching: sgn | sat;
/// boundary_layer; printed_variant; output: torque | wheel_speed; gains: {...}. Gains not given
/// take the paper's values for the law (PaperParams); nu_r and the period come from the
/// scenario. Throws config::ConfigError.
ControllerParams ReadControllerParams(config::MapReader& map, double nu_r_m_s,
                                      double control_period_s);

const char* LawName(Law law);
const char* SwitchingName(Switching switching);

}  // namespace wmr::control
