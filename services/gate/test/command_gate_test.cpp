#include "wmr/gate/command_gate.hpp"
#include "wmr/gate/gate_json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace wmr::gate {
namespace {

WriterId Writer(std::uint8_t n) {
  WriterId w;
  w.bytes.fill(0xab);
  w.bytes[15] = n;
  return w;
}

Offered Cmd(std::uint8_t writer, std::uint64_t seq, double w_rw = 1.0) {
  Offered o;
  o.writer = Writer(writer);
  o.robot_id = 1;
  o.seq = seq;
  o.command.mode = model::CommandMode::kWheelSpeed;
  o.command.wheel_speed_sp_rad_s = {w_rw, 1.0};
  o.command.torch_rate_m_s = 0.001;
  return o;
}

TEST(CommandGate, FollowsTheFirstGoodWriterAndIgnoresOthersWhileItAnswers) {
  CommandGate g({});
  EXPECT_EQ(g.Offer(Cmd(1, 0), 0), Verdict::kAccepted);
  EXPECT_TRUE(g.following());
  EXPECT_EQ(g.followed(), Writer(1));
  EXPECT_FALSE(g.switched());  // the first writer is followed, not switched to
  for (std::uint64_t k = 1; k < 20; ++k) {
    EXPECT_EQ(g.Offer(Cmd(2, k), k), Verdict::kOtherWriter) << k;  // an intruder, first
    EXPECT_EQ(g.Offer(Cmd(1, k), k), Verdict::kAccepted) << k;
  }
  EXPECT_EQ(g.counters().count(Verdict::kOtherWriter), 19u);
  EXPECT_EQ(g.counters().writer_switches, 0u);
}

TEST(CommandGate, ASeqBeyondThePublishedSamplesNeverLocksTheControllerOut) {
  // The intruder of issue 13: seq from 1 000 000. It answers no sample the robot published.
  CommandGate g({});
  EXPECT_EQ(g.Offer(Cmd(9, 1'000'000), 3), Verdict::kFutureSample);
  EXPECT_FALSE(g.following());
  EXPECT_EQ(g.Offer(Cmd(1, 3), 3), Verdict::kAccepted);
  EXPECT_EQ(g.Offer(Cmd(9, 1'000'001), 4), Verdict::kFutureSample);
  EXPECT_EQ(g.Offer(Cmd(1, 4), 4), Verdict::kAccepted);
  EXPECT_EQ(g.followed(), Writer(1));
  EXPECT_EQ(g.counters().count(Verdict::kFutureSample), 2u);
}

TEST(CommandGate, ARestartedControllerIsFollowedOnceTheOldOneIsGoneAndSilent) {
  GateConfig c;
  c.writer_switch_cycles = 5;
  CommandGate g(c);
  for (std::uint64_t k = 0; k <= 10; ++k) ASSERT_EQ(g.Offer(Cmd(1, k), k), Verdict::kAccepted);
  // Writer 1 dies after answering sample 10; DDS reports its liveliness lost at sample 12;
  // writer 2 (the restarted controller) answers from 12.
  std::uint64_t first_followed = 0;
  for (std::uint64_t k = 12; k <= 30 && first_followed == 0; ++k) {
    if (k == 12) {
      g.OnWriterGone(Writer(7));  // another writer: nothing changes
      EXPECT_FALSE(g.followed_gone());
      g.OnWriterGone(Writer(1));
      EXPECT_TRUE(g.followed_gone());
    }
    const Verdict v = g.Offer(Cmd(2, k), k);
    if (k - 10 < 5) {
      EXPECT_EQ(v, Verdict::kOtherWriter) << k;
    } else {
      EXPECT_EQ(v, Verdict::kAccepted) << k;
      EXPECT_TRUE(g.switched());
      first_followed = k;
    }
  }
  EXPECT_EQ(first_followed, 15u);  // 5 samples (11..15) without a command of writer 1
  EXPECT_FALSE(g.followed_gone());
  ASSERT_EQ(g.events().size(), 2u);
  EXPECT_TRUE(g.events()[0].first);
  EXPECT_EQ(g.events()[0].sample, 0u);
  EXPECT_FALSE(g.events()[1].first);
  EXPECT_EQ(g.events()[1].sample, 15u);
  EXPECT_EQ(g.events()[1].writer, Writer(2));
  const nlohmann::json j = ToJson(g);
  EXPECT_EQ(j["writer_switches"], 1);
  EXPECT_EQ(j["events"][1]["event"], "switch");
  EXPECT_EQ(j["commands"]["other_writer"], 3);  // samples 12, 13, 14
  EXPECT_EQ(j["followed_writer"], ToString(Writer(2)));
  // The old writer coming back is now the other one.
  EXPECT_EQ(g.Offer(Cmd(1, 16), 16), Verdict::kOtherWriter);
  EXPECT_EQ(g.Offer(Cmd(2, 16), 16), Verdict::kAccepted);
}

TEST(CommandGate, ALiveButSilentWriterIsTakenOverOnlyAfterTheTakeoverCycles) {
  GateConfig c;
  c.writer_switch_cycles = 5;
  c.writer_takeover_cycles = 50;
  CommandGate g(c);
  ASSERT_EQ(g.Offer(Cmd(1, 0), 0), Verdict::kAccepted);
  // Writer 1 stays alive (no OnWriterGone) but answers nothing; writer 2 answers every sample.
  for (std::uint64_t k = 1; k < 50; ++k) EXPECT_EQ(g.Offer(Cmd(2, k), k), Verdict::kOtherWriter);
  EXPECT_EQ(g.Offer(Cmd(2, 50), 50), Verdict::kAccepted);
  EXPECT_EQ(g.followed(), Writer(2));
}

TEST(CommandGate, LateCommandsAfterAHostStallDoNotHandTheRobotToAnotherWriter) {
  // Under load the controller's answers to samples 20..27 arrive late, in a burst at sample 28,
  // while another writer answered each sample on time. The followed writer is neither gone nor
  // silent for the takeover cycles: the other writer is refused throughout.
  CommandGate g({});
  for (std::uint64_t k = 0; k < 20; ++k) ASSERT_EQ(g.Offer(Cmd(1, k), k), Verdict::kAccepted);
  for (std::uint64_t k = 20; k < 28; ++k) {
    EXPECT_EQ(g.Offer(Cmd(2, k), k), Verdict::kOtherWriter) << k;
  }
  for (std::uint64_t k = 21; k <= 28; ++k) {
    EXPECT_EQ(g.Offer(Cmd(1, k), 28), Verdict::kAccepted) << k;
  }
  EXPECT_EQ(g.Offer(Cmd(2, 28), 28), Verdict::kOtherWriter);
  EXPECT_EQ(g.counters().writer_switches, 0u);
}

TEST(CommandGate, ASwitchNeverAnswersASampleAlreadyAnswered) {
  GateConfig c;
  c.writer_switch_cycles = 2;
  CommandGate g(c);
  for (std::uint64_t k = 0; k <= 10; ++k) ASSERT_EQ(g.Offer(Cmd(1, k), k), Verdict::kAccepted);
  g.OnWriterGone(Writer(1));
  // At sample 12 writer 1 is gone and silent 2 samples: writer 2 may be followed, but not with
  // an answer to sample 10 or before.
  EXPECT_EQ(g.Offer(Cmd(2, 10), 12), Verdict::kDuplicate);
  EXPECT_EQ(g.Offer(Cmd(2, 11), 12), Verdict::kAccepted);
  EXPECT_EQ(g.followed(), Writer(2));
}

TEST(CommandGate, AWriterWhoseSeqStartsAgainAtZeroIsFollowedOnceItAnswersRecentSamples) {
  // A controller restarted with its own counter: its commands carry the seq of the sample they
  // answer, so it is the sample window, not the writer's history, that decides.
  CommandGate g({});
  for (std::uint64_t k = 100; k <= 110; ++k) ASSERT_EQ(g.Offer(Cmd(1, k), k), Verdict::kAccepted);
  g.OnWriterGone(Writer(1));
  EXPECT_EQ(g.Offer(Cmd(2, 0), 120), Verdict::kOldSample);  // stale: answers no recent sample
  EXPECT_EQ(g.Offer(Cmd(2, 120), 120), Verdict::kAccepted);
  EXPECT_EQ(g.followed(), Writer(2));
}

TEST(CommandGate, WindowAndDuplicates) {
  GateConfig c;
  c.window_samples = 3;
  CommandGate g(c);
  EXPECT_EQ(g.Offer(Cmd(1, 5), 5, /*have_sample=*/false), Verdict::kFutureSample);
  EXPECT_EQ(g.Offer(Cmd(1, 3), 5), Verdict::kAccepted);   // 5 - 3 = 2 < 3: in the window
  EXPECT_EQ(g.Offer(Cmd(1, 2), 5), Verdict::kOldSample);  // 3 samples back: out
  EXPECT_EQ(g.Offer(Cmd(1, 3), 5), Verdict::kDuplicate);  // answered already
  EXPECT_EQ(g.Offer(Cmd(1, 6), 5), Verdict::kFutureSample);
  EXPECT_EQ(g.Offer(Cmd(1, 5), 5), Verdict::kAccepted);
  EXPECT_EQ(g.Offer(Cmd(1, 4), 5), Verdict::kDuplicate);  // older than the last applied
  EXPECT_EQ(g.last_accepted_seq(), 5u);
}

TEST(CommandGate, RefusesWrongRobotNaNUnknownModeAndOutOfRangeByReason) {
  CommandGate g({});
  ASSERT_EQ(g.Offer(Cmd(1, 0), 0), Verdict::kAccepted);
  Offered other_robot = Cmd(1, 1);
  other_robot.robot_id = 2;
  EXPECT_EQ(g.Offer(other_robot, 1), Verdict::kWrongRobot);
  EXPECT_EQ(g.Offer(Cmd(1, 1, std::numeric_limits<double>::quiet_NaN()), 1), Verdict::kNotFinite);
  EXPECT_EQ(g.Offer(Cmd(1, 1, std::numeric_limits<double>::infinity()), 1), Verdict::kNotFinite);
  Offered unknown = Cmd(1, 1);
  unknown.mode_known = false;
  EXPECT_EQ(g.Offer(unknown, 1), Verdict::kUnknownMode);
  EXPECT_EQ(g.Offer(Cmd(1, 1, 50.5), 1), Verdict::kOutOfRange);
  Offered torch = Cmd(1, 1);
  torch.command.torch_rate_m_s = -0.6;
  EXPECT_EQ(g.Offer(torch, 1), Verdict::kOutOfRange);
  Offered torque = Cmd(1, 1);
  torque.command.mode = model::CommandMode::kTorque;
  torque.command.tau_nm = {0.3, -51.0};
  EXPECT_EQ(g.Offer(torque, 1), Verdict::kOutOfRange);
  torque.command.tau_nm = {0.3, -0.3};
  torque.command.wheel_speed_sp_rad_s = {1e9, 1e9};  // not used in TORQUE mode
  EXPECT_EQ(g.Offer(torque, 1), Verdict::kAccepted);
  const GateCounters& n = g.counters();
  EXPECT_EQ(n.count(Verdict::kWrongRobot), 1u);
  EXPECT_EQ(n.count(Verdict::kNotFinite), 2u);
  EXPECT_EQ(n.count(Verdict::kUnknownMode), 1u);
  EXPECT_EQ(n.count(Verdict::kOutOfRange), 3u);
  EXPECT_EQ(n.rejected(), 7u);
  EXPECT_EQ(n.count(Verdict::kAccepted), 2u);
}

TEST(CommandGate, AnInvalidFirstCommandMakesNoWriterFollowed) {
  CommandGate g({});
  EXPECT_EQ(g.Offer(Cmd(9, 0, std::nan("")), 0), Verdict::kNotFinite);
  EXPECT_FALSE(g.following());
  EXPECT_FALSE(g.wants_safe_state());  // not a writer the robot follows
  EXPECT_EQ(g.Offer(Cmd(1, 0), 0), Verdict::kAccepted);
  EXPECT_EQ(g.followed(), Writer(1));
}

TEST(CommandGate, OnInvalidSafeAsksForTheSafeStateOnlyForTheFollowedWriter) {
  GateConfig c;
  c.on_invalid = OnInvalid::kSafe;
  CommandGate g(c);
  ASSERT_EQ(g.Offer(Cmd(1, 0), 0), Verdict::kAccepted);
  EXPECT_EQ(g.Offer(Cmd(2, 1, std::nan("")), 1), Verdict::kNotFinite);  // counted by reason
  EXPECT_FALSE(g.wants_safe_state());  // but another writer's cannot stop the robot
  EXPECT_EQ(g.Offer(Cmd(1, 1, std::nan("")), 1), Verdict::kNotFinite);
  EXPECT_TRUE(g.wants_safe_state());
  EXPECT_EQ(g.Offer(Cmd(1, 1), 1), Verdict::kAccepted);  // a good one after the bad one
  EXPECT_FALSE(g.wants_safe_state());

  CommandGate hold({});
  ASSERT_EQ(hold.Offer(Cmd(1, 0), 0), Verdict::kAccepted);
  EXPECT_EQ(hold.Offer(Cmd(1, 1, std::nan("")), 1), Verdict::kNotFinite);
  EXPECT_FALSE(hold.wants_safe_state());
}

TEST(CommandGate, AFollowedWriterThatOnlySendsInvalidCommandsLosesItsPlace) {
  GateConfig c;
  c.writer_switch_cycles = 3;
  c.writer_takeover_cycles = 3;
  CommandGate g(c);
  ASSERT_EQ(g.Offer(Cmd(1, 0), 0), Verdict::kAccepted);
  EXPECT_EQ(g.Offer(Cmd(1, 1, std::nan("")), 1), Verdict::kNotFinite);
  EXPECT_EQ(g.Offer(Cmd(2, 1), 1), Verdict::kOtherWriter);
  EXPECT_EQ(g.Offer(Cmd(1, 2, std::nan("")), 2), Verdict::kNotFinite);
  EXPECT_EQ(g.Offer(Cmd(2, 2), 2), Verdict::kOtherWriter);
  EXPECT_EQ(g.Offer(Cmd(1, 3, std::nan("")), 3), Verdict::kNotFinite);
  EXPECT_EQ(g.Offer(Cmd(2, 3), 3), Verdict::kAccepted);  // 3 samples without a good one
  EXPECT_EQ(g.followed(), Writer(2));
}

TEST(CommandGate, SettingsAndValidation) {
  GateConfig c;
  ApplySetting(c, "window_samples=4");
  ApplySetting(c, "writer_switch_cycles=7");
  ApplySetting(c, "writer_takeover_cycles=70");
  ApplySetting(c, "on_invalid=safe");
  ApplySetting(c, "max_abs_torque_nm=2.5");
  ApplySetting(c, "max_abs_wheel_speed_rad_s=10");
  ApplySetting(c, "max_abs_ldot_m_s=0.05");
  EXPECT_EQ(c.window_samples, 4u);
  EXPECT_EQ(c.writer_switch_cycles, 7u);
  EXPECT_EQ(c.writer_takeover_cycles, 70u);
  EXPECT_EQ(c.on_invalid, OnInvalid::kSafe);
  EXPECT_DOUBLE_EQ(c.max_abs_torque_nm, 2.5);
  EXPECT_DOUBLE_EQ(c.max_abs_wheel_speed_rad_s, 10.0);
  EXPECT_DOUBLE_EQ(c.max_abs_ldot_m_s, 0.05);
  for (const char* bad : {"window_samples=0", "window_samples=-1", "window_samples=2x",
                          "on_invalid=maybe", "max_abs_torque_nm=nan", "max_abs_ldot_m_s=0",
                          "max_abs_torque_nm=", "colour=red", "=3", "window_samples"}) {
    EXPECT_THROW(ApplySetting(c, bad), std::invalid_argument) << bad;
  }
  try {
    ApplySetting(c, "on_invalid=maybe");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("on_invalid=maybe"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hold or safe"), std::string::npos) << e.what();
  }
  GateConfig zero;
  zero.writer_switch_cycles = 0;
  EXPECT_THROW(CommandGate{zero}, std::invalid_argument);
  GateConfig short_takeover;
  short_takeover.writer_takeover_cycles = 3;  // below writer_switch_cycles (5)
  EXPECT_THROW(CommandGate{short_takeover}, std::invalid_argument);
}

TEST(CommandGate, WriterIdPrints) {
  WriterId w;
  for (std::size_t i = 0; i < 16; ++i) w.bytes[i] = static_cast<std::uint8_t>(i);
  EXPECT_EQ(ToString(w), "000102030405060708090a0b.0c0d0e0f");
}

}  // namespace
}  // namespace wmr::gate
