#include "wmr/plant/plant_config.hpp"

#include <numbers>

#include "wmr/config/model_config.hpp"

namespace wmr::plant {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

PlantSetup ReadPlantSetup(config::MapReader& root, const std::string& base_dir) {
  PlantSetup s;
  s.plant.robot = config::ReadRobotEntry(root, "robot", base_dir);

  config::MapReader plant = root.Map("plant");
  s.plant.max_substep_s = plant.Positive("max_substep_s", s.plant.max_substep_s);
  config::MapReader torch = plant.Map("torch");
  s.plant.torch = config::ReadTorch(torch);
  if (plant.Has("servo")) {
    config::MapReader servo = plant.Map("servo");
    s.plant.servo.bandwidth_rad_s =
        servo.Positive("bandwidth_rad_s", s.plant.servo.bandwidth_rad_s);
    s.plant.servo.max_torque_nm = servo.Positive("max_torque_nm", s.plant.servo.max_torque_nm);
    servo.Finish();
  }
  plant.Finish();

  config::MapReader init = root.Map("initial");
  const std::vector<double> w = init.Numbers("welding_point_m", 2);
  s.initial.welding_point = {w[0], w[1], init.Number("phi_deg") * kDeg};
  s.initial.l_m = init.Positive("l_m");
  s.initial.v_m_s = init.Number("v_m_s");
  s.initial.omega_rad_s = init.Number("omega_rad_s");
  init.Finish();

  config::MapReader path = root.Map("path");
  s.nu_r_m_s = path.Positive("speed_m_s");
  s.path = config::ReadPath(path);
  path.Finish();

  if (root.Has("disturbance")) {
    config::MapReader d = root.Map("disturbance");
    s.disturbance = config::ReadDisturbance(d);
  }
  if (root.Has("sensor")) {
    config::MapReader sensor = root.Map("sensor");
    const std::string source = sensor.Choice("errors", {"geometric", "potentiometer"}, "geometric");
    s.sensor.source =
        source == "geometric" ? model::ErrorSource::kGeometric : model::ErrorSource::kPotentiometer;
    if (sensor.Has("potentiometer")) {
      config::MapReader pot = sensor.Map("potentiometer");
      s.sensor.potentiometer = config::ReadPotentiometer(pot);
    }
    sensor.Finish();
  }
  // Cross-field checks (the initial torch inside its travel, ...) live in the constructors.
  config::Checked(root, "plant", [&] {
    PlantSimulator check(s);
    return 0;
  });
  return s;
}

}  // namespace wmr::plant
