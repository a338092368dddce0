// Live parameters on the board's firmware core (PARAM_SET / PARAM_ACK, PROTOCOL.md 2): applied
// whole at a sample boundary, at the requested sample, checked again on the board, answered
// once; and the host's conversion into the board's format (board_constants). The expected
// outputs come from the board's law run with a constant table built from the changed
// parameters (LawParamsFor), not from the code that applies the change.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "board_constants.hpp"
#include "same_law.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr_board.h"

namespace wmr::serial {
namespace {

constexpr std::uint32_t kNext = WMR_PARAM_APPLY_NEXT;

control::ControllerParams Paper() {
  control::ControllerParams p =
      control::PaperParams(control::Law::kControllableTorch, control::Switching::kSaturation);
  p.output = model::CommandMode::kWheelSpeed;
  return p;
}

wmr_law_params Table(const control::ControllerParams& p) {
  return LawParamsFor(p, model::RobotParams{}, model::PotentiometerParams{});
}

wmr_msg Frame(std::uint8_t id, std::uint8_t seq = 0) {
  wmr_msg m{};
  m.version = WMR_LINK_VERSION;
  m.id = id;
  m.seq = seq;
  return m;
}

wmr_msg Set(std::uint16_t request, std::uint8_t param, std::int32_t value, std::uint32_t at = kNext,
            bool more = false) {
  wmr_msg m = Frame(WMR_MSG_PARAM_SET);
  m.u.param_set = {request, at, param, static_cast<std::uint8_t>(more ? WMR_PARAM_MORE : 0), value};
  return m;
}

// A sample with all three errors non-zero (every gain shows in the answer).
wmr_sim_sensor Input(int k) {
  wmr_sim_sensor s{};
  s.adc_linear = static_cast<std::uint16_t>(430 + (k * 11) % 150);
  s.adc_rotary = static_cast<std::uint16_t>(470 + (k * 5) % 80);
  s.wheel_right_mrad_s = static_cast<std::int16_t>(900 + 10 * (k % 13));
  s.wheel_left_mrad_s = 800;
  s.torch_length_10um = 20000;
  s.omega_ref_100urad_s = 100;
  return s;
}

// The board's answer to Input(k) with constants `law` (the law is memoryless).
wmr_board_setpoint Expected(const wmr_law_params& law, int k) {
  const wmr_sim_sensor in = Input(k);
  wmr_law_output out{};
  wmr_law_update(&law, &in, &out);
  wmr_board_setpoint w{};
  wmr_law_to_wire(&out, &w);
  return w;
}

bool SameCommand(const wmr_board_setpoint& a, const wmr_board_setpoint& b) {
  return a.wheel_right_mrad_s == b.wheel_right_mrad_s &&
         a.wheel_left_mrad_s == b.wheel_left_mrad_s && a.torch_rate_2um_s == b.torch_rate_2um_s &&
         a.s1_100um_s == b.s1_100um_s && a.s2_mrad_s == b.s2_mrad_s;
}

struct Board {
  wmr_board b{};
  wmr_law_params initial{};
  int samples = 0;
  std::vector<wmr_msg> acks;          // every PARAM_ACK, in order
  std::vector<int> ack_after_sample;  // samples answered before each ACK was taken

