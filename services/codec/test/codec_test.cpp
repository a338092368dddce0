#include "wmr/codec/codec.hpp"
#include "wmr/codec/health.hpp"

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>
#include <limits>
#include <vector>

namespace wmr::codec {
namespace {

// Serialise through CDR and back, as a sample crosses DDS.
template <typename T>
T ThroughCdr(const T& in) {
  std::vector<char> buf(T::getMaxCdrSerializedSize() + 16);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr ser(fb);
  in.serialize(ser);
  eprosima::fastcdr::FastBuffer fb2(buf.data(), buf.size());
  eprosima::fastcdr::Cdr des(fb2);
  T out;
  out.deserialize(des);
  return out;
}

TEST(Codec, MeasurementRoundTripsBitExactly) {
  model::Measurement m;
  m.seq = 1234567;
  m.t_s = 12.34;
  m.errors = {0.1 / 3.0, -std::nextafter(0.007, 1.0), -0.2617993877991494};
  m.raw = {1023, 17};
  m.w_rw_rad_s = 0.3 + 1e-17;
  m.w_lw_rad_s = -1.0 / 7.0;
  m.l_m = 0.2;
  m.omega_r_rad_s = 0.03;
  const msg::SensorSample s = ThroughCdr(ToSensorSample(m, 7, 99));
  EXPECT_EQ(s.robot_id(), 7);
  EXPECT_EQ(s.stamp_ns(), 99);
  const model::Measurement back = ToMeasurement(s);
  EXPECT_EQ(back.seq, m.seq);
  EXPECT_EQ(back.t_s, m.t_s);
  EXPECT_EQ(back.errors.e1_m, m.errors.e1_m);
  EXPECT_EQ(back.errors.e2_m, m.errors.e2_m);
  EXPECT_EQ(back.errors.e3_rad, m.errors.e3_rad);
  EXPECT_EQ(back.raw.linear_raw, 1023);
  EXPECT_EQ(back.raw.angle_raw, 17);
  EXPECT_EQ(back.w_rw_rad_s, m.w_rw_rad_s);
  EXPECT_EQ(back.w_lw_rad_s, m.w_lw_rad_s);
  EXPECT_EQ(back.l_m, m.l_m);
  EXPECT_EQ(back.omega_r_rad_s, m.omega_r_rad_s);
}

TEST(Codec, CommandRoundTrips) {
  model::Command c;
  c.mode = model::CommandMode::kWheelSpeed;
  c.tau_nm = {0.125, -1.0 / 3.0};
  c.wheel_speed_sp_rad_s = {0.3, 0.1};
  c.torch_rate_m_s = 0.0123;
  const msg::Command m = ThroughCdr(ToCommandMsg(c, 2, 55, 7));
  EXPECT_EQ(m.seq(), 55u);
  bool valid = false;
  const model::Command back = ToCommand(m, &valid);
  EXPECT_TRUE(valid);
  EXPECT_EQ(back.mode, model::CommandMode::kWheelSpeed);
  EXPECT_EQ(back.tau_nm, c.tau_nm);
  EXPECT_EQ(back.wheel_speed_sp_rad_s, c.wheel_speed_sp_rad_s);
  EXPECT_EQ(back.torch_rate_m_s, c.torch_rate_m_s);
}

TEST(Codec, NaNCommandIsCarriedForTheReceiverToReject) {
  model::Command c;
  c.tau_nm = {std::numeric_limits<double>::quiet_NaN(), 0.0};
  const model::Command back = ToCommand(ThroughCdr(ToCommandMsg(c, 1, 0, 0)));
  EXPECT_FALSE(model::IsFinite(back));
}

TEST(Codec, UnknownModeGivesTheSafeCommand) {
  msg::Command m;
  m.mode(static_cast<msg::CommandMode>(7));
  m.tau_rw_nm(1.0);
  bool valid = true;
  const model::Command c = ToCommand(m, &valid);
  EXPECT_FALSE(valid);
  EXPECT_EQ(c.mode, model::CommandMode::kWheelSpeed);
  EXPECT_EQ(c.wheel_speed_sp_rad_s, model::Vec2::Zero());
}

TEST(HealthCodec, EveryFigureInItsField) {
  HealthFigures f;
  f.cycles = 1;
  f.deadline_misses = 2;
  f.late_samples = 3;
  f.overruns = 4;
  f.liveliness_lost = 5;
  f.jitter_p50_us = 6.5;
  f.jitter_max_us = 7.5;
  const msg::Health h = ToHealthMsg("wmr-plant", 9, 123, msg::SAFE_STATE, f, "why");
  EXPECT_EQ(h.process(), "wmr-plant");
  EXPECT_EQ(h.robot_id(), 9);
  EXPECT_EQ(h.stamp_ns(), 123);
  EXPECT_EQ(h.state(), msg::SAFE_STATE);
  EXPECT_EQ(h.cycles(), 1u);
  EXPECT_EQ(h.deadline_misses(), 2u);
  EXPECT_EQ(h.late_samples(), 3u);
  EXPECT_EQ(h.overruns(), 4u);
  EXPECT_EQ(h.liveliness_lost(), 5u);
  EXPECT_EQ(h.jitter_p50_us(), 6.5);
  EXPECT_EQ(h.jitter_max_us(), 7.5);
  EXPECT_EQ(h.message(), "why");
}

// The message field holds 255 bytes: a longer message is cut, never inside a UTF-8 character,
// and says it was cut; it still fits the bounded string (a longer one would fail to serialise).
TEST(HealthCodec, LongMessageIsCutAtACharacterBoundary) {
  std::string m(252, 'a');
  m += "\xc2\xb0 and more";  // a degree sign straddling the cut
  const msg::Health h = ToHealthMsg("p", 1, 0, msg::RUNNING, {}, m);
  EXPECT_LE(h.message().size(), 255u);
  EXPECT_EQ(h.message(), std::string(252, 'a') + "...");
  const std::string exact(255, 'b');
  EXPECT_EQ(ToHealthMsg("p", 1, 0, msg::RUNNING, {}, exact).message(), exact);
}

}  // namespace
}  // namespace wmr::codec
