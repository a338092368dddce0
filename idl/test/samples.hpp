#pragma once

// Test helpers: samples of every wmr::msg type filled from a seeded generator (every double a
// random bit pattern, so that a round trip that is not bit-exact shows), and bit-exact comparison.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "wmr/msg/wmr.h"

namespace wmr::msg::testing {

class SampleGen {
 public:
  explicit SampleGen(std::uint64_t seed) : rng_(seed) {}
  // Random bits, NaN excluded (a NaN would also round-trip bit-exactly through CDR, but keeping
  // it out lets the generated operator== agree with the bit comparison). The first few values
  // are the awkward ones: -0.0, the smallest subnormal, infinity, the largest double.
  double Double() {
    static constexpr double kSpecial[] = {-0.0, std::numeric_limits<double>::denorm_min(),
                                          std::numeric_limits<double>::infinity(),
                                          std::numeric_limits<double>::max()};
    if (n_ < std::size(kSpecial)) return kSpecial[n_++];
    for (;;) {
      const double d = std::bit_cast<double>(rng_());
      if (!std::isnan(d)) return d;
    }
  }
  std::uint64_t U64() { return rng_(); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(rng_()); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(rng_()); }
  std::int64_t I64() { return static_cast<std::int64_t>(rng_()); }
  bool Bool() { return (rng_() & 1U) != 0; }

 private:
  std::mt19937_64 rng_;
  std::size_t n_ = 0;
};

inline SensorSample MakeSensorSample(std::uint16_t robot_id, std::uint64_t seed) {
  SampleGen g(seed);
  SensorSample s;
  s.robot_id(robot_id);
  s.seq(g.U64());
  s.t_s(g.Double());
  s.stamp_ns(g.I64());
  s.e1_m(g.Double());
  s.e2_m(g.Double());
  s.e3_rad(g.Double());
  s.pot_linear_raw(static_cast<std::uint16_t>(g.U16() & 0x3FFU));
  s.pot_angle_raw(static_cast<std::uint16_t>(g.U16() & 0x3FFU));
  s.w_rw_rad_s(g.Double());
  s.w_lw_rad_s(g.Double());
  s.l_m(g.Double());
  s.omega_r_rad_s(g.Double());
  s.flags(g.U32());
  return s;
}

inline Command MakeCommand(std::uint16_t robot_id, std::uint64_t seed) {
  SampleGen g(seed);
  Command c;
  c.robot_id(robot_id);
  c.seq(g.U64());
  c.stamp_ns(g.I64());
  c.mode(g.Bool() ? CommandMode::WHEEL_SPEED : CommandMode::TORQUE);
  c.tau_rw_nm(g.Double());
  c.tau_lw_nm(g.Double());
  c.w_rw_sp_rad_s(g.Double());
  c.w_lw_sp_rad_s(g.Double());
  c.ldot_m_s(g.Double());
  c.flags(g.U32());
  return c;
}

inline GroundTruth MakeGroundTruth(std::uint16_t robot_id, std::uint64_t seed) {
  SampleGen g(seed);
  GroundTruth t;
  t.robot_id(robot_id);
  t.seq(g.U64());
  t.t_s(g.Double());
  t.stamp_ns(g.I64());
  t.x_m(g.Double());
  t.y_m(g.Double());
  t.phi_rad(g.Double());
  t.xw_m(g.Double());
  t.yw_m(g.Double());
  t.xr_m(g.Double());
  t.yr_m(g.Double());
  t.phir_rad(g.Double());
  t.l_m(g.Double());
  t.v_m_s(g.Double());
  t.w_rad_s(g.Double());
  t.w_rw_rad_s(g.Double());
  t.w_lw_rad_s(g.Double());
  t.e1_m(g.Double());
  t.e2_m(g.Double());
  t.e3_rad(g.Double());
  t.tau_rw_nm(g.Double());
  t.tau_lw_nm(g.Double());
  t.ldot_m_s(g.Double());
  t.v_weld_m_s(g.Double());
  t.f1(g.Double());
  t.f2(g.Double());
  t.safe_state(g.Bool());
  t.command_seq(g.U64());
  return t;
}

inline ControllerState MakeControllerState(std::uint16_t robot_id, std::uint64_t seed) {
  SampleGen g(seed);
  ControllerState c;
  c.robot_id(robot_id);
  c.seq(g.U64());
  c.t_s(g.Double());
  c.stamp_ns(g.I64());
  c.s1(g.Double());
  c.s2(g.Double());
  c.u1(g.Double());
  c.u2(g.Double());
  c.e1_dot(g.Double());
  c.e3_dot(g.Double());
  c.saturated(g.U32());
  return c;
}

inline Health MakeHealth(std::uint16_t robot_id, const std::string& process, std::uint64_t seed) {
  SampleGen g(seed);
  Health h;
  h.robot_id(robot_id);
  h.process(process);
  h.stamp_ns(g.I64());
  h.state(ProcessState::SAFE_STATE);
  h.cycles(g.U64());
  h.deadline_misses(g.U64());
  h.late_samples(g.U64());
  h.overruns(g.U64());
  h.liveliness_lost(g.U64());
  h.jitter_p50_us(g.Double());
  h.jitter_max_us(g.Double());
  h.message(std::string(256, 'm'));  // the bound, string<256>
  return h;
}

#define WMR_EXPECT_BITS(a, b, field)                                                              \
  EXPECT_EQ(std::bit_cast<std::uint64_t>((a).field()), std::bit_cast<std::uint64_t>((b).field())) \
      << #field

inline void ExpectBitEqual(const SensorSample& a, const SensorSample& b) {
  EXPECT_EQ(a.robot_id(), b.robot_id());
  EXPECT_EQ(a.seq(), b.seq());
  WMR_EXPECT_BITS(a, b, t_s);
  EXPECT_EQ(a.stamp_ns(), b.stamp_ns());
  WMR_EXPECT_BITS(a, b, e1_m);
  WMR_EXPECT_BITS(a, b, e2_m);
  WMR_EXPECT_BITS(a, b, e3_rad);
  EXPECT_EQ(a.pot_linear_raw(), b.pot_linear_raw());
  EXPECT_EQ(a.pot_angle_raw(), b.pot_angle_raw());
  WMR_EXPECT_BITS(a, b, w_rw_rad_s);
  WMR_EXPECT_BITS(a, b, w_lw_rad_s);
  WMR_EXPECT_BITS(a, b, l_m);
  WMR_EXPECT_BITS(a, b, omega_r_rad_s);
  EXPECT_EQ(a.flags(), b.flags());
}

inline void ExpectBitEqual(const Command& a, const Command& b) {
  EXPECT_EQ(a.robot_id(), b.robot_id());
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.stamp_ns(), b.stamp_ns());
  EXPECT_EQ(a.mode(), b.mode());
  WMR_EXPECT_BITS(a, b, tau_rw_nm);
  WMR_EXPECT_BITS(a, b, tau_lw_nm);
  WMR_EXPECT_BITS(a, b, w_rw_sp_rad_s);
  WMR_EXPECT_BITS(a, b, w_lw_sp_rad_s);
  WMR_EXPECT_BITS(a, b, ldot_m_s);
  EXPECT_EQ(a.flags(), b.flags());
}