  explicit Board(bool live = true, std::uint8_t role = WMR_ROLE_CONTROLLER) {
    wmr_board_config cfg{};
    cfg.roles = WMR_CAP_ROLE_ROBOT | WMR_CAP_ROLE_CONTROLLER;
    cfg.timeout_cycles = 5;
    cfg.recent_frames = 8;
    cfg.live_params = live ? 1 : 0;
    cfg.law = Table(Paper());
    initial = cfg.law;
    wmr_board_init(&b, &cfg);
    Hello(role);
  }
  wmr_msg Hello(std::uint8_t role = WMR_ROLE_CONTROLLER) {
    wmr_msg h = Frame(WMR_MSG_HELLO), reply{};
    h.u.hello = {role, 10, 42};
    EXPECT_EQ(wmr_board_on_frame(&b, &h, &reply), 1);
    return reply;
  }
  void Feed(const wmr_msg& m) {
    wmr_msg reply{};
    EXPECT_EQ(wmr_board_on_frame(&b, &m, &reply), 0);  // PARAM_SET has no direct reply
    TakeAck();
  }
  // One SIM_SENSOR (frame seq = sample number mod 256); returns the board's answer.
  wmr_board_setpoint Sample() {
    wmr_msg in = Frame(WMR_MSG_SIM_SENSOR, static_cast<std::uint8_t>(samples));
    in.u.sim_sensor = Input(samples);
    wmr_msg reply{};
    EXPECT_EQ(wmr_board_on_frame(&b, &in, &reply), 1);
    EXPECT_EQ(reply.id, WMR_MSG_BOARD_SETPOINT);
    ++samples;
    TakeAck();
    return reply.u.board_setpoint;
  }
  void TakeAck() {
    wmr_msg ack{};
    while (wmr_board_take_param_ack(&b, &ack)) {
      EXPECT_EQ(ack.id, WMR_MSG_PARAM_ACK);
      acks.push_back(ack);
      ack_after_sample.push_back(samples);
    }
  }
};

TEST(BoardParams, AnnouncedOnlyWhenTheBoardHasThem) {
  Board with(true), without(false);
  EXPECT_TRUE(with.Hello().u.hello_ack.capabilities & WMR_CAP_PARAM_SET);
  EXPECT_FALSE(without.Hello().u.hello_ack.capabilities & WMR_CAP_PARAM_SET);
  // Without them PARAM_SET is ignored like an unknown id: no answer, nothing changed.
  without.Feed(Set(1, WMR_PARAM_K1, ToQ24(9.0)));
  for (int i = 0; i < 5; ++i) without.Sample();
  EXPECT_TRUE(without.acks.empty());
  EXPECT_TRUE(SameLaw(without.b.cfg.law, without.initial));
}

TEST(BoardParams, AppliedBeforeTheRequestedSampleNotBefore) {
  Board bd;
  control::ControllerParams p = Paper();
  p.gains.k1 *= 2.5;
  const wmr_law_params next = Table(p);
  for (int i = 0; i < 3; ++i) bd.Sample();
  bd.Feed(Set(300, WMR_PARAM_K1, next.k1, /*at=*/7));
  EXPECT_TRUE(bd.acks.empty());  // valid: answered when applied
  int differ = 0;
  for (int k = 3; k < 15; ++k) {
    const wmr_board_setpoint got = bd.Sample();
    const wmr_board_setpoint want = Expected(k < 7 ? bd.initial : next, k);
    EXPECT_TRUE(SameCommand(got, want)) << "sample " << k;
    if (k >= 7 && !SameCommand(Expected(bd.initial, k), want)) ++differ;
  }
  EXPECT_EQ(differ, 8);  // the change shows in every answer from sample 7 on
  ASSERT_EQ(bd.acks.size(), 1u);
  EXPECT_EQ(bd.ack_after_sample[0], 8);  // after the BOARD_SETPOINT of sample 7
  const wmr_param_ack& a = bd.acks[0].u.param_ack;
  EXPECT_EQ(a.request_id, 300);
  EXPECT_EQ(a.status, WMR_PARAM_OK);
  EXPECT_EQ(a.applied_seq, 7u);
  EXPECT_EQ(a.answers, 7);  // the SIM_SENSOR frame of sample 7
  EXPECT_EQ(a.flags, 0);
  EXPECT_EQ(bd.b.counters.params_applied, 1u);
}

TEST(BoardParams, ABatchIsAppliedWholeAtOneBoundary) {
  Board bd;
  control::ControllerParams p = Paper();
  p.gains.k3 *= 2;
  p.gains.p2 *= 0.5;
  p.switching = control::Switching::kSign;
  const wmr_law_params next = Table(p);
  bd.Feed(Set(8, WMR_PARAM_K3, next.k3, kNext, true));
  bd.Feed(Set(8, WMR_PARAM_P2, next.p2, kNext, true));
  // Samples between the parts of a batch see none of it.
  EXPECT_TRUE(SameCommand(bd.Sample(), Expected(bd.initial, 0)));
  bd.Feed(Set(8, WMR_PARAM_SWITCHING, 1, kNext, false));
  EXPECT_TRUE(SameCommand(bd.Sample(), Expected(next, 1)));
  EXPECT_TRUE(SameLaw(bd.b.cfg.law, next));
  ASSERT_EQ(bd.acks.size(), 1u);
  EXPECT_EQ(bd.acks[0].u.param_ack.applied_seq, 1u);
}

TEST(BoardParams, RefusalsLeaveTheLawUnchanged) {
  struct Case {
    std::uint8_t param;
    std::int32_t value;
    std::uint8_t status;
  };
  const Case cases[] = {
      {WMR_PARAM_K1, -1, WMR_PARAM_OUT_OF_RANGE},
      {WMR_PARAM_Q2, INT32_MIN, WMR_PARAM_OUT_OF_RANGE},
      {WMR_PARAM_THETA, 0, WMR_PARAM_OUT_OF_RANGE},
      {WMR_PARAM_THETA, ToQ24(1.0 / 200.0), WMR_PARAM_OUT_OF_RANGE},  // 1/theta beyond Q8.24
      {WMR_PARAM_THETA, -ToQ24(0.1), WMR_PARAM_OUT_OF_RANGE},
      {WMR_PARAM_SWITCHING, 2, WMR_PARAM_OUT_OF_RANGE},
      {0, 0, WMR_PARAM_UNKNOWN},
      {WMR_PARAM_COUNT + 1, 0, WMR_PARAM_UNKNOWN},
  };
  std::uint16_t id = 1;
  for (const Case& c : cases) {
    Board bd;
    // A good first part of the same batch is dropped with the bad one.
    bd.Feed(Set(id, WMR_PARAM_K22, ToQ24(7.0), kNext, true));
    bd.Feed(Set(id, c.param, c.value));
    ASSERT_EQ(bd.acks.size(), 1u) << int(c.param);
    EXPECT_EQ(bd.acks[0].u.param_ack.request_id, id);
    EXPECT_EQ(bd.acks[0].u.param_ack.status, c.status) << int(c.param) << " " << c.value;
    EXPECT_EQ(bd.acks[0].u.param_ack.applied_seq, 0xFFFFFFFFu);
    for (int k = 0; k < 4; ++k) EXPECT_TRUE(SameCommand(bd.Sample(), Expected(bd.initial, k)));
    EXPECT_TRUE(SameLaw(bd.b.cfg.law, bd.initial));
    EXPECT_EQ(bd.acks.size(), 1u);  // nothing applied later
    ++id;
  }
}

TEST(BoardParams, TooLateNotNowAndBusy) {
  Board bd;
  for (int i = 0; i < 5; ++i) bd.Sample();
  bd.Feed(Set(1, WMR_PARAM_K1, ToQ24(1.0), /*at=*/4));
  ASSERT_EQ(bd.acks.size(), 1u);
  EXPECT_EQ(bd.acks[0].u.param_ack.status, WMR_PARAM_TOO_LATE);
  // One request at a time: a second while the first waits for its sample is refused.
  bd.Feed(Set(2, WMR_PARAM_K1, ToQ24(1.0), /*at=*/100));
  bd.Feed(Set(3, WMR_PARAM_K3, ToQ24(1.0)));
  ASSERT_EQ(bd.acks.size(), 2u);
  EXPECT_EQ(bd.acks[1].u.param_ack.request_id, 3);
  EXPECT_EQ(bd.acks[1].u.param_ack.status, WMR_PARAM_INVALID);
  // The robot role runs no law; an ESTOP latch refuses too.
  Board robot(true, WMR_ROLE_ROBOT);
  robot.Feed(Set(4, WMR_PARAM_K1, ToQ24(1.0)));
  ASSERT_EQ(robot.acks.size(), 1u);
  EXPECT_EQ(robot.acks[0].u.param_ack.status, WMR_PARAM_INVALID);
  Board latched;
  wmr_msg estop = Frame(WMR_MSG_ESTOP);
  latched.Feed(estop);
  latched.Feed(Set(5, WMR_PARAM_K1, ToQ24(1.0)));
  ASSERT_EQ(latched.acks.size(), 1u);
  EXPECT_EQ(latched.acks[0].u.param_ack.status, WMR_PARAM_INVALID);
}

TEST(BoardParams, TheSameRequestAgainIsAcknowledgedNotAppliedTwice) {
  Board bd;
  for (int i = 0; i < 2; ++i) bd.Sample();
  bd.Feed(Set(77, WMR_PARAM_K1, ToQ24(4.0)));
  bd.Sample();  // applied before sample 2
  // The host did not get the ACK and sends the request again, in a new session even.
  bd.Hello();
  bd.samples = 0;
  bd.Sample();
  bd.Feed(Set(77, WMR_PARAM_K1, ToQ24(4.0)));
  ASSERT_EQ(bd.acks.size(), 2u);
  const wmr_param_ack& dup = bd.acks[1].u.param_ack;
  EXPECT_EQ(dup.status, WMR_PARAM_OK);
  EXPECT_EQ(dup.flags, WMR_PARAM_ACK_DUPLICATE);
  EXPECT_EQ(dup.applied_seq, 2u);  // the original application
  EXPECT_EQ(bd.b.counters.params_applied, 1u);
  for (int i = 0; i < 3; ++i) bd.Sample();
  EXPECT_EQ(bd.acks.size(), 2u);  // nothing pending: not applied again
}

TEST(BoardParams, AHelloDropsAStagedOrWaitingRequest) {
  Board bd;
  bd.Feed(Set(5, WMR_PARAM_K1, ToQ24(4.0), /*at=*/3));
  bd.Feed(Set(6, WMR_PARAM_K3, ToQ24(4.0), kNext, /*more=*/true));  // refused: busy
  bd.Hello();
  for (int i = 0; i < 6; ++i) bd.Sample();
  EXPECT_TRUE(SameLaw(bd.b.cfg.law, bd.initial));
  EXPECT_EQ(bd.b.counters.params_applied, 0u);
}

TEST(BoardParams, ThetaIsKeptAsItsRoundedInverse) {
  wmr_law_params law = Table(Paper());
  for (double theta : {1.0 / 127.0, 0.02, 0.1, 0.37, 1.0, 64.0, 127.0}) {
    ASSERT_EQ(wmr_board_set_param(&law, WMR_PARAM_THETA, ToQ24(theta)), WMR_PARAM_OK) << theta;
    // 1/theta from the rounded theta, to within the rounding of theta itself.
    const double want = 1.0 / FromQ24(ToQ24(theta));
    EXPECT_NEAR(FromQ24(law.inv_theta), want, 0.51 / WMR_Q24_ONE + 1e-12) << theta;
  }
}

// ---- the host's conversion (board_constants) -------------------------------------------------

TEST(BoardParamTable, EveryNameMapsToItsField) {
  control::ControllerParams p = Paper();
  p.gains = {1.5, 0, 2.5, 0, 3.5, 4.5, 5.5, 6.5, 7.5};
  p.gains.k22 = 3.5;
  p.boundary_layer = 0.25;
  p.switching = control::Switching::kSign;
  std::vector<std::string> names;
  for (const BoardParamName& r : BoardParamTable()) names.push_back(r.name);
  EXPECT_EQ(names.size(), WMR_PARAM_COUNT);
  const BoardParamConversion c = ToBoardParams(names, p);
  ASSERT_TRUE(c.ok()) << c.message;
  wmr_law_params applied = Table(Paper());
  for (const ParamSet& v : c.values) {
    ASSERT_EQ(wmr_board_set_param(&applied, v.param_id, v.value), WMR_PARAM_OK);
  }
  // The board with every value applied holds the table LawParamsFor builds for p (1/theta from
  // the rounded theta, within one LSB).
  const wmr_law_params want = Table(p);
  EXPECT_EQ(applied.k1, want.k1);
  EXPECT_EQ(applied.k3, want.k3);
  EXPECT_EQ(applied.k22, want.k22);
  EXPECT_EQ(applied.p1, want.p1);
  EXPECT_EQ(applied.p2, want.p2);
  EXPECT_EQ(applied.q1, want.q1);
  EXPECT_EQ(applied.q2, want.q2);
  EXPECT_EQ(applied.use_sign, 1);
  EXPECT_LE(std::abs(applied.inv_theta - want.inv_theta), 1);
  const control::ControllerParams back = WithBoardLaw(Paper(), applied);
  EXPECT_NEAR(back.gains.q2, 7.5, 1e-7);
  EXPECT_NEAR(back.boundary_layer, 0.25, 1e-7);
  EXPECT_EQ(back.switching, control::Switching::kSign);
}

TEST(BoardParamTable, WhatTheBoardCannotHoldIsRefusedWithAReason) {
  control::ControllerParams p = Paper();
  BoardParamConversion c = ToBoardParams({"controller.gains.k2"}, p);
  EXPECT_EQ(c.problem, WMR_PARAM_NOT_SUPPORTED);
  EXPECT_NE(c.message.find("not in the board's constant table"), std::string::npos);
  p.gains.q2 = 128.0;
  c = ToBoardParams({"controller.gains.q2"}, p);
  EXPECT_EQ(c.problem, WMR_PARAM_OUT_OF_RANGE);
  EXPECT_NE(c.message.find("Q8.24"), std::string::npos);
  EXPECT_TRUE(c.values.empty());
  p.gains.q2 = 127.9;
  EXPECT_TRUE(ToBoardParams({"controller.gains.q2"}, p).ok());
  p.gains.k1 = 1e-9;
  c = ToBoardParams({"controller.gains.k1"}, p);
  EXPECT_EQ(c.problem, WMR_PARAM_OUT_OF_RANGE);
  EXPECT_NE(c.message.find("rounds to 0"), std::string::npos);
  p.gains.k1 = 0.0;
  EXPECT_TRUE(ToBoardParams({"controller.gains.k1"}, p).ok());
  p.boundary_layer = 0.005;
  c = ToBoardParams({"controller.boundary_layer"}, p);
  EXPECT_EQ(c.problem, WMR_PARAM_OUT_OF_RANGE);
  EXPECT_EQ(c.name, "controller.boundary_layer");
  // Rounding: to nearest, ties away from zero (3 / 2^25 is half an LSB above 1 LSB).
  p.gains.k1 = 3.0 / (1 << 25);
  c = ToBoardParams({"controller.gains.k1"}, p);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c.values[0].value, 2);
}

}  // namespace
}  // namespace wmr::serial
