// The host session (BoardSession) against the board's firmware core (board/wmr_board.c) run
// in-process, over the in-memory cable (FakeSerialLink), on a stepped clock: no pty, no DDS, no
// wall-clock waits. The expected values come from elsewhere: the board C core (what it accepted,
// what its law computes, its state), the protocol's encoder (what a set-point is on the wire),
// the float controller and Eq. (40) of the model library.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "board_constants.hpp"
#include "same_law.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/model/robot.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/serial/board_session.hpp"
#include "wmr/serial/codec.h"
#include "wmr/serial/fake_serial_link.hpp"
#include "wmr_board.h"

namespace wmr::serial {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// The board's constant table, as wmr-board-sim builds it from a scenario (LawParamsFor); the
// law's period is the session's.
wmr_board_config BoardConfig(control::ControllerParams law, const model::RobotParams& r,
                             const model::PotentiometerParams& pot, double period_s) {
  wmr_board_config c{};
  c.roles = WMR_CAP_ROLE_ROBOT | WMR_CAP_ROLE_CONTROLLER;
  c.timeout_cycles = 5;
  c.recent_frames = 8;
  c.fw_version = 3;
  law.control_period_s = period_s;
  c.law = LawParamsFor(law, r, pot);
  return c;
}

// One host (BoardSession, driven as the bridge drives it) and one board (wmr_board, driven as
// wmr-board-sim drives it) on the two ends of a fake cable, on a clock stepped by 1 ms.
class Rig {
 public:
  explicit Rig(Role role, BoardSessionConfig cfg = {}, bool live_params = false)
      : cfg_(WithRole(cfg, role)), session_(cfg_) {
    law_params_.output = model::CommandMode::kWheelSpeed;
    law_params_.control_period_s = cfg_.period_s;
    board_cfg_ = BoardConfig(law_params_, robot_, cfg_.robot.potentiometer, cfg_.period_s);
    board_cfg_.live_params = live_params ? 1 : 0;
    wmr_board_init(&board_, &board_cfg_);
    wmr_link_rx_init(&board_rx_);
    wmr_link_rx_init(&sniffer_rx_);
    EXPECT_FALSE(pair_.host->Open());
    EXPECT_FALSE(pair_.board->Open());
    inputs_.adc_linear = 600;
    inputs_.adc_rotary = 450;
    inputs_.wheel_right_mrad_s = 1234;
    inputs_.wheel_left_mrad_s = -321;
    inputs_.torch_length_10um = 20000;
    session_.Start(now_);
    Take(session_.OnLinkOpened(now_));
  }

  static BoardSessionConfig WithRole(BoardSessionConfig c, Role role) {
    c.role = role;
    c.link_name = "fake";
    return c;
  }

  // Advances the clock by `ms` milliseconds, one loop pass per ms: the board's bytes and its
  // 10 ms cycle, then the host's read, the test's DDS side and the host's tick.
  void Run(int ms) {
    for (int i = 0; i < ms; ++i) {
      now_ += kMs;
      BoardPass();
      HostPass();
    }
  }

  // Runs until `done` or `ms` have passed; true if done.
  bool RunUntil(const std::function<bool()>& done, int ms) {
    for (int i = 0; i < ms; ++i) {
      if (done()) return true;
      Run(1);
    }
    return done();
  }

  BoardSession& session() { return session_; }
  wmr_board& board() { return board_; }
  wmr_board_inputs& inputs() { return inputs_; }
  std::int64_t now() const { return now_; }
  const BoardSessionConfig& config() const { return cfg_; }
  const control::ControllerParams& law_params() const { return law_params_; }
  const model::RobotParams& robot() const { return robot_; }
  const wmr_board_config& board_config() const { return board_cfg_; }
  FakeLinkPair& cable() { return pair_; }

  // Everything the session asked for, in order.
  std::vector<SessionEvent> events;
  // Every frame the host wrote, decoded by a receiver of its own (whether the board got it or
  // not), and every frame the board sent (before any corruption).
  std::vector<wmr_msg> to_board;
  std::vector<wmr_msg> from_board;

  // The test's side of the transport.
  bool board_powered = true;  // false: the board neither cycles nor answers
  bool mute_to_board = false;
  int drop_param_acks = 0;  // the board's next N PARAM_ACKs are lost on the way
  // Damages a frame from the board (an encoded frame with its delimiters) before it is sent.
  std::function<void(std::vector<std::uint8_t>&)> corrupt_to_host;
  // Robot role: the controller behind DDS; nullopt: no answer.
  std::function<std::optional<model::Command>(const SamplePublish&)> controller;
  // Another wmr/command writer, offered each sample before the controller's answer.
  std::function<std::optional<gate::Offered>(const SamplePublish&)> intruder;
  // Controller role: the simulated plant's next sample every cycle; nullopt: none.
  std::function<std::optional<model::Measurement>(std::uint64_t cycle)> plant;

  template <class T>
  std::vector<T> All() const {
    std::vector<T> v;
    for (const SessionEvent& e : events)
      if (const T* x = std::get_if<T>(&e)) v.push_back(*x);
    return v;
  }
  int Count(Change what) const {
    int n = 0;
    for (const auto& c : All<SessionStateChange>()) n += c.what == what ? 1 : 0;
    return n;
  }
  std::vector<wmr_msg> ToBoard(std::uint8_t id, std::size_t from = 0) const {
    std::vector<wmr_msg> v;
    for (std::size_t i = from; i < to_board.size(); ++i)
      if (to_board[i].id == id) v.push_back(to_board[i]);
    return v;
  }

  // Unplugs the cable: the host's next read fails; as the bridge does, the session is told.
  void Unplug() { pair_.host->Unplug(); }
  // Plugs it back and opens both ends (the bridge reopens after its backoff).
  void Plug() {
    pair_.host->Plug();
    EXPECT_FALSE(pair_.host->Open());
    EXPECT_FALSE(pair_.board->Open());
    Take(session_.OnLinkOpened(now_));
  }
  // The board restarts (power cycle): a fresh firmware state, no session.
  void ResetBoard() {
    wmr_board_init(&board_, &board_cfg_);
    wmr_link_rx_init(&board_rx_);
  }

  void Take(const SessionOutput& out) {
    // The bytes first, as the bridge does; then the events (they may lead to new calls).
    std::error_code ec;
    if (!out.tx.empty() && pair_.host->state() == LinkState::kOpen) pair_.host->Write(out.tx, ec);
    for (std::uint8_t byte : out.tx) {
      wmr_msg m{};
      if (wmr_link_rx_push(&sniffer_rx_, byte, &m) == WMR_LINK_MSG_READY) to_board.push_back(m);
    }
    const std::vector<SessionEvent> ev = out.events;  // the output is the session's buffer
    events.insert(events.end(), ev.begin(), ev.end());
    if (ec) Take(session_.OnLinkLost(now_, ec.message()));
    for (const SessionEvent& e : ev) {
      if (const auto* s = std::get_if<SamplePublish>(&e); s && intruder) {
        if (std::optional<gate::Offered> o = intruder(*s)) Take(session_.OnCommand(*o, now_));
      }
      if (const auto* s = std::get_if<SamplePublish>(&e); s && controller) {
        if (std::optional<model::Command> c = controller(*s)) {
          gate::Offered o;
          o.writer.bytes[0] = 1;
          o.robot_id = 1;
          o.seq = s->measurement.seq;
          o.command = *c;
          Take(session_.OnCommand(o, now_));
        }
      }
    }
  }

