#include "wmr/plant/truth_codec.hpp"

namespace wmr::plant {

msg::GroundTruth ToGroundTruthMsg(const GroundTruth& g, const StepReport& r, std::uint16_t robot_id,
                                  std::int64_t stamp_ns, bool safe, std::uint64_t command_seq) {
  msg::GroundTruth m;
  m.robot_id(robot_id);
  m.seq(g.seq);
  m.t_s(g.t_s);
  m.stamp_ns(stamp_ns);
  m.x_m(g.state.x_m);
  m.y_m(g.state.y_m);
  m.phi_rad(g.state.phi_rad);
  m.xw_m(g.weld.x_m);
  m.yw_m(g.weld.y_m);
  m.xr_m(g.reference.pose.x_m);
  m.yr_m(g.reference.pose.y_m);
  m.phir_rad(g.reference.pose.phi_rad);
  m.l_m(g.state.l_m);
  m.v_m_s(g.v_m_s);
  m.w_rad_s(g.omega_rad_s);
  m.w_rw_rad_s(g.state.w_rw_rad_s);
  m.w_lw_rad_s(g.state.w_lw_rad_s);
  m.e1_m(g.errors.e1_m);
  m.e2_m(g.errors.e2_m);
  m.e3_rad(g.errors.e3_rad);
  m.tau_rw_nm(r.tau_nm(0));
  m.tau_lw_nm(r.tau_nm(1));
  m.ldot_m_s(r.torch_rate_m_s);
  m.v_weld_m_s(r.v_weld_m_s);
  m.f1(r.f(0));
  m.f2(r.f(1));
  m.safe_state(safe);
  m.command_seq(command_seq);
  return m;
}

TruthSample TruthFromMsg(const msg::GroundTruth& m) {
  TruthSample s;
  GroundTruth& g = s.truth;
  g.seq = m.seq();
  g.t_s = m.t_s();
  g.state.x_m = m.x_m();
  g.state.y_m = m.y_m();
  g.state.phi_rad = m.phi_rad();
  g.state.l_m = m.l_m();
  g.state.w_rw_rad_s = m.w_rw_rad_s();
  g.state.w_lw_rad_s = m.w_lw_rad_s();
  g.weld.x_m = m.xw_m();
  g.weld.y_m = m.yw_m();
  g.reference.pose.x_m = m.xr_m();
  g.reference.pose.y_m = m.yr_m();
  g.reference.pose.phi_rad = m.phir_rad();
  g.errors.e1_m = m.e1_m();
  g.errors.e2_m = m.e2_m();
  g.errors.e3_rad = m.e3_rad();
  g.v_m_s = m.v_m_s();
  g.omega_rad_s = m.w_rad_s();
  StepReport& r = s.applied;
  r.tau_nm = {m.tau_rw_nm(), m.tau_lw_nm()};
  r.torch_rate_m_s = m.ldot_m_s();
  r.v_weld_m_s = m.v_weld_m_s();
  r.f = {m.f1(), m.f2()};
  return s;
}

}  // namespace wmr::plant
