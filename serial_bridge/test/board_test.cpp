// The board's firmware core: the fixed-point law against the floating-point controller, and the
// session state machine of PROTOCOL.md section 3.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "board_constants.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/serial/codec.h"
#include "wmr_board.h"

namespace wmr::serial {
namespace {

struct Fixture {
  model::RobotParams robot;
  model::PotentiometerParams pot;
  control::ControllerParams params =
      control::PaperParams(control::Law::kControllableTorch, control::Switching::kSaturation);
  wmr_board_config cfg{};

  Fixture() {
    params.output = model::CommandMode::kWheelSpeed;
    cfg.roles = WMR_CAP_ROLE_ROBOT | WMR_CAP_ROLE_CONTROLLER;
    cfg.timeout_cycles = 5;
    cfg.recent_frames = 8;
    cfg.law = LawParamsFor(params, robot, pot);  // the emulator's constant table
  }
};

TEST(FixedPoint, SinAndCosMatchTheLibrary) {
  // Within the rotary pot's +-30 degrees the polynomials are exact to the Q8.24 resolution;
  // at +-0.8 rad the truncation (x^9 / 9!) shows.
  double worst_inner = 0, worst_outer = 0;
  for (double x = -0.8; x <= 0.8; x += 0.001) {
    const double err =
        std::max(std::abs(FromQ24(wmr_q24_sin(ToQ24(x))) - std::sin(x)),
                 std::abs(FromQ24(wmr_q24_one_minus_cos(ToQ24(x))) - (1 - std::cos(x))));
    (std::abs(x) <= 0.53 ? worst_inner : worst_outer) =
        std::max(std::abs(x) <= 0.53 ? worst_inner : worst_outer, err);
  }
  EXPECT_LT(worst_inner, 1e-7);
  EXPECT_LT(worst_outer, 5e-7);
}

TEST(FixedPoint, ScaledConversionsRoundToNearest) {
  EXPECT_EQ(wmr_q24_to_scaled16(wmr_q24_from_scaled(-1234, 1000), 1000), -1234);
  EXPECT_EQ(wmr_q24_to_scaled16(ToQ24(0.0015), 1000), 2);  // ties away from zero
  EXPECT_EQ(wmr_q24_to_scaled16(ToQ24(-0.0015), 1000), -2);
  EXPECT_EQ(wmr_q24_to_scaled16(ToQ24(100.0), 1000), INT16_MAX);  // clamped
}

// Seeded random inputs over the robot's range: the fixed-point law computes what the float
// controller computes on the same (wire-quantised) input, to well below one wire LSB.
TEST(FixedPointLaw, MatchesTheFloatControllerOnTheSameInput) {
  Fixture f;
  const model::RobotModel robot(f.robot);
  const control::SlidingModeController law(f.params, robot);
  control::ControllerMemory mem;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> adc(0, 1023);
  std::uniform_real_distribution<double> wheel(-1.0, 2.0), length(0.1, 0.3), omega(-0.05, 0.05);
  double d_wheel = 0, d_torch = 0, d_s1 = 0, d_s2 = 0, d_e = 0;
  for (int i = 0; i < 20000; ++i) {
    SimSensor s;
    s.adc_linear = static_cast<std::uint16_t>(adc(rng));
    s.adc_rotary = static_cast<std::uint16_t>(adc(rng));
    s.wheel_speed_right_rad_s = wheel(rng);
    s.wheel_speed_left_rad_s = wheel(rng);
    s.torch_length_m = length(rng);
    s.omega_ref_rad_s = omega(rng);
    wmr_msg w{};
    ASSERT_TRUE(IsEncoded(ToWire(Message{0, s}, w)));
    const SimSensor q = std::get<SimSensor>(FromWire(w).payload);  // what the board sees
    wmr_law_output out{};
    wmr_law_update(&f.cfg.law, &w.u.sim_sensor, &out);
    model::Measurement m;
    m.raw = {q.adc_linear, q.adc_rotary};
    m.errors = model::ErrorsFromPotentiometers(m.raw, f.pot);
    m.w_rw_rad_s = q.wheel_speed_right_rad_s;
    m.w_lw_rad_s = q.wheel_speed_left_rad_s;
    m.l_m = q.torch_length_m;
    m.omega_r_rad_s = q.omega_ref_rad_s;
    const control::ControllerOutput ref = law.Update(m, mem);
    d_wheel = std::max(
        {d_wheel, std::abs(FromQ24(out.wheel_right_sp) - ref.command.wheel_speed_sp_rad_s(0)),
         std::abs(FromQ24(out.wheel_left_sp) - ref.command.wheel_speed_sp_rad_s(1))});
    d_torch = std::max(d_torch, std::abs(FromQ24(out.torch_rate) - ref.command.torch_rate_m_s));
    d_s1 = std::max(d_s1, std::abs(FromQ24(out.s1) - ref.s1));
    d_s2 = std::max(d_s2, std::abs(FromQ24(out.s2) - ref.s2));
    d_e = std::max({d_e, std::abs(FromQ24(out.e1) - m.errors.e1_m),
                    std::abs(FromQ24(out.e2) - m.errors.e2_m),
                    std::abs(FromQ24(out.e3) - m.errors.e3_rad)});
  }
  std::printf(
      "largest |fixed - float|: wheel set-point %.3g rad/s, torch rate %.3g m/s, s1 %.3g "
      "m/s, s2 %.3g rad/s, errors %.3g\n",
      d_wheel, d_torch, d_s1, d_s2, d_e);
  EXPECT_LT(d_wheel, 0.1 * kWheelSpeedLsbRadS);
  EXPECT_LT(d_torch, 0.1 * kTorchRateLsbMS);
  EXPECT_LT(d_s1, 0.1 * kS1LsbMS);
  EXPECT_LT(d_s2, 0.1 * kS2LsbRadS);
  EXPECT_LT(d_e, 1e-6);
}

// ---- the session ------------------------------------------------------------------------------

wmr_msg Hello(std::uint8_t role, std::uint16_t nonce) {
  wmr_msg m{};
  m.version = WMR_LINK_VERSION;
  m.id = WMR_MSG_HELLO;
  m.u.hello = {role, 10, nonce};
  return m;
}

wmr_msg Setpoint(std::uint8_t answers, bool enable, std::int16_t right = 500) {
  wmr_msg m{};
  m.version = WMR_LINK_VERSION;
  m.id = WMR_MSG_SETPOINT;
  m.u.setpoint.wheel_right_mrad_s = right;
  m.u.setpoint.wheel_left_mrad_s = 400;
  m.u.setpoint.answers = answers;
  m.u.setpoint.flags = enable ? WMR_SETPOINT_ENABLE : 0;
  return m;
}

struct Session {
  Fixture f;
  wmr_board b{};
  wmr_board_inputs in{};
  wmr_msg out{};
  Session() {
    wmr_board_init(&b, &f.cfg);
    wmr_msg hello = Hello(WMR_ROLE_ROBOT, 77);
    EXPECT_EQ(wmr_board_on_frame(&b, &hello, &out), 1);
    EXPECT_EQ(out.id, WMR_MSG_HELLO_ACK);
    EXPECT_EQ(out.u.hello_ack.nonce, 77);
    EXPECT_EQ(out.u.hello_ack.result, WMR_HELLO_OK);
    EXPECT_EQ(out.seq, 0);
  }
  std::uint8_t Report() {
    EXPECT_EQ(wmr_board_cycle(&b, &in, &out), 1);
    EXPECT_EQ(out.id, WMR_MSG_SENSOR_REPORT);
    return out.seq;
  }
  void Feed(const wmr_msg& m) {
    wmr_msg reply{};
    wmr_board_on_frame(&b, &m, &reply);
  }
};

TEST(BoardSession, SafeUntilEnabledThenFollowsSetpoints) {
  Session s;
  const std::uint8_t r = s.Report();
  EXPECT_TRUE(s.out.u.sensor_report.status & WMR_STATUS_SAFE_STATE);
  EXPECT_TRUE(s.out.u.sensor_report.status & WMR_STATUS_HANDSHAKEN);
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 0);
  EXPECT_EQ(s.b.active.wheel_right_mrad_s, 500);
  s.Report();
  EXPECT_TRUE(s.out.u.sensor_report.status & WMR_STATUS_ENABLED);
}

TEST(BoardSession, TimeoutAfterFiveCyclesAndResumeOnlyAfterASafeReport) {
  Session s;
  std::uint8_t r = s.Report();
  s.Feed(Setpoint(r, true));
  const std::uint8_t before_safe = s.Report();  // cycle 1 without a set-point: stale
  EXPECT_TRUE(s.out.u.sensor_report.status & WMR_STATUS_STALE_INPUT);
  EXPECT_FALSE(s.out.u.sensor_report.status & WMR_STATUS_SAFE_STATE);
  for (int i = 0; i < 3; ++i) s.Report();
  EXPECT_EQ(s.b.safe, 0);
  r = s.Report();  // the 5th cycle: safe
  EXPECT_EQ(s.b.safe, 1);
  EXPECT_TRUE(s.out.u.sensor_report.status & WMR_STATUS_SAFE_STATE);
  EXPECT_FALSE(s.out.u.sensor_report.status & WMR_STATUS_LINK_OK);
  EXPECT_EQ(s.b.active.wheel_right_mrad_s, 0);
  // A late set-point computed from a report sent before the safe state does not re-enable.
  s.Feed(Setpoint(before_safe, true));
  EXPECT_EQ(s.b.safe, 1);
  // One computed from the report that announced the safe state does.
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 0);
}

