#include "wmr/plant/truth_codec.hpp"

#include <gtest/gtest.h>

namespace wmr::plant {
namespace {

TEST(TruthCodec, EveryFieldComesFromItsSource) {
  PlantSimulator sim{PlantSetup{}};
  PlantCommand c;
  c.tau_nm = {0.01, 0.02};
  c.torch_rate_m_s = 0.003;
  sim.Advance(c, 0.01);
  const GroundTruth g = sim.Truth();
  const StepReport r = sim.Preview(c, 0.01);
  const msg::GroundTruth m = ToGroundTruthMsg(g, r, 3, 77, true, 41);
  EXPECT_EQ(m.robot_id(), 3);
  EXPECT_EQ(m.seq(), 1u);
  EXPECT_EQ(m.stamp_ns(), 77);
  EXPECT_EQ(m.t_s(), g.t_s);
  EXPECT_EQ(m.x_m(), g.state.x_m);
  EXPECT_EQ(m.phi_rad(), g.state.phi_rad);
  EXPECT_EQ(m.xw_m(), g.weld.x_m);
  EXPECT_EQ(m.yr_m(), g.reference.pose.y_m);
  EXPECT_EQ(m.l_m(), g.state.l_m);
  EXPECT_EQ(m.v_m_s(), g.v_m_s);
  EXPECT_EQ(m.w_lw_rad_s(), g.state.w_lw_rad_s);
  EXPECT_EQ(m.e2_m(), g.errors.e2_m);
  EXPECT_EQ(m.tau_lw_nm(), r.tau_nm(1));
  EXPECT_EQ(m.ldot_m_s(), r.torch_rate_m_s);
  EXPECT_EQ(m.v_weld_m_s(), r.v_weld_m_s);
  EXPECT_EQ(m.f2(), r.f(1));
  EXPECT_TRUE(m.safe_state());
  EXPECT_EQ(m.command_seq(), 41u);
}

// The inverse gives back every field the message carries, bit for bit, and leaves the rest zero.
TEST(TruthCodec, FromMsgInvertsEveryWireField) {
  PlantSimulator sim{PlantSetup{}};
  PlantCommand c;
  c.tau_nm = {0.01, -0.02};
  c.torch_rate_m_s = 0.003;
  for (int i = 0; i < 7; ++i) sim.Advance(c, 0.01);
  const GroundTruth g = sim.Truth();
  const StepReport r = sim.Preview(c, 0.01);
  const TruthSample back = TruthFromMsg(ToGroundTruthMsg(g, r, 3, 77, false, 6));
  const GroundTruth& b = back.truth;
  EXPECT_EQ(b.seq, g.seq);
  EXPECT_EQ(b.t_s, g.t_s);
  EXPECT_EQ(b.state.x_m, g.state.x_m);
  EXPECT_EQ(b.state.y_m, g.state.y_m);
  EXPECT_EQ(b.state.phi_rad, g.state.phi_rad);
  EXPECT_EQ(b.state.l_m, g.state.l_m);
  EXPECT_EQ(b.state.w_rw_rad_s, g.state.w_rw_rad_s);
  EXPECT_EQ(b.state.w_lw_rad_s, g.state.w_lw_rad_s);
  EXPECT_EQ(b.weld.x_m, g.weld.x_m);
  EXPECT_EQ(b.weld.y_m, g.weld.y_m);
  EXPECT_EQ(b.reference.pose.x_m, g.reference.pose.x_m);
  EXPECT_EQ(b.reference.pose.y_m, g.reference.pose.y_m);
  EXPECT_EQ(b.reference.pose.phi_rad, g.reference.pose.phi_rad);
  EXPECT_EQ(b.errors.e1_m, g.errors.e1_m);
  EXPECT_EQ(b.errors.e2_m, g.errors.e2_m);
  EXPECT_EQ(b.errors.e3_rad, g.errors.e3_rad);
  EXPECT_EQ(b.v_m_s, g.v_m_s);
  EXPECT_EQ(b.omega_rad_s, g.omega_rad_s);
  EXPECT_EQ(back.applied.tau_nm, r.tau_nm);
  EXPECT_EQ(back.applied.torch_rate_m_s, r.torch_rate_m_s);
  EXPECT_EQ(back.applied.v_weld_m_s, r.v_weld_m_s);
  EXPECT_EQ(back.applied.f, r.f);
  EXPECT_EQ(b.state.theta_rw_rad, 0.0);  // not on the wire
  EXPECT_NE(g.state.theta_rw_rad, 0.0);
}

}  // namespace
}  // namespace wmr::plant
