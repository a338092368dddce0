#include "wmr/control/controller_config.hpp"

#include <stdexcept>

namespace wmr::control {

const char* LawName(Law law) {
  switch (law) {
    case Law::kFixedTorch:
      return "fixed-torch";
    case Law::kControllableTorch:
      return "controllable-torch";
    case Law::kFixedTorchE2:
      return "fixed-torch-e2";
  }
  return "?";
}

const char* SwitchingName(Switching s) { return s == Switching::kSign ? "sgn" : "sat"; }

ControllerParams ReadControllerParams(config::MapReader& m, double nu_r, double period) {
  const std::string law_name =
      m.Choice("law", {"fixed-torch", "controllable-torch", "fixed-torch-e2"}, "");
  const Law law = law_name == "fixed-torch"          ? Law::kFixedTorch
                  : law_name == "controllable-torch" ? Law::kControllableTorch
                                                     : Law::kFixedTorchE2;
  const Switching switching = m.Choice("switching", {"sgn", "sat"}, "sat") == "sgn"
                                  ? Switching::kSign
                                  : Switching::kSaturation;
  ControllerParams p = PaperParams(law, switching);
  p.boundary_layer = m.Positive("boundary_layer", p.boundary_layer);
  p.printed_variant = m.Bool("printed_variant", false);
  p.output = m.Choice("output", {"torque", "wheel_speed"}, "torque") == "torque"
                 ? model::CommandMode::kTorque
                 : model::CommandMode::kWheelSpeed;
  p.nu_r_m_s = nu_r;
  p.control_period_s = period;
  if (m.Has("gains")) {
    config::MapReader g = m.Map("gains");
    Gains& k = p.gains;
    k.k1 = g.NonNegative("k1", k.k1);
    k.k2 = g.NonNegative("k2", k.k2);
    k.k3 = g.NonNegative("k3", k.k3);
    k.k4 = g.NonNegative("k4", k.k4);
    k.k22 = g.NonNegative("k22", k.k22);
    k.p1 = g.NonNegative("p1", k.p1);
    k.p2 = g.NonNegative("p2", k.p2);
    k.q1 = g.NonNegative("q1", k.q1);
    k.q2 = g.NonNegative("q2", k.q2);
    g.Finish();
  }
  m.Finish();
  return config::Checked(m, "controller", [&] {
    SlidingModeController check(p, model::RobotModel{model::RobotParams{}});
    return p;
  });
}

}  // namespace wmr::control