TEST(BoardSession, EnableZeroAndEstop) {
  Session s;
  std::uint8_t r = s.Report();
  s.Feed(Setpoint(r, true));
  r = s.Report();
  s.Feed(Setpoint(r, false));
  EXPECT_EQ(s.b.safe, 1);
  r = s.Report();
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 0);
  wmr_msg estop{};
  estop.version = WMR_LINK_VERSION;
  estop.id = WMR_MSG_ESTOP;
  estop.u.fault.reason = WMR_REASON_OPERATOR;
  s.Feed(estop);
  EXPECT_EQ(s.b.safe, 1);
  r = s.Report();
  EXPECT_TRUE(s.out.u.sensor_report.faults & WMR_FAULT_ESTOP);
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 1);  // latched
  s.Feed(Hello(WMR_ROLE_ROBOT, 78));
  r = s.Report();
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 0);
}

TEST(BoardSession, RefusesAStaleAnswerAndAnUnsupportedRole) {
  Session s;
  const std::uint8_t old = s.Report();
  for (int i = 0; i < 10; ++i) s.Report();
  s.Feed(Setpoint(old, true));
  EXPECT_EQ(s.b.safe, 1);
  EXPECT_EQ(s.b.counters.setpoints_refused, 1u);

  Fixture f;
  f.cfg.roles = WMR_CAP_ROLE_ROBOT;
  wmr_board b{};
  wmr_board_init(&b, &f.cfg);
  wmr_msg hello = Hello(WMR_ROLE_CONTROLLER, 1), reply{};
  ASSERT_EQ(wmr_board_on_frame(&b, &hello, &reply), 1);
  EXPECT_EQ(reply.u.hello_ack.result, WMR_HELLO_ROLE_UNSUPPORTED);
  EXPECT_EQ(reply.u.hello_ack.role, WMR_ROLE_NONE);
}