 private:
  void SendFromBoard(const wmr_msg& m) {
    std::uint8_t buf[WMR_LINK_MAX_ENCODED];
    std::size_t n = 0;
    ASSERT_EQ(wmr_link_encode(&m, buf, sizeof buf, &n), WMR_LINK_MSG_READY);
    from_board.push_back(m);
    std::vector<std::uint8_t> bytes(buf, buf + n);
    if (corrupt_to_host) corrupt_to_host(bytes);
    std::error_code ec;
    if (pair_.board->state() == LinkState::kOpen) pair_.board->Write(bytes, ec);
  }

  void BoardPass() {
    std::uint8_t buf[256];
    std::error_code ec;
    for (;;) {
      const std::size_t n = pair_.board->Read(buf, std::chrono::nanoseconds(0), ec);
      if (ec || n == 0) break;
      for (std::size_t i = 0; i < n; ++i) {
        wmr_msg m{};
        if (!board_powered || mute_to_board) continue;
        if (wmr_link_rx_push(&board_rx_, buf[i], &m) != WMR_LINK_MSG_READY) continue;
        wmr_msg reply{};
        if (wmr_board_on_frame(&board_, &m, &reply)) SendFromBoard(reply);
        if (wmr_board_take_param_ack(&board_, &reply)) {
          if (drop_param_acks > 0) {
            --drop_param_acks;
          } else {
            SendFromBoard(reply);
          }
        }
      }
    }
    if (!board_powered || now_ % (10 * kMs) != 0) return;
    wmr_msg out{};
    if (wmr_board_cycle(&board_, &inputs_, &out)) SendFromBoard(out);
    if (wmr_board_take_fault(&board_, &out)) SendFromBoard(out);
  }

  void HostPass() {
    if (pair_.host->state() == LinkState::kOpen) {
      std::uint8_t buf[512];
      std::error_code ec;
      const std::size_t n = pair_.host->Read(buf, std::chrono::nanoseconds(0), ec);
      if (ec) {
        Take(session_.OnLinkLost(now_, ec.message()));
      } else if (n > 0) {
        Take(session_.OnBytes(std::span<const std::uint8_t>(buf, n), now_));
      }
    }
    if (plant && now_ % (10 * kMs) == 5 * kMs) {
      if (std::optional<model::Measurement> m = plant(plant_cycle_++)) {
        Take(session_.OnSample(*m, now_));
      }
    }
    Take(session_.Tick(now_));
  }

