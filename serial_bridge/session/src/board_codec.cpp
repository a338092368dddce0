#include "wmr/serial/board_codec.hpp"

#include <algorithm>

#include "wmr_link.h"

namespace wmr::serial {

model::Measurement MeasurementFromReport(const SensorReport& report, std::uint64_t seq, double t_s,
                                         const RobotSensorParams& params) {
  model::Measurement m;
  m.seq = seq;
  m.t_s = t_s;
  m.raw = {report.adc_linear, report.adc_rotary};
  m.errors = model::ErrorsFromPotentiometers(m.raw, params.potentiometer);  // Eq. (40)
  m.w_rw_rad_s = report.wheel_speed_right_rad_s;
  m.w_lw_rad_s = report.wheel_speed_left_rad_s;
  m.l_m = report.torch_length_m;
  m.omega_r_rad_s = model::Reference(params.path, params.nu_r_m_s, t_s).omega_r_rad_s;
  return m;
}

Setpoint SafeSetpoint(std::uint8_t answers) {
  Setpoint sp;
  sp.answers = answers;
  sp.enable = false;
  return sp;
}

SetpointMapping SetpointFromCommand(const model::Command& command, std::uint8_t answers,
                                    Setpoint& out) {
  if (command.mode != model::CommandMode::kWheelSpeed) {
    out = SafeSetpoint(answers);
    return SetpointMapping::kNotWheelSpeed;
  }
  out = Setpoint{};
  out.wheel_speed_right_rad_s = command.wheel_speed_sp_rad_s(0);
  out.wheel_speed_left_rad_s = command.wheel_speed_sp_rad_s(1);
  out.torch_rate_m_s = command.torch_rate_m_s;
  out.answers = answers;
  out.enable = true;
  return SetpointMapping::kOk;
}

SimSensor SimSensorFromMeasurement(const model::Measurement& m) {
  SimSensor sim;
  sim.adc_linear = std::min<std::uint16_t>(m.raw.linear_raw, WMR_ADC_MAX);
  sim.adc_rotary = std::min<std::uint16_t>(m.raw.angle_raw, WMR_ADC_MAX);
  sim.wheel_speed_right_rad_s = m.w_rw_rad_s;
  sim.wheel_speed_left_rad_s = m.w_lw_rad_s;
  sim.torch_length_m = m.l_m;
  sim.omega_ref_rad_s = m.omega_r_rad_s;
  return sim;
}

model::Command CommandFromBoardSetpoint(const BoardSetpoint& b) {
  model::Command c = model::SafeCommand();
  c.wheel_speed_sp_rad_s = {b.wheel_speed_right_rad_s, b.wheel_speed_left_rad_s};
  c.torch_rate_m_s = b.torch_rate_m_s;
  return c;
}

}  // namespace wmr::serial