TEST(BoardSession, HeartbeatBeforeHelloAndAnswersHeartbeat) {
  Fixture f;
  wmr_board b{};
  wmr_board_init(&b, &f.cfg);
  wmr_msg out{};
  int beats = 0;
  for (int i = 0; i < 30; ++i) beats += wmr_board_cycle(&b, nullptr, &out);
  EXPECT_EQ(beats, 3);  // every 100 ms
  EXPECT_FALSE(out.u.heartbeat.status & WMR_STATUS_HANDSHAKEN);
  wmr_msg hb{};
  hb.version = WMR_LINK_VERSION;
  hb.id = WMR_MSG_HEARTBEAT;
  ASSERT_EQ(wmr_board_on_frame(&b, &hb, &out), 1);
  EXPECT_EQ(out.id, WMR_MSG_HEARTBEAT);
}

TEST(BoardSession, WatchdogTripSendsOneUnlatchedFault) {
  Session s;
  std::uint8_t r = s.Report();
  s.Feed(Setpoint(r, true));
  wmr_msg fault{};
  EXPECT_EQ(wmr_board_take_fault(&s.b, &fault), 0);  // driving: nothing to report
  for (int i = 0; i < 4; ++i) {
    s.Report();
    EXPECT_EQ(wmr_board_take_fault(&s.b, &fault), 0);
  }
  r = s.Report();  // the 5th silent cycle: safe state, and a FAULT after the report
  EXPECT_EQ(s.b.safe, 1);
  ASSERT_EQ(wmr_board_take_fault(&s.b, &fault), 1);
  EXPECT_EQ(fault.id, WMR_MSG_FAULT);
  EXPECT_EQ(fault.u.fault.reason, WMR_REASON_LINK_TIMEOUT);
  EXPECT_EQ(fault.u.fault.cycle, s.b.cycle);
  EXPECT_EQ(fault.seq, static_cast<std::uint8_t>(r + 1));
  EXPECT_EQ(wmr_board_take_fault(&s.b, &fault), 0);  // once
  for (int i = 0; i < 20; ++i) {
    s.Report();
    EXPECT_EQ(wmr_board_take_fault(&s.b, &fault), 0);  // not again while the silence lasts
  }
  EXPECT_EQ(s.b.counters.faults, 1u);
  // Not latched: a set-point answering a report sent in the safe state enables again.
  r = s.Report();
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 0);
  EXPECT_EQ(s.b.latched, 0);
}