  const BoardSessionConfig cfg_;
  BoardSession session_;
  model::RobotParams robot_;
  control::ControllerParams law_params_ =
      control::PaperParams(control::Law::kControllableTorch, control::Switching::kSaturation);
  wmr_board_config board_cfg_{};
  wmr_board board_{};
  wmr_link_rx board_rx_{};
  wmr_link_rx sniffer_rx_{};
  wmr_board_inputs inputs_{};
  FakeLinkPair pair_ = MakeFakeLinkPair();
  std::int64_t now_ = 1'000'000'000;
  std::uint64_t plant_cycle_ = 0;
};

// A wheel-speed command that differs per sample, so each SETPOINT can be traced to its sample.
model::Command CommandFor(std::uint64_t seq) {
  model::Command c = model::SafeCommand();
  c.wheel_speed_sp_rad_s = {1.0 + 0.001 * static_cast<double>(seq % 100), -0.5};
  c.torch_rate_m_s = 2e-4;
  return c;
}

// What the protocol's own encoder makes of a SETPOINT (the wire struct the board must receive).
wmr_setpoint WireSetpoint(const model::Command& c, std::uint8_t answers) {
  Setpoint sp;
  sp.wheel_speed_right_rad_s = c.wheel_speed_sp_rad_s(0);
  sp.wheel_speed_left_rad_s = c.wheel_speed_sp_rad_s(1);
  sp.torch_rate_m_s = c.torch_rate_m_s;
  sp.answers = answers;
  sp.enable = true;
  wmr_msg w{};
  EXPECT_TRUE(IsEncoded(ToWire(Message{0, sp}, w)));
  return w.u.setpoint;
}

// ---- configuration ----------------------------------------------------------------------------

TEST(HostSessionConfig, OnlyTheProtocolsTenMillisecondPeriodIsAccepted) {
  EXPECT_EQ(CheckLinkPeriod(0.01), 10'000'000);
  for (double bad : {0.02, 0.005, 0.0101, 0.0, -0.01, std::nan("")}) {
    EXPECT_THROW(CheckLinkPeriod(bad), std::invalid_argument) << bad;
  }
  try {
    CheckLinkPeriod(0.02);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("control_period_s = 0.02"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("10 ms"), std::string::npos);
  }
  BoardSessionConfig c;
  c.period_s = 0.02;
  EXPECT_THROW(BoardSession{c}, std::invalid_argument);
  c.period_s = 0.01;
  c.command_timeout_cycles = 0;
  EXPECT_THROW(BoardSession{c}, std::invalid_argument);
}

// ---- handshake --------------------------------------------------------------------------------

TEST(HostSession, HandshakesWithTheBoardInBothRoles) {
  for (Role role : {Role::kRobot, Role::kController}) {
    Rig rig(role);
    ASSERT_TRUE(rig.RunUntil([&] { return rig.session().in_session(); }, 50));
    // The board accepted the HELLO: its role, the period it was offered.
    ASSERT_FALSE(rig.ToBoard(WMR_MSG_HELLO).empty());
    const wmr_hello h = rig.ToBoard(WMR_MSG_HELLO).back().u.hello;
    EXPECT_EQ(h.period_ms, 10);
    EXPECT_EQ(rig.board().role, role == Role::kRobot ? WMR_ROLE_ROBOT : WMR_ROLE_CONTROLLER);
    EXPECT_EQ(rig.board().counters.hellos, 1u);
    EXPECT_EQ(rig.Count(Change::kHandshake), 1);
    EXPECT_EQ(rig.session().counters().handshakes, 1u);
    ASSERT_EQ(rig.session().link_events().size(), 2u);
    EXPECT_EQ(rig.session().link_events()[1].event, "handshake");
  }
}

TEST(HostSession, RetriesHelloEveryIntervalAndReportsNoBoard) {
  Rig rig(Role::kRobot);
  rig.board_powered = false;
  rig.Run(2050);
  EXPECT_FALSE(rig.session().in_session());
  // HELLO at 0, 100, ..., 2000 ms: 21 in 2.05 s.
  EXPECT_EQ(rig.session().counters().hellos, 21u);
  int no_board = 0;
  for (const auto& l : rig.All<SessionLog>())
    no_board += l.text.rfind("no board: 20 HELLOs unanswered", 0) == 0 ? 1 : 0;
  EXPECT_EQ(no_board, 1);
}

// ---- robot role: steady state -----------------------------------------------------------------

TEST(HostSessionRobot, ReportsBecomeSamplesAndCommandsBecomeSetpointsTheBoardApplies) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(1000);
  rig.controller = nullptr;
  rig.Run(1);  // the board takes the last SETPOINT
  const auto samples = rig.All<SamplePublish>();
  ASSERT_GE(samples.size(), 95u);
  // Each sample is the board's reading: raw counts and encoder speeds as the board was given
  // them, errors by Eq. (40) of the model library, seq from 0, t_s = board cycles x period.
  const model::TrackingErrors e = model::ErrorsFromPotentiometers(
      {rig.inputs().adc_linear, rig.inputs().adc_rotary}, rig.config().robot.potentiometer);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const model::Measurement& m = samples[k].measurement;
    EXPECT_EQ(m.seq, k);
    EXPECT_EQ(m.raw.linear_raw, 600);
    EXPECT_EQ(m.raw.angle_raw, 450);
    EXPECT_DOUBLE_EQ(m.errors.e2_m, e.e2_m);
    EXPECT_DOUBLE_EQ(m.errors.e3_rad, e.e3_rad);
    EXPECT_NEAR(m.w_rw_rad_s, 1.234, 1e-12);
    EXPECT_NEAR(m.w_lw_rad_s, -0.321, 1e-12);
    EXPECT_NEAR(m.l_m, 0.2, 1e-12);
    EXPECT_NEAR(m.t_s, 0.01 * static_cast<double>(k), 1e-12);
  }
  // Every command went out as the SETPOINT the protocol's encoder makes of it, answering its
  // report; the board accepted each and drives with the last one.
  const auto sps = rig.ToBoard(WMR_MSG_SETPOINT);
  ASSERT_EQ(sps.size(), samples.size());
  std::vector<wmr_msg> reports;
  for (const wmr_msg& m : rig.from_board)
    if (m.id == WMR_MSG_SENSOR_REPORT) reports.push_back(m);
  ASSERT_EQ(reports.size(), samples.size());
  std::vector<std::uint8_t> report_seqs;
  for (std::size_t k = 0; k < reports.size(); ++k) {
    report_seqs.push_back(reports[k].seq);
    EXPECT_EQ(samples[k].flags,
              reports[k].u.sensor_report.status |
                  (static_cast<std::uint32_t>(reports[k].u.sensor_report.faults) << 8));
    EXPECT_TRUE(samples[k].flags & WMR_STATUS_HANDSHAKEN);
  }
  EXPECT_TRUE(samples[0].flags & WMR_STATUS_SAFE_STATE);  // safe until the first set-point
  EXPECT_FALSE(samples.back().flags & WMR_STATUS_SAFE_STATE);
  for (std::size_t k = 0; k < sps.size(); ++k) {
    const wmr_setpoint want = WireSetpoint(CommandFor(k), report_seqs[k]);
    EXPECT_EQ(sps[k].u.setpoint.wheel_right_mrad_s, want.wheel_right_mrad_s) << k;
    EXPECT_EQ(sps[k].u.setpoint.wheel_left_mrad_s, want.wheel_left_mrad_s) << k;
    EXPECT_EQ(sps[k].u.setpoint.torch_rate_2um_s, want.torch_rate_2um_s) << k;
    EXPECT_EQ(sps[k].u.setpoint.answers, want.answers) << k;
    EXPECT_EQ(sps[k].u.setpoint.flags, WMR_SETPOINT_ENABLE) << k;
  }
  EXPECT_EQ(rig.board().counters.setpoints_accepted, sps.size());
  EXPECT_EQ(rig.board().counters.setpoints_refused, 0u);
  EXPECT_FALSE(rig.board().safe);
  const wmr_setpoint last = WireSetpoint(CommandFor(samples.size() - 1), 0);
  EXPECT_EQ(rig.board().active.wheel_right_mrad_s, last.wheel_right_mrad_s);
  EXPECT_EQ(rig.session().counters().setpoints, sps.size());
  EXPECT_EQ(rig.session().latency().count(), sps.size());
  EXPECT_FALSE(rig.session().safe());
  // One RTT probe per second, answered by the board's HEARTBEAT.
  EXPECT_GE(rig.session().rtt().count(), 1u);
}

// Other writers of wmr/command (services/gate): one answering every report first, with the
// report's seq, one with a seq far beyond the reports (the largest-seq-wins lock-out of issue
// 13), one for another robot. Only the controller's set-points reach the board.
TEST(HostSessionRobot, OnlyTheFollowedControllersCommandsReachTheBoard) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(100);  // the controller is followed first
  std::uint64_t offered = 0;
  rig.intruder = [&offered](const SamplePublish& s) {
    gate::Offered o;
    o.writer.bytes[0] = 9;
    o.robot_id = 1;
    o.command = CommandFor(s.measurement.seq);
    o.command.wheel_speed_sp_rad_s = {4.0, 4.0};
    switch (offered++ % 3) {
      case 0:
        o.seq = s.measurement.seq;
        break;
      case 1:
        o.seq = 1'000'000 + offered;
        break;
      default:
        o.seq = s.measurement.seq;
        o.robot_id = 2;
        break;
    }
    return std::optional(o);
  };
  const std::size_t from = rig.to_board.size();
  rig.Run(600);
  const auto sps = rig.ToBoard(WMR_MSG_SETPOINT, from);
  ASSERT_GE(sps.size(), 50u);
  for (const wmr_msg& m : sps) {
    EXPECT_EQ(m.u.setpoint.wheel_left_mrad_s, -500) << "a set-point not from the controller";
  }
  const gate::GateCounters& g = rig.session().gate().counters();
  EXPECT_GE(g.count(gate::Verdict::kOtherWriter), offered / 3 - 1);
  EXPECT_GE(g.count(gate::Verdict::kFutureSample), offered / 3 - 1);
  EXPECT_GE(g.count(gate::Verdict::kWrongRobot), offered / 3 - 1);
  EXPECT_EQ(g.writer_switches, 0u);
  EXPECT_FALSE(rig.session().safe());
  EXPECT_FALSE(rig.board().safe);
}

TEST(HostSessionRobot, NoCommandForTheTimeoutCyclesSendsSetpointZero) {
  BoardSessionConfig c;
  c.command_timeout_cycles = 3;
  Rig rig(Role::kRobot, c);
  bool answer = true;
  rig.controller = [&](const SamplePublish& s) {
    return answer ? std::optional(CommandFor(s.measurement.seq)) : std::nullopt;
  };
  rig.Run(300);
  ASSERT_FALSE(rig.board().safe);
  const std::size_t from = rig.to_board.size();
  answer = false;
  rig.Run(100);
  EXPECT_EQ(rig.Count(Change::kCommandLost), 1);
  EXPECT_TRUE(rig.session().command_safe());
  // The board received SETPOINT ENABLE = 0 and holds its safe state (wheels 0, torch held).
  const auto sps = rig.ToBoard(WMR_MSG_SETPOINT, from);
  ASSERT_FALSE(sps.empty());
  EXPECT_EQ(sps.back().u.setpoint.flags, 0);
  EXPECT_TRUE(rig.board().safe);
  EXPECT_EQ(rig.board().active.wheel_right_mrad_s, 0);
  EXPECT_EQ(rig.board().active.torch_rate_2um_s, 0);
  answer = true;
  rig.Run(100);
  EXPECT_EQ(rig.Count(Change::kCommandBack), 1);
  EXPECT_FALSE(rig.session().safe());
  EXPECT_FALSE(rig.board().safe);  // driving again on an enabled set-point after the safe report
}

