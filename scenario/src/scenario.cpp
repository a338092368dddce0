#include "wmr/scenario/scenario.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "wmr/config/model_config.hpp"
#include "wmr/control/controller_config.hpp"
#include "wmr/plant/plant_config.hpp"

namespace wmr::scenario {

std::uint64_t Scenario::Steps() const {
  return static_cast<std::uint64_t>(std::llround(duration_s / control_period_s));
}

Scenario ReadScenario(const YAML::Node& node, const std::string& file,
                      const std::string& base_dir) {
  config::MapReader root(node, file);
  Scenario s;
  s.name = root.String("name");
  s.description = root.String("description", "");
  s.duration_s = root.Positive("duration_s");
  s.control_period_s = root.Positive("control_period_s", s.control_period_s);
  // The plant integrates each period in sub-steps of at most 1 ms: a period of 10^6 s was 10^9
  // steps inside one cycle (wmr-sim, wmr-plant hung on their first cycle).
  if (s.control_period_s > kMaxControlPeriodS) {
    std::ostringstream value;
    value << s.control_period_s;
    root.Fail("control_period_s", "= " + value.str() + ": must be <= 1 s");
  }
  if (s.duration_s > kMaxDurationS) {
    std::ostringstream value;
    value << s.duration_s;
    root.Fail("duration_s", "= " + value.str() + ": must be <= 1e6 s");
  }
  if (s.duration_s / s.control_period_s > 1e8) {
    root.Fail("duration_s", "more than 1e8 control periods");
  }
  s.plant = plant::ReadPlantSetup(root, base_dir);
  config::MapReader controller = root.Map("controller");
  // Before ReadControllerParams, which reports the controller map's unread keys.
  if (controller.Has("nominal_robot")) {
    config::MapReader nominal = controller.Map("nominal_robot");
    s.controller_nominal_robot = config::ReadRobot(nominal);
  }
  s.controller = control::ReadControllerParams(controller, s.plant.nu_r_m_s, s.control_period_s);
  root.Finish();
  return s;
}

namespace {

Scenario ReadWithOverrides(YAML::Node root, const std::string& path,
                           const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) config::ApplyOverride(root, o);
  // File keys are already relative to the file that named them (or absolute).
  return ReadScenario(root, path, ".");
}

}  // namespace

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return ReadWithOverrides(config::LoadYamlWithBase(path, {"robot"}), path, overrides);
}

Scenario LoadScenarioFromString(std::string_view yaml, const std::string& path,
                                const std::vector<std::string>& overrides) {
  return ReadWithOverrides(config::ParseYamlWithBase(yaml, path, {"robot"}), path, overrides);
}

ControllerSlice ControllerSliceOf(const Scenario& s) {
  return {s.controller,
          model::RobotModel(s.controller_nominal_robot.value_or(s.plant.plant.robot))};
}

}  // namespace wmr::scenario
