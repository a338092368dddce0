#include "wmr/codec/codec.hpp"

namespace wmr::codec {

msg::SensorSample ToSensorSample(const model::Measurement& m, std::uint16_t robot_id,
                                 std::int64_t stamp_ns) {
  msg::SensorSample s;
  s.robot_id(robot_id);
  s.seq(m.seq);
  s.t_s(m.t_s);
  s.stamp_ns(stamp_ns);
  s.e1_m(m.errors.e1_m);
  s.e2_m(m.errors.e2_m);
  s.e3_rad(m.errors.e3_rad);
  s.pot_linear_raw(m.raw.linear_raw);
  s.pot_angle_raw(m.raw.angle_raw);
  s.w_rw_rad_s(m.w_rw_rad_s);
  s.w_lw_rad_s(m.w_lw_rad_s);
  s.l_m(m.l_m);
  s.omega_r_rad_s(m.omega_r_rad_s);
  s.flags(0);
  return s;
}

model::Measurement ToMeasurement(const msg::SensorSample& s) {
  model::Measurement m;
  m.seq = s.seq();
  m.t_s = s.t_s();
  m.errors = {s.e1_m(), s.e2_m(), s.e3_rad()};
  m.raw = {s.pot_linear_raw(), s.pot_angle_raw()};
  m.w_rw_rad_s = s.w_rw_rad_s();
  m.w_lw_rad_s = s.w_lw_rad_s();
  m.l_m = s.l_m();
  m.omega_r_rad_s = s.omega_r_rad_s();
  return m;
}

msg::Command ToCommandMsg(const model::Command& c, std::uint16_t robot_id,
                          std::uint64_t answers_seq, std::int64_t stamp_ns) {
  msg::Command m;
  m.robot_id(robot_id);
  m.seq(answers_seq);
  m.stamp_ns(stamp_ns);
  m.mode(c.mode == model::CommandMode::kTorque ? msg::TORQUE : msg::WHEEL_SPEED);
  m.tau_rw_nm(c.tau_nm(0));
  m.tau_lw_nm(c.tau_nm(1));
  m.w_rw_sp_rad_s(c.wheel_speed_sp_rad_s(0));
  m.w_lw_sp_rad_s(c.wheel_speed_sp_rad_s(1));
  m.ldot_m_s(c.torch_rate_m_s);
  m.flags(0);
  return m;
}

model::Command ToCommand(const msg::Command& m, bool* valid) {
  if (m.mode() != msg::TORQUE && m.mode() != msg::WHEEL_SPEED) {
    if (valid != nullptr) *valid = false;
    return model::SafeCommand();
  }
  if (valid != nullptr) *valid = true;
  model::Command c;
  c.mode = m.mode() == msg::TORQUE ? model::CommandMode::kTorque : model::CommandMode::kWheelSpeed;
  c.tau_nm = {m.tau_rw_nm(), m.tau_lw_nm()};
  c.wheel_speed_sp_rad_s = {m.w_rw_sp_rad_s(), m.w_lw_sp_rad_s()};
  c.torch_rate_m_s = m.ldot_m_s();
  return c;
}

}  // namespace wmr::codec