// ---- controller role: steady state ------------------------------------------------------------

TEST(HostSessionController, BoardSetpointsArePublishedAsTheBoardsLawComputesThem) {
  Rig rig(Role::kController);
  const model::RobotModel robot(rig.robot());
  const control::SlidingModeController float_law(rig.law_params(), robot);
  control::ControllerMemory mem;
  std::vector<model::Measurement> sent;
  rig.plant = [&](std::uint64_t k) -> std::optional<model::Measurement> {
    if (!rig.session().in_session()) return std::nullopt;
    model::Measurement m;
    m.seq = 100 + k;
    m.t_s = 0.01 * static_cast<double>(k);
    m.raw = {static_cast<std::uint16_t>(400 + (k * 7) % 300),
             static_cast<std::uint16_t>(480 + (k * 3) % 80)};
    m.w_rw_rad_s = 0.9 + 0.01 * static_cast<double>(k % 20);
    m.w_lw_rad_s = 0.8;
    m.l_m = 0.2;
    m.omega_r_rad_s = 0.01;
    sent.push_back(m);
    return m;
  };
  rig.Run(1000);
  const auto cmds = rig.All<CommandPublish>();
  const auto states = rig.All<ControllerStatePublish>();
  ASSERT_GE(sent.size(), 90u);
  ASSERT_EQ(cmds.size(), sent.size());
  ASSERT_EQ(states.size(), sent.size());
  double worst_wheel = 0, worst_s1 = 0;
  for (std::size_t k = 0; k < sent.size(); ++k) {
    const model::Measurement& m = sent[k];
    EXPECT_EQ(cmds[k].seq, m.seq);
    EXPECT_FALSE(cmds[k].safe);
    // The board's law on the sample as the protocol's encoder puts it on the wire.
    SimSensor sim;
    sim.adc_linear = m.raw.linear_raw;
    sim.adc_rotary = m.raw.angle_raw;
    sim.wheel_speed_right_rad_s = m.w_rw_rad_s;
    sim.wheel_speed_left_rad_s = m.w_lw_rad_s;
    sim.torch_length_m = m.l_m;
    sim.omega_ref_rad_s = m.omega_r_rad_s;
    wmr_msg w{};
    ASSERT_TRUE(IsEncoded(ToWire(Message{0, sim}, w)));
    wmr_law_output out{};
    wmr_law_update(&rig.board_config().law, &w.u.sim_sensor, &out);
    wmr_msg bw{};
    bw.version = WMR_LINK_VERSION;
    bw.id = WMR_MSG_BOARD_SETPOINT;
    wmr_law_to_wire(&out, &bw.u.board_setpoint);
    const BoardSetpoint want = std::get<BoardSetpoint>(FromWire(bw).payload);
    EXPECT_EQ(cmds[k].command.mode, model::CommandMode::kWheelSpeed);
    EXPECT_DOUBLE_EQ(cmds[k].command.wheel_speed_sp_rad_s(0), want.wheel_speed_right_rad_s) << k;
    EXPECT_DOUBLE_EQ(cmds[k].command.wheel_speed_sp_rad_s(1), want.wheel_speed_left_rad_s) << k;
    EXPECT_DOUBLE_EQ(cmds[k].command.torch_rate_m_s, want.torch_rate_m_s) << k;
    EXPECT_EQ(states[k].seq, m.seq);
    EXPECT_DOUBLE_EQ(states[k].t_s, m.t_s);
    EXPECT_DOUBLE_EQ(states[k].s1_m_s, want.s1_m_s);
    EXPECT_DOUBLE_EQ(states[k].s2_rad_s, want.s2_rad_s);
    // And the float controller on the same wire-quantised input agrees within the wire's LSB.
    const SimSensor q = std::get<SimSensor>(FromWire(w).payload);
    model::Measurement fm = m;
    fm.errors = model::ErrorsFromPotentiometers(fm.raw, rig.config().robot.potentiometer);
    fm.w_rw_rad_s = q.wheel_speed_right_rad_s;
    fm.w_lw_rad_s = q.wheel_speed_left_rad_s;
    fm.l_m = q.torch_length_m;
    fm.omega_r_rad_s = q.omega_ref_rad_s;
    const control::ControllerOutput ref = float_law.Update(fm, mem);
    worst_wheel = std::max(worst_wheel, std::abs(cmds[k].command.wheel_speed_sp_rad_s(0) -
                                                 ref.command.wheel_speed_sp_rad_s(0)));
    worst_s1 = std::max(worst_s1, std::abs(states[k].s1_m_s - ref.s1));
  }
  EXPECT_LT(worst_wheel, 1.5 * kWheelSpeedLsbRadS);
  EXPECT_LT(worst_s1, 1.5 * kS1LsbMS);
  EXPECT_EQ(rig.board().counters.sim_sensors, sent.size());
  EXPECT_EQ(rig.session().counters().board_deadline_misses, 0u);
  EXPECT_EQ(rig.session().counters().safe_commands, 0u);
}

// ---- the watchdog: link lost -> safe state, counted in the session's own cycles ---------------

