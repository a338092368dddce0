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

}  // namespace
}  // namespace wmr::plant