TEST(BoardSession, HardwareFaultIsLatchedAndReportedOnce) {
  Session s;
  std::uint8_t r = s.Report();
  s.Feed(Setpoint(r, true));
  s.in.faults = WMR_FAULT_SERVO_LEFT;
  r = s.Report();
  EXPECT_EQ(s.b.safe, 1);
  EXPECT_TRUE(s.out.u.sensor_report.faults & WMR_FAULT_ESTOP);
  wmr_msg fault{};
  ASSERT_EQ(wmr_board_take_fault(&s.b, &fault), 1);
  EXPECT_EQ(fault.u.fault.reason, WMR_REASON_SERVO);
  EXPECT_EQ(fault.u.fault.detail, 2);
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 1);  // latched
  r = s.Report();
  EXPECT_EQ(wmr_board_take_fault(&s.b, &fault), 0);  // still the same fault: not again
  // A new HELLO unlatches; the fault, still present, latches again at the next cycle.
  s.Feed(Hello(WMR_ROLE_ROBOT, 79));
  r = s.Report();
  ASSERT_EQ(wmr_board_take_fault(&s.b, &fault), 1);
  EXPECT_EQ(s.b.latched, 1);
  // Cleared: the next HELLO and an enabled set-point drive again.
  s.in.faults = 0;
  s.Feed(Hello(WMR_ROLE_ROBOT, 80));
  r = s.Report();
  EXPECT_EQ(wmr_board_take_fault(&s.b, &fault), 0);
  s.Feed(Setpoint(r, true));
  EXPECT_EQ(s.b.safe, 0);
}

}  // namespace
}  // namespace wmr::serial