void ExpectSafeWithinTimeoutPlusTwoCycles(Role role, std::int64_t timeout_ms) {
  BoardSessionConfig c;
  c.link_timeout_ns = timeout_ms * kMs;
  Rig rig(role, c);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.plant = [&](std::uint64_t k) -> std::optional<model::Measurement> {
    if (!rig.session().in_session()) return std::nullopt;
    model::Measurement m;
    m.seq = k;
    m.raw = {500, 500};
    return m;
  };
  rig.Run(500);
  ASSERT_TRUE(rig.session().in_session());
  ASSERT_EQ(rig.session().counters().link_safe_entries, 0u);
  if (role == Role::kRobot) {
    ASSERT_FALSE(rig.board().safe);  // driving
  }
  const std::size_t from = rig.to_board.size();
  rig.board_powered = false;  // the board goes silent
  const std::int64_t silent_from = rig.now();
  ASSERT_TRUE(rig.RunUntil([&] { return rig.session().link_safe(); }, 1000));
  EXPECT_EQ(rig.Count(Change::kLinkLost), 1);
  const SafeStateEvent& e = rig.session().safe_state_events().back();
  EXPECT_EQ(e.event, "enter");
  EXPECT_NE(e.reason.find("no valid frame from the board"), std::string::npos);
  const int limit = rig.session().link_timeout_cycles();
  EXPECT_EQ(limit, (timeout_ms + 9) / 10);
  const std::uint64_t lag = e.cycle - e.last_valid_frame_cycle;
  EXPECT_GE(lag, static_cast<std::uint64_t>(limit)) << "before the timeout";
  EXPECT_LE(lag, static_cast<std::uint64_t>(limit + 2));
  EXPECT_LE(rig.now() - silent_from, (timeout_ms + 20) * kMs);
  if (role == Role::kRobot) {
    // SETPOINT ENABLE = 0 at once and every cycle from then on.
    const std::size_t at_safe = rig.to_board.size() - 1;
    rig.Run(100);
    const auto sps = rig.ToBoard(WMR_MSG_SETPOINT, at_safe);
    EXPECT_GE(sps.size(), 10u);
    for (const wmr_msg& m : sps) EXPECT_EQ(m.u.setpoint.flags, 0);
    // Nothing else went out between the last report and the safe state.
    EXPECT_EQ(rig.ToBoard(WMR_MSG_SETPOINT, from).size(), sps.size());
  } else {
    // Safe commands for each sample while the link is lost.
    const std::size_t before = rig.All<CommandPublish>().size();
    rig.Run(30);
    const auto cmds = rig.All<CommandPublish>();
    ASSERT_GT(cmds.size(), before);
    for (std::size_t i = before; i < cmds.size(); ++i) {
      EXPECT_TRUE(cmds[i].safe);
      EXPECT_EQ(cmds[i].command.wheel_speed_sp_rad_s(0), 0.0);
      EXPECT_EQ(cmds[i].command.torch_rate_m_s, 0.0);
    }
  }
}

TEST(HostSessionWatchdog, RobotRoleSafeWithinTimeoutPlusTwoCycles) {
  ExpectSafeWithinTimeoutPlusTwoCycles(Role::kRobot, 50);
  ExpectSafeWithinTimeoutPlusTwoCycles(Role::kRobot, 80);  // the threshold is configuration
}

TEST(HostSessionWatchdog, ControllerRoleSafeWithinTimeoutPlusTwoCycles) {
  ExpectSafeWithinTimeoutPlusTwoCycles(Role::kController, 50);
}

TEST(HostSessionWatchdog, AHostStallIsSkippedNotCountedAsCycles) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(300);
  const std::uint64_t cycles = rig.session().clock_cycles();
  // The host sleeps 200 ms in one pass: one cycle lived through, 19 skipped.
  rig.Take(rig.session().Tick(rig.now() + 200 * kMs));
  EXPECT_EQ(rig.session().clock_cycles(), cycles + 1);
  EXPECT_EQ(rig.session().skipped_clock_cycles(), 19u);
  ASSERT_TRUE(rig.session().link_safe());  // on the clock the link was silent for 200 ms
  const SafeStateEvent& e = rig.session().safe_state_events().back();
  EXPECT_LE(e.cycle - e.last_valid_frame_cycle, 2u);  // but the bridge lived one cycle of it
}

// ---- link quality -----------------------------------------------------------------------------

// Flips one byte inside every `every`-th frame from the board (CRC or COBS catches it).
std::function<void(std::vector<std::uint8_t>&)> DamageEvery(int every) {
  auto n = std::make_shared<int>(0);
  return [n, every](std::vector<std::uint8_t>& f) {
    if (++*n % every == 0) f[f.size() / 2] ^= 0x10;
  };
}

TEST(HostSessionLinkQuality, TwentyPercentRejectedTripsEstopAndSafeState) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(1500);
  ASSERT_FALSE(rig.session().safe());
  const std::size_t from = rig.to_board.size();
  rig.corrupt_to_host = DamageEvery(5);  // 20 % of the board's frames
  ASSERT_TRUE(rig.RunUntil([&] { return rig.session().link_bad(); }, 2000));
  EXPECT_EQ(rig.Count(Change::kLinkBad), 1);
  EXPECT_GE(rig.session().decoder_counters().rejected_frames(), 10u);
  EXPECT_GT(rig.session().max_ratio_seen(), 0.1);
  rig.Run(300);
  // The board got ESTOP reason 10 and latched its safe state.
  const auto estops = rig.ToBoard(WMR_MSG_ESTOP, from);
  ASSERT_GE(estops.size(), 1u);
  EXPECT_EQ(estops[0].u.fault.reason, WMR_REASON_PROTOCOL);
  EXPECT_GE(rig.board().counters.estops, 1u);
  EXPECT_TRUE(rig.board().latched);
  EXPECT_TRUE(rig.board().safe);
  // The host sends only disabled set-points while the link is bad.
  const std::size_t bad_from = rig.to_board.size();
  rig.Run(200);
  for (const wmr_msg& m : rig.ToBoard(WMR_MSG_SETPOINT, bad_from)) EXPECT_EQ(m.u.setpoint.flags, 0);
  // The link heals: after a clean window, a new HELLO clears the board's latch, and it drives.
  rig.corrupt_to_host = nullptr;
  ASSERT_TRUE(rig.RunUntil([&] { return rig.Count(Change::kLinkGood) == 1; }, 3000));
  ASSERT_TRUE(rig.RunUntil([&] { return rig.session().in_session(); }, 500));
  EXPECT_EQ(rig.session().counters().handshakes, 2u);
  rig.Run(200);
  EXPECT_FALSE(rig.board().latched);
  EXPECT_FALSE(rig.board().safe);
  EXPECT_FALSE(rig.session().safe());
}

TEST(HostSessionLinkQuality, FivePercentRejectedIsNoVerdict) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(500);
  rig.corrupt_to_host = DamageEvery(20);  // 5 %
  rig.Run(3000);
  EXPECT_GT(rig.session().decoder_counters().rejected_frames(), 10u);
  EXPECT_EQ(rig.session().counters().link_bad_entries, 0u);
  EXPECT_EQ(rig.Count(Change::kLinkBad), 0);
  EXPECT_FALSE(rig.board().latched);
}

TEST(HostSessionLinkQuality, TheThresholdIsConfiguration) {
  BoardSessionConfig c;
  c.link_quality.max_rejected_ratio = 0.03;
  Rig rig(Role::kRobot, c);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(500);
  rig.corrupt_to_host = DamageEvery(20);  // 5 % > 3 %
  EXPECT_TRUE(rig.RunUntil([&] { return rig.session().link_bad(); }, 3000));
}

// ---- FAULT from the board ---------------------------------------------------------------------

TEST(HostSessionFault, BoardWatchdogFaultIsReported) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(300);
  rig.mute_to_board = true;  // host -> board lost: the board's own watchdog trips
  rig.Run(100);
  rig.mute_to_board = false;
  rig.Run(100);
  ASSERT_EQ(rig.session().board_faults().size(), 1u);
  const BoardFaultRecord& f = rig.session().board_faults()[0];
  EXPECT_EQ(f.fault.reason, WMR_REASON_LINK_TIMEOUT);
  EXPECT_EQ(rig.board().counters.faults, 1u);  // the one the board sent
  ASSERT_EQ(rig.Count(Change::kBoardFault), 1);
  for (const auto& c : rig.All<SessionStateChange>()) {
    if (c.what != Change::kBoardFault) continue;
    EXPECT_TRUE(c.safe);
    EXPECT_EQ(c.message.rfind("board FAULT reason 2 (link timeout)", 0), 0u) << c.message;
  }
  EXPECT_FALSE(rig.board().safe);  // not latched: driving again
}