inline void ExpectBitEqual(const GroundTruth& a, const GroundTruth& b) {
  EXPECT_EQ(a.robot_id(), b.robot_id());
  EXPECT_EQ(a.seq(), b.seq());
  WMR_EXPECT_BITS(a, b, t_s);
  EXPECT_EQ(a.stamp_ns(), b.stamp_ns());
  WMR_EXPECT_BITS(a, b, x_m);
  WMR_EXPECT_BITS(a, b, y_m);
  WMR_EXPECT_BITS(a, b, phi_rad);
  WMR_EXPECT_BITS(a, b, xw_m);
  WMR_EXPECT_BITS(a, b, yw_m);
  WMR_EXPECT_BITS(a, b, xr_m);
  WMR_EXPECT_BITS(a, b, yr_m);
  WMR_EXPECT_BITS(a, b, phir_rad);
  WMR_EXPECT_BITS(a, b, l_m);
  WMR_EXPECT_BITS(a, b, v_m_s);
  WMR_EXPECT_BITS(a, b, w_rad_s);
  WMR_EXPECT_BITS(a, b, w_rw_rad_s);
  WMR_EXPECT_BITS(a, b, w_lw_rad_s);
  WMR_EXPECT_BITS(a, b, e1_m);
  WMR_EXPECT_BITS(a, b, e2_m);
  WMR_EXPECT_BITS(a, b, e3_rad);
  WMR_EXPECT_BITS(a, b, tau_rw_nm);
  WMR_EXPECT_BITS(a, b, tau_lw_nm);
  WMR_EXPECT_BITS(a, b, ldot_m_s);
  WMR_EXPECT_BITS(a, b, v_weld_m_s);
  WMR_EXPECT_BITS(a, b, f1);
  WMR_EXPECT_BITS(a, b, f2);
  EXPECT_EQ(a.safe_state(), b.safe_state());
  EXPECT_EQ(a.command_seq(), b.command_seq());
}

inline void ExpectBitEqual(const ControllerState& a, const ControllerState& b) {
  EXPECT_EQ(a.robot_id(), b.robot_id());
  EXPECT_EQ(a.seq(), b.seq());
  WMR_EXPECT_BITS(a, b, t_s);
  EXPECT_EQ(a.stamp_ns(), b.stamp_ns());
  WMR_EXPECT_BITS(a, b, s1);
  WMR_EXPECT_BITS(a, b, s2);
  WMR_EXPECT_BITS(a, b, u1);
  WMR_EXPECT_BITS(a, b, u2);
  WMR_EXPECT_BITS(a, b, e1_dot);
  WMR_EXPECT_BITS(a, b, e3_dot);
  EXPECT_EQ(a.saturated(), b.saturated());
}

inline void ExpectBitEqual(const Health& a, const Health& b) {
  EXPECT_EQ(a.robot_id(), b.robot_id());
  EXPECT_EQ(std::string(a.process().c_str()), std::string(b.process().c_str()));
  EXPECT_EQ(a.stamp_ns(), b.stamp_ns());
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(a.cycles(), b.cycles());
  EXPECT_EQ(a.deadline_misses(), b.deadline_misses());
  EXPECT_EQ(a.late_samples(), b.late_samples());
  EXPECT_EQ(a.overruns(), b.overruns());
  EXPECT_EQ(a.liveliness_lost(), b.liveliness_lost());
  WMR_EXPECT_BITS(a, b, jitter_p50_us);
  WMR_EXPECT_BITS(a, b, jitter_max_us);
  EXPECT_EQ(std::string(a.message().c_str()), std::string(b.message().c_str()));
}

#undef WMR_EXPECT_BITS

}  // namespace wmr::msg::testing
