#include "wmr/plant/plant_simulator.hpp"

#include "wmr/model/validate.hpp"

namespace wmr::plant {

PlantSimulator::PlantSimulator(const PlantSetup& setup)
    : setup_(setup), model_(setup.plant), disturbance_(setup.disturbance) {
  model::RequirePositive("path.speed_m_s", setup_.nu_r_m_s);
  model::Validate(setup_.sensor.potentiometer);
  const InitialConditions& init = setup_.initial;
  model::RequireFinite("initial.welding_point.x_m", init.welding_point.x_m);
  model::RequireFinite("initial.welding_point.y_m", init.welding_point.y_m);
  model::RequireFinite("initial.phi", init.welding_point.phi_rad);
  model::RequireInRange("initial.l_m", init.l_m, setup_.plant.torch.l_min_m,
                        setup_.plant.torch.l_max_m);
  model::RequireFinite("initial.v_m_s", init.v_m_s);
  model::RequireFinite("initial.omega_rad_s", init.omega_rad_s);

  const model::Pose2 centre = model::CentreFromWeldingPoint(init.welding_point, init.l_m);
  const Vec2 z = model_.robot().WheelSpeeds({init.v_m_s, init.omega_rad_s});
  state_ = {centre.x_m, centre.y_m, centre.phi_rad, z(0), z(1), init.l_m, 0.0, 0.0};
}

GroundTruth PlantSimulator::Truth() const {
  GroundTruth g;
  g.seq = seq_;
  g.t_s = t_s_;
  g.state = state_;
  g.weld = model::WeldingPoint({state_.x_m, state_.y_m, state_.phi_rad}, state_.l_m);
  g.reference = model::Reference(setup_.path, setup_.nu_r_m_s, t_s_);
  g.errors = model::ComputeErrors(g.reference.pose, g.weld);
  const Vec2 eta = model_.robot().BodyVelocity({state_.w_rw_rad_s, state_.w_lw_rad_s});
  g.v_m_s = eta(0);
  g.omega_rad_s = eta(1);
  return g;
}

model::Measurement PlantSimulator::Measure() const { return Measure(Truth()); }

model::Measurement PlantSimulator::Measure(const GroundTruth& g) const {
  model::Measurement m;
  m.seq = seq_;
  m.t_s = t_s_;
  if (setup_.sensor.source == model::ErrorSource::kPotentiometer) {
    m.raw = model::ReadPotentiometers(g.errors, setup_.sensor.potentiometer);
    m.errors = model::ErrorsFromPotentiometers(m.raw, setup_.sensor.potentiometer);
  } else {
    m.errors = g.errors;
  }
  m.w_rw_rad_s = state_.w_rw_rad_s;
  m.w_lw_rad_s = state_.w_lw_rad_s;
  m.l_m = state_.l_m;
  m.omega_r_rad_s = g.reference.omega_r_rad_s;
  return m;
}

StepReport PlantSimulator::Advance(const PlantCommand& requested, double dt) {
  StepReport report;
  report.command_rejected = !IsFinite(requested);
  const PlantCommand command = report.command_rejected ? SafeCommand() : requested;
  report.f = disturbance_.Next();
  report.tau_nm = AppliedTorque(state_, command, model_);
  report.torch_rate_m_s = model::TorchRate(state_.l_m, command.torch_rate_m_s, setup_.plant.torch);
  const Vec2 eta = model_.robot().BodyVelocity({state_.w_rw_rad_s, state_.w_lw_rad_s});
  report.v_weld_m_s = model::WeldingPointSpeed(eta(0), eta(1), state_.l_m, report.torch_rate_m_s);
  state_ = Step(state_, command, report.f, model_, dt);
  ++seq_;
  // seq·dt rather than a running sum, so sample k is at exactly k·dt in every process.
  t_s_ = static_cast<double>(seq_) * dt;
  return report;
}

StepReport PlantSimulator::Preview(const PlantCommand& command, double dt) const {
  PlantSimulator copy = *this;
  return copy.Advance(command, dt);
}

}  // namespace wmr::plant