TEST(HostSessionFault, HardwareFaultIsReportedWithItsDetail) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(300);
  rig.inputs().faults = WMR_FAULT_SERVO_LEFT;
  rig.Run(50);
  ASSERT_EQ(rig.session().board_faults().size(), 1u);
  EXPECT_EQ(rig.session().board_faults()[0].fault.reason, WMR_REASON_SERVO);
  EXPECT_EQ(rig.session().board_faults()[0].fault.detail, 2);
  EXPECT_TRUE(rig.board().latched);
  // The samples carry the board's fault bits (flags = status | faults << 8).
  EXPECT_TRUE(rig.All<SamplePublish>().back().flags & (WMR_FAULT_SERVO_LEFT << 8));
}

// ---- reconnect and re-handshake ---------------------------------------------------------------

TEST(HostSessionReconnect, UnplugAndPlugGiveANewHandshake) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(300);
  const std::uint64_t samples = rig.All<SamplePublish>().size();
  rig.Unplug();
  rig.Run(200);
  EXPECT_FALSE(rig.session().link_open());
  EXPECT_FALSE(rig.session().in_session());
  EXPECT_EQ(rig.session().counters().disconnects, 1u);
  EXPECT_TRUE(rig.session().link_safe());  // the watchdog: the board is silent
  EXPECT_TRUE(rig.board().safe);           // and the board's own timeout stopped the robot
  rig.Plug();
  ASSERT_TRUE(rig.RunUntil([&] { return rig.session().in_session(); }, 200));
  rig.Run(200);
  EXPECT_EQ(rig.session().counters().handshakes, 2u);
  EXPECT_EQ(rig.session().counters().reconnects, 1u);
  EXPECT_EQ(rig.board().counters.hellos, 2u);
  EXPECT_FALSE(rig.session().safe());
  EXPECT_FALSE(rig.board().safe);
  // Board time goes on from where it was (no restart of t_s) and seq keeps counting.
  const auto all = rig.All<SamplePublish>();
  ASSERT_GT(all.size(), samples + 10);
  EXPECT_EQ(all.back().measurement.seq, all.size() - 1);
}

TEST(HostSessionReconnect, ABoardResetIsHandshakenAgain) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(300);
  rig.ResetBoard();
  ASSERT_TRUE(rig.RunUntil([&] { return rig.Count(Change::kBoardReset) == 1; }, 300));
  ASSERT_TRUE(rig.RunUntil([&] { return rig.session().in_session(); }, 300));
  rig.Run(100);
  EXPECT_EQ(rig.session().counters().handshakes, 2u);
  EXPECT_EQ(rig.board().role, WMR_ROLE_ROBOT);
  EXPECT_GT(rig.board().counters.setpoints_accepted, 0u);
  EXPECT_FALSE(rig.board().safe);
}

// ---- bad input --------------------------------------------------------------------------------

TEST(HostSessionBadInput, ACorruptedReportIsDroppedAndCounted) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) { return CommandFor(s.measurement.seq); };
  rig.Run(300);
  const std::size_t reports_before = rig.All<SamplePublish>().size();
  const std::size_t sent_before = rig.from_board.size();
  int left = 1;
  rig.corrupt_to_host = [&](std::vector<std::uint8_t>& f) {
    if (left > 0 && f.size() > 20) {  // a SENSOR_REPORT (23 bytes on the wire)
      --left;
      f[5] ^= 0x01;
    }
  };
  rig.Run(100);
  std::size_t reports_sent = 0;
  for (std::size_t i = sent_before; i < rig.from_board.size(); ++i)
    reports_sent += rig.from_board[i].id == WMR_MSG_SENSOR_REPORT ? 1 : 0;
  EXPECT_EQ(rig.All<SamplePublish>().size() - reports_before, reports_sent - 1);
  EXPECT_EQ(rig.session().decoder_counters().rejected_frames(), 1u);
  EXPECT_FALSE(rig.session().safe());
  EXPECT_TRUE(rig.session().in_session());
}

TEST(HostSessionBadInput, ANanCommandStopsTheWheelsAndHoldsTheTorch) {
  Rig rig(Role::kRobot);
  bool nan = false;
  rig.controller = [&](const SamplePublish& s) {
    model::Command c = CommandFor(s.measurement.seq);
    if (nan) c.wheel_speed_sp_rad_s(0) = std::numeric_limits<double>::quiet_NaN();
    return std::optional(c);
  };
  rig.Run(300);
  ASSERT_FALSE(rig.board().safe);
  ASSERT_NE(rig.board().active.wheel_right_mrad_s, 0);
  const std::size_t from = rig.to_board.size();
  nan = true;
  rig.Run(50);
  // Never a plausible value on the wire: SETPOINT ENABLE = 0 for each NaN command.
  const auto sps = rig.ToBoard(WMR_MSG_SETPOINT, from);
  ASSERT_GE(sps.size(), 4u);
  for (const wmr_msg& m : sps) {
    EXPECT_EQ(m.u.setpoint.flags, 0);
    EXPECT_EQ(m.u.setpoint.wheel_right_mrad_s, 0);
  }
  EXPECT_EQ(rig.session().counters().refused_commands, sps.size());
  EXPECT_TRUE(rig.board().safe);
  EXPECT_EQ(rig.board().active.wheel_right_mrad_s, 0);
  EXPECT_EQ(rig.board().active.wheel_left_mrad_s, 0);
  EXPECT_EQ(rig.board().active.torch_rate_2um_s, 0);
  EXPECT_TRUE(rig.All<SamplePublish>().back().flags & WMR_STATUS_SAFE_STATE);
}

TEST(HostSessionBadInput, ATorqueCommandIsRefused) {
  Rig rig(Role::kRobot);
  rig.controller = [](const SamplePublish& s) {
    model::Command c = CommandFor(s.measurement.seq);
    c.mode = model::CommandMode::kTorque;
    return std::optional(c);
  };
  rig.Run(200);
  EXPECT_GT(rig.session().counters().refused_commands, 10u);
  EXPECT_EQ(rig.session().counters().setpoints, 0u);
  EXPECT_TRUE(rig.board().safe);
  int warned = 0;
  for (const auto& l : rig.All<SessionLog>())
    warned += l.text.find("not in WHEEL_SPEED mode") != std::string::npos ? 1 : 0;
  EXPECT_EQ(warned, 1);  // once
}

TEST(HostSessionBadInput, ControllerRoleNanSampleGivesTheSafeCommand) {
  Rig rig(Role::kController);
  bool nan = false;
  rig.plant = [&](std::uint64_t k) -> std::optional<model::Measurement> {
    if (!rig.session().in_session()) return std::nullopt;
    model::Measurement m;
    m.seq = k;
    m.raw = {500, 520};
    m.w_rw_rad_s = nan ? std::numeric_limits<double>::quiet_NaN() : 1.0;
    m.w_lw_rad_s = 1.0;
    m.l_m = 0.2;
    return m;
  };
  rig.Run(300);
  const std::size_t sims = rig.board().counters.sim_sensors;
  const std::size_t before = rig.All<CommandPublish>().size();
  nan = true;
  rig.Run(60);
  // No SIM_SENSOR is encoded from a NaN; from the second unanswered sample on, the safe command.
  EXPECT_EQ(rig.board().counters.sim_sensors, sims);
  const auto cmds = rig.All<CommandPublish>();
  ASSERT_GE(cmds.size() - before, 4u);
  for (std::size_t i = before + 1; i < cmds.size(); ++i) {
    EXPECT_TRUE(cmds[i].safe) << i;
    EXPECT_EQ(cmds[i].command.mode, model::CommandMode::kWheelSpeed);
    EXPECT_EQ(cmds[i].command.wheel_speed_sp_rad_s(0), 0.0);
    EXPECT_EQ(cmds[i].command.wheel_speed_sp_rad_s(1), 0.0);
    EXPECT_EQ(cmds[i].command.torch_rate_m_s, 0.0);
  }
  EXPECT_GE(rig.session().counters().board_deadline_misses, 4u);
}

// ---- controller role: live parameters (PARAM_SET / PARAM_ACK) -----------------------------------

// A varied sample stream (e1, e2, e3 all non-zero, so every gain shows in the command), seq 100+k.
model::Measurement ParamSample(std::uint64_t k) {
  model::Measurement m;
  m.seq = 100 + k;
  m.t_s = 0.01 * static_cast<double>(k);
  m.raw = {static_cast<std::uint16_t>(420 + (k * 7) % 200),
           static_cast<std::uint16_t>(470 + (k * 3) % 90)};
  m.w_rw_rad_s = 0.9 + 0.01 * static_cast<double>(k % 20);
  m.w_lw_rad_s = 0.8;
  m.l_m = 0.2;
  m.omega_r_rad_s = 0.01;
  return m;
}

// The board's answer to `m` computed by the board's C law with constants `law`, as the host
// publishes it (wire round trip): the expected value, independent of the session.
BoardSetpoint ExpectedAnswer(const wmr_law_params& law, const model::Measurement& m) {
  SimSensor sim;
  sim.adc_linear = m.raw.linear_raw;
  sim.adc_rotary = m.raw.angle_raw;
  sim.wheel_speed_right_rad_s = m.w_rw_rad_s;
  sim.wheel_speed_left_rad_s = m.w_lw_rad_s;
  sim.torch_length_m = m.l_m;
  sim.omega_ref_rad_s = m.omega_r_rad_s;
  wmr_msg w{};
  EXPECT_TRUE(IsEncoded(ToWire(Message{0, sim}, w)));
  wmr_law_output out{};
  wmr_law_update(&law, &w.u.sim_sensor, &out);
  wmr_msg bw{};
  bw.version = WMR_LINK_VERSION;
  bw.id = WMR_MSG_BOARD_SETPOINT;
  wmr_law_to_wire(&out, &bw.u.board_setpoint);
  return std::get<BoardSetpoint>(FromWire(bw).payload);
}

struct ParamRig {
  Rig rig;
  std::vector<model::Measurement> sent;
  explicit ParamRig(bool live = true, BoardSessionConfig cfg = {})
      : rig(Role::kController, cfg, live) {
    rig.plant = [this](std::uint64_t k) -> std::optional<model::Measurement> {
      if (!rig.session().in_session()) return std::nullopt;
      sent.push_back(ParamSample(k));
      return sent.back();
    };
  }
  // k1 and q2 tripled: the request and the board table it should produce.
  control::ControllerParams After() const {
    control::ControllerParams p = rig.law_params();
    p.gains.k1 *= 3.0;
    p.gains.q2 *= 3.0;
    return p;
  }
  ParamRequest Request(std::uint64_t id, std::optional<std::uint64_t> at) const {
    const BoardParamConversion c =
        ToBoardParams({"controller.gains.k1", "controller.gains.q2"}, After());
    EXPECT_TRUE(c.ok()) << c.message;
    return ParamRequest{id, at, c.values, "controller.gains.k1=..,controller.gains.q2=.."};
  }
  wmr_law_params NewLaw() const {
    control::ControllerParams p = After();
    p.control_period_s = rig.config().period_s;
    return LawParamsFor(p, rig.robot(), rig.config().robot.potentiometer);
  }
  // Every command checked against the law it must have come from: `old` before `from`, `next`
  // from it on. Returns how many commands differ between the two laws (the change is visible).
  int CheckCommands(std::uint64_t from, const wmr_law_params& old, const wmr_law_params& next) {
    const auto cmds = rig.All<CommandPublish>();
    EXPECT_EQ(cmds.size(), sent.size());
    int differ = 0;
    for (std::size_t k = 0; k < std::min(cmds.size(), sent.size()); ++k) {
      const model::Measurement& m = sent[k];
      EXPECT_EQ(cmds[k].seq, m.seq);
      const BoardSetpoint a = ExpectedAnswer(old, m);
      const BoardSetpoint b = ExpectedAnswer(next, m);
      const BoardSetpoint& want = m.seq < from ? a : b;
      EXPECT_DOUBLE_EQ(cmds[k].command.wheel_speed_sp_rad_s(0), want.wheel_speed_right_rad_s)
          << "seq " << m.seq;
      EXPECT_DOUBLE_EQ(cmds[k].command.wheel_speed_sp_rad_s(1), want.wheel_speed_left_rad_s)
          << "seq " << m.seq;
      if (m.seq >= from && a.wheel_speed_right_rad_s != b.wheel_speed_right_rad_s) ++differ;
    }
    return differ;
  }
};

TEST(HostSessionParams, AppliedBeforeTheRequestedSampleAndFromThenOn) {
  ParamRig p;
  p.rig.Run(300);
  ASSERT_GT(p.sent.size(), 20u);
  const std::uint64_t n = p.sent.back().seq + 25;
  p.rig.Take(p.rig.session().OnParamRequest(p.Request(77, n), p.rig.now()));
  EXPECT_EQ(p.rig.session().params_waiting(), 1u);
  EXPECT_TRUE(p.rig.ToBoard(WMR_MSG_PARAM_SET).empty());  // held until its sample
  p.rig.Run(600);
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_TRUE(outcomes[0].applied);
  EXPECT_EQ(outcomes[0].request_id, 77u);
  EXPECT_EQ(outcomes[0].seq, n);
  EXPECT_DOUBLE_EQ(outcomes[0].t_s, ParamSample(n - 100).t_s);
  EXPECT_EQ(p.rig.board().counters.params_applied, 1u);
  // Two PARAM_SETs (MORE on the first), written right before the SIM_SENSOR of sample n.
  const auto sets = p.rig.ToBoard(WMR_MSG_PARAM_SET);
  ASSERT_EQ(sets.size(), 2u);
  EXPECT_EQ(sets[0].u.param_set.flags, WMR_PARAM_MORE);
  EXPECT_EQ(sets[1].u.param_set.flags, 0);
  EXPECT_EQ(sets[0].u.param_set.apply_seq, WMR_PARAM_APPLY_NEXT);
  const wmr_law_params old = p.rig.board_config().law;
  const wmr_law_params next = p.NewLaw();
  EXPECT_EQ(p.rig.board().cfg.law.k1, next.k1);
  EXPECT_EQ(p.rig.board().cfg.law.q2, next.q2);
  EXPECT_GT(p.CheckCommands(n, old, next), 20);
}

TEST(HostSessionParams, BoardRefusalLeavesTheLawAsItWas) {
  ParamRig p;
  p.rig.Run(200);
  // A value the host's checks would have refused, sent as is: the board checks again.
  ParamSet bad;
  bad.param_id = WMR_PARAM_K1;
  bad.value = -ToQ24(1.0);
  p.rig.Take(
      p.rig.session().OnParamRequest(ParamRequest{5, std::nullopt, {bad}, "k1=-1"}, p.rig.now()));
  p.rig.Run(300);
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].applied);
  EXPECT_EQ(outcomes[0].reason, WMR_PARAM_OUT_OF_RANGE);
  EXPECT_NE(outcomes[0].message.find("out of range"), std::string::npos);
  EXPECT_EQ(p.rig.board().counters.params_applied, 0u);
  EXPECT_EQ(p.rig.board().counters.params_refused, 1u);
  const wmr_law_params old = p.rig.board_config().law;
  EXPECT_TRUE(SameLaw(p.rig.board().cfg.law, old));
  p.CheckCommands(std::numeric_limits<std::uint64_t>::max(), old, old);
}

TEST(HostSessionParams, ABoardWithoutParamSetIsNotSupported) {
  ParamRig p(false);
  p.rig.Run(200);
  p.rig.Take(p.rig.session().OnParamRequest(p.Request(9, std::nullopt), p.rig.now()));
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].applied);
  EXPECT_EQ(outcomes[0].reason, WMR_PARAM_NOT_SUPPORTED);
  EXPECT_NE(outcomes[0].message.find("not supported by this board"), std::string::npos);
  p.rig.Run(100);
  EXPECT_TRUE(p.rig.ToBoard(WMR_MSG_PARAM_SET).empty());
}

TEST(HostSessionParams, ASampleAlreadySentIsTooLate) {
  ParamRig p;
  p.rig.Run(200);
  const std::uint64_t last = p.sent.back().seq;
  p.rig.Take(p.rig.session().OnParamRequest(p.Request(3, last), p.rig.now()));
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].reason, WMR_PARAM_TOO_LATE);
  EXPECT_EQ(p.rig.session().params_waiting(), 0u);
}

TEST(HostSessionParams, ALostAckIsResentAndTheBoardDoesNotApplyTwice) {
  ParamRig p;
  p.rig.Run(200);
  const std::uint64_t n = p.sent.back().seq + 5;
  p.rig.drop_param_acks = 1;
  p.rig.Take(p.rig.session().OnParamRequest(p.Request(11, n), p.rig.now()));
  p.rig.Run(600);
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_TRUE(outcomes[0].applied);
  EXPECT_EQ(outcomes[0].seq, n);  // the duplicate ACK names the original sample
  EXPECT_EQ(p.rig.ToBoard(WMR_MSG_PARAM_SET).size(), 4u);  // sent twice
  EXPECT_EQ(p.rig.session().counters().param_resends, 1u);
  EXPECT_EQ(p.rig.board().counters.params_applied, 1u);
  EXPECT_GT(p.CheckCommands(n, p.rig.board_config().law, p.NewLaw()), 20);
}

TEST(HostSessionParams, ALinkLossWithAChangeOnTheLinkNeitherLosesNorDoublesIt) {
  ParamRig p;
  p.rig.Run(200);
  const std::uint64_t n = p.sent.back().seq + 3;
  p.rig.drop_param_acks = 1;  // applied, but its ACK is lost ...
  p.rig.Take(p.rig.session().OnParamRequest(p.Request(12, n), p.rig.now()));
  ASSERT_TRUE(p.rig.RunUntil([&] { return p.rig.board().counters.params_applied == 1; }, 100));
  p.rig.Unplug();  // ... and the link goes before the resend
  p.rig.Run(50);
  p.rig.Plug();
  p.rig.Run(800);
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_TRUE(outcomes[0].applied);
  EXPECT_EQ(outcomes[0].seq, n);
  EXPECT_NE(outcomes[0].message.find("link was lost"), std::string::npos);
  EXPECT_GE(p.rig.session().counters().handshakes, 2u);
  EXPECT_EQ(p.rig.board().counters.params_applied, 1u);
  EXPECT_EQ(p.rig.board().cfg.law.k1, p.NewLaw().k1);
}

TEST(HostSessionParams, AChangeHeldOverALinkLossGoesOutAfterTheHandshake) {
  ParamRig p;
  p.rig.Run(200);
  p.rig.Unplug();
  p.rig.Run(30);
  // Requested while the link is down, for a sample after it is back.
  const std::uint64_t n = p.sent.back().seq + 40;
  p.rig.Take(p.rig.session().OnParamRequest(p.Request(13, n), p.rig.now()));
  p.rig.Run(100);
  p.rig.Plug();
  p.rig.Run(800);
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_TRUE(outcomes[0].applied);
  EXPECT_GE(outcomes[0].seq, n);
  EXPECT_EQ(p.rig.board().counters.params_applied, 1u);
}

TEST(HostSessionParams, NoAnswerAfterTheAttempts) {
  ParamRig p;
  p.rig.Run(200);
  p.rig.drop_param_acks = 100;
  p.rig.Take(p.rig.session().OnParamRequest(p.Request(14, std::nullopt), p.rig.now()));
  p.rig.Run(1000);
  const auto outcomes = p.rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_FALSE(outcomes[0].applied);
  EXPECT_EQ(outcomes[0].reason, WMR_PARAM_NO_ANSWER);
  EXPECT_NE(outcomes[0].message.find("did not answer 3 PARAM_SETs"), std::string::npos);
  EXPECT_EQ(p.rig.ToBoard(WMR_MSG_PARAM_SET).size(), 6u);
}

TEST(HostSessionParams, TheRobotRoleRefuses) {
  Rig rig(Role::kRobot, {}, true);
  rig.Run(50);
  ParamSet v;
  v.param_id = WMR_PARAM_K1;
  rig.Take(rig.session().OnParamRequest(ParamRequest{1, std::nullopt, {v}, "k1"}, rig.now()));
  const auto outcomes = rig.All<ParamOutcomePublish>();
  ASSERT_EQ(outcomes.size(), 1u);
  EXPECT_EQ(outcomes[0].reason, WMR_PARAM_INVALID);
}

}  // namespace
}  // namespace wmr::serial
