#include "bridge_node.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "wmr/app/log.hpp"
#include "wmr/codec/codec.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/model/path.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/serial/asio_serial_link.hpp"
#include "wmr/serial/codec.h"
#include "wmr/serial/stream_decoder.h"

namespace wmr::serial {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kHelloIntervalNs = 100 * kMs;
constexpr int kHelloAttemptsBeforeReport = 20;
constexpr std::int64_t kIdleHeartbeatNs = 100 * kMs;
constexpr std::int64_t kRttProbeNs = 1000 * kMs;
constexpr std::int64_t kSafeRepeatNs = 10 * kMs;
constexpr std::int64_t kCyclePeriodNs = 10 * kMs;   // the bridge's own cycle clock (T = 10 ms)
constexpr std::int64_t kEstopRepeatNs = 100 * kMs;  // link bad: ESTOP again (it may be lost)

std::int64_t NowNs() { return dds::MonotonicNowNs(); }

// Percentiles of a latency sample set, in microseconds.
nlohmann::json Percentiles(std::vector<std::int64_t> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  auto at = [&v](double q) {
    return static_cast<double>(v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]) /
           1e3;
  };
  return {{"samples", v.size()}, {"p50", at(0.5)}, {"p90", at(0.9)},
          {"p99", at(0.99)},     {"max", at(1.0)}, {"min", at(0.0)}};
}

class BridgeNode {
 public:
  BridgeNode(const BridgeOptions& o, app::StopSignal& stop)
      : o_(o),
        stop_(stop),
        link_(AsioSerialLinkOptions{o.port, o.baud_rate}),
        backoff_(milliseconds(100), milliseconds(1000)),
        factory_(o.dds,
                 [](std::string_view line) {
                   WMR_LOG_INFO("%.*s", static_cast<int>(line.size()), line.data());
                 }),
        node_(factory_),
        quality_(o.link_quality) {
    auto wake = [this] { link_.Wake(); };
    if (o.role == Role::kRobot) {
      sensor_writer_ = node_.CreateWriter<msg::SensorSample>(o.qos);
      command_reader_ = node_.CreateReader<msg::Command>(o.qos, {}, wake);
    } else {
      command_writer_ = node_.CreateWriter<msg::Command>(o.qos);
      state_writer_ = node_.CreateWriter<msg::ControllerState>(o.qos);
      sensor_reader_ = node_.CreateReader<msg::SensorSample>(o.qos, {}, wake);
    }
    health_ = node_.CreateWriter<msg::Health>();
    rtt_ns_.reserve(100'000);
    latency_ns_.reserve(200'000);
    frames_.reserve(64);
    tx_.reserve(4 * kMaxEncodedFrame);
  }

  int Run() {
    if (!o_.wait_for_port) {
      if (const std::string why = PortProblem(o_.port); !why.empty()) {
        WMR_LOG_ERROR(
            "serial port %s %s; connect the board, fix --port, or pass --wait-for-port "
            "(session: args: [--wait-for-port]) to wait for it",
            o_.port.c_str(), why.c_str());
        exit_reason_ = "serial port " + o_.port + " " + why;
        return Finish(kBridgeExitBadConfig);
      }
    }
    PublishHealth(msg::STARTING, "waiting for the DDS peers");
    if (!WaitForPeers()) return Finish(stop_.requested() ? kBridgeExitOk : kBridgeExitPeerMissing);
    WMR_LOG_INFO("%s role on %s at %u baud", o_.role == Role::kRobot ? "robot" : "controller",
                 o_.port.c_str(), o_.baud_rate);
    PublishHealth(msg::RUNNING, "");
    std::array<std::uint8_t, 512> buf{};
    next_cycle_ns_ = NowNs() + kCyclePeriodNs;
    while (!stop_.requested()) {
      const std::int64_t now = NowNs();
      AdvanceCycleClock(now);
      if (link_.state() != LinkState::kOpen) {
        bool reopened = false;
        std::error_code ec;
        if (ServiceLink(link_, backoff_, nanoseconds(now), reopened, ec)) {
          if (reopened) OnOpened();
        } else if (ec && ec != last_open_error_) {
          last_open_error_ = ec;
          WMR_LOG_WARN("cannot open %s: %s (retrying with backoff)", o_.port.c_str(),
                       ec.message().c_str());
        }
      }
      if (link_.state() == LinkState::kOpen) {
        std::error_code ec;
        const std::size_t n = link_.Read(buf, milliseconds(kReadTimeoutMs), ec);
        if (ec) {
          OnDisconnected(ec);
        } else if (n > 0) {
          frames_.clear();
          decoder_.Push(std::span<const std::uint8_t>(buf.data(), n), frames_);
          CountQuality(NowNs());
          for (const Message& m : frames_) OnFrame(m);
        }
      } else {
        stop_.WaitFor(milliseconds(kReadTimeoutMs));
      }
      ServeDds();
      Periodic(NowNs());
      if (o_.duration_s > 0.0 && session_start_ns_ > 0 &&
          static_cast<double>(NowNs() - session_start_ns_) * 1e-9 > o_.duration_s) {
        exit_reason_ = "duration reached";
        break;
      }
    }
    if (exit_reason_.empty()) exit_reason_ = "stopped by signal";
    if (link_.state() == LinkState::kOpen && in_session_ && o_.role == Role::kRobot) {
      SendSafeSetpoint();  // leave the robot stopped
    }
    return Finish(kBridgeExitOk);
  }

 private:
  // ---- the cycle clock -----------------------------------------------------------------------

  // The bridge's 10 ms cycle clock on absolute deadlines: one cycle per period the loop actually
  // lived through. Periods the process slept through (a host stall) are skipped and counted, so
  // a watchdog lag counted in these cycles is what the bridge itself could have done, not how long
  // the host was away. Checked every loop pass (at most kReadTimeoutMs apart).
  void AdvanceCycleClock(std::int64_t now) {
    if (now < next_cycle_ns_) return;
    const std::int64_t late = (now - next_cycle_ns_) / kCyclePeriodNs;
    ++cycle_;
    skipped_cycles_ += static_cast<std::uint64_t>(late);
    next_cycle_ns_ += (late + 1) * kCyclePeriodNs;
  }

  // ---- set-up ----------------------------------------------------------------------------

  bool WaitForPeers() {
    const std::int64_t deadline = NowNs() + static_cast<std::int64_t>(o_.startup_timeout_s * 1e9);
    while (!stop_.requested()) {
      const bool ok =
          o_.role == Role::kRobot
              ? sensor_writer_.status().matched() >= 1 && command_reader_.status().matched() >= 1
              : sensor_reader_.status().matched() >= 1 && command_writer_.status().matched() >= 1;
      if (ok) return true;
      if (NowNs() > deadline) {
        WMR_LOG_ERROR("no %s after %.1f s on the DDS domain",
                      o_.role == Role::kRobot ? "controller" : "plant", o_.startup_timeout_s);
        exit_reason_ = "peer missing";
        return false;
      }
      stop_.WaitFor(milliseconds(20));
    }
    exit_reason_ = "stopped by signal before start";
    return false;
  }

  // ---- the link ----------------------------------------------------------------------------

  // Why `port` cannot be opened now, or "" if it can (as far as existence and permissions go).
  static std::string PortProblem(const std::string& port) {
    struct stat st {};
    if (::stat(port.c_str(), &st) != 0) {
      return errno == ENOENT ? "does not exist"
                             : std::string("cannot be read: ") + std::strerror(errno);
    }
    if (::access(port.c_str(), R_OK | W_OK) != 0) {
      return std::string("cannot be opened for reading and writing: ") + std::strerror(errno);
    }
    return "";
  }

  void OnOpened() {
    ++stats_.opens;
    if (stats_.opens > 1) ++stats_.reconnects;
    AddLinkEvent("open");
    WMR_LOG_INFO("%s open (open #%llu): handshake", o_.port.c_str(),
                 static_cast<unsigned long long>(stats_.opens));
    last_open_error_ = {};
    StartHandshake();
  }

  void OnDisconnected(const std::error_code& ec) {
    ++stats_.disconnects;
    AddLinkEvent("disconnect");
    WMR_LOG_WARN("%s lost: %s; reconnecting", o_.port.c_str(), ec.message().c_str());
    in_session_ = false;
    backoff_.Reset(nanoseconds(NowNs()));
    backoff_.Failed(nanoseconds(NowNs()));  // first retry after the initial delay
  }

  void StartHandshake() {
    in_session_ = false;
    hello_attempts_ = 0;
    next_hello_ns_ = 0;
    have_report_cycle_ = false;
  }

  void SendHello(std::int64_t now) {
    tx_seq_ = 0;  // the host's counter restarts with HELLO
    nonce_ = static_cast<std::uint16_t>((now / 1000) & 0xFFFF);
    Hello h;
    h.role = o_.role;
    h.period_ms = 10;
    h.nonce = nonce_;
    Send(h);
    ++hello_attempts_;
    ++stats_.hellos;
    if (hello_attempts_ == kHelloAttemptsBeforeReport) {
      const DecoderCounters& c = decoder_.counters();
      WMR_LOG_WARN(
          "no board: %d HELLOs unanswered (%llu version errors, last foreign version "
          "%u); still trying",
          hello_attempts_, static_cast<unsigned long long>(c.version_errors),
          c.last_foreign_version);
    }
    next_hello_ns_ = now + kHelloIntervalNs;
  }

  template <class P>
  bool Send(const P& payload) {
    Message m;
    m.seq = tx_seq_;
    m.payload = payload;
    tx_.clear();
    const EncodeStatus st = EncodeTo(m, tx_);
    if (!IsEncoded(st)) return false;
    ++tx_seq_;
    std::error_code ec;
    link_.Write(tx_, ec);
    if (ec) {
      OnDisconnected(ec);
      return false;
    }
    ++stats_.frames_out;
    last_tx_ns_ = NowNs();
    return true;
  }

  void SendSafeSetpoint() {
    Setpoint sp;
    sp.answers = last_report_seq_;
    sp.enable = false;
    if (Send(sp)) ++stats_.safe_setpoints;
    last_safe_tx_ns_ = NowNs();
  }

  void OnFrame(const Message& m) {
    const std::int64_t now = NowNs();
    last_valid_ns_ = now;
    last_valid_cycle_ = cycle_;
    ++stats_.frames_in;
    if (link_safe_) LeaveLinkSafe(now);
    if (const auto* ack = std::get_if<HelloAck>(&m.payload)) {
      if (!in_session_ && ack->nonce == nonce_) {
        if (ack->result != WMR_HELLO_OK || ack->role != o_.role) {
          WMR_LOG_ERROR("the board refused the %s role (result %u)",
                        o_.role == Role::kRobot ? "robot" : "controller", ack->result);
          return;
        }
        in_session_ = true;
        ++stats_.handshakes;
        AddLinkEvent("handshake");
        if (session_start_ns_ == 0) session_start_ns_ = now;
        WMR_LOG_INFO("session open: board %u, firmware %u, capabilities 0x%04x", ack->board_id,
                     ack->fw_version, ack->capabilities);
      }
      return;
    }
    if (const auto* hb = std::get_if<Heartbeat>(&m.payload)) {
      if (rtt_probe_ns_ != 0) {
        if (rtt_ns_.size() < rtt_ns_.capacity()) rtt_ns_.push_back(now - rtt_probe_ns_);
        last_rtt_ns_ = now - rtt_probe_ns_;
        rtt_probe_ns_ = 0;
      }
      CheckBoardSession(hb->status);
      return;
    }
    if (const auto* f = std::get_if<Fault>(&m.payload)) {
      OnBoardFault(*f, now);
      return;
    }
    if (const auto* f = std::get_if<Estop>(&m.payload)) {
      ++stats_.estops;
      WMR_LOG_WARN("board ESTOP reason %u", f->reason);
      return;
    }
    if (!in_session_) return;
    if (const auto* r = std::get_if<SensorReport>(&m.payload)) {
      if (o_.role == Role::kRobot) OnSensorReport(m.seq, *r, now);
      CheckBoardSession(r->status);
    } else if (const auto* b = std::get_if<BoardSetpoint>(&m.payload)) {
      if (o_.role == Role::kController) OnBoardSetpoint(*b, now);
      CheckBoardSession(b->status);
    }
  }

  // A board that reports no session (it was reset) gets a new HELLO.
  void CheckBoardSession(std::uint8_t status) {
    if (in_session_ && (status & WMR_STATUS_HANDSHAKEN) == 0) {
      WMR_LOG_WARN("the board lost its session (reset?): handshake again");
      StartHandshake();
    }
  }

  // ---- robot role ------------------------------------------------------------------------------

  void OnSensorReport(std::uint8_t frame_seq, const SensorReport& r, std::int64_t now) {
    // Board time: its cycle counter, unwrapped, from the first report of the run.
    if (!have_report_cycle_) {
      have_report_cycle_ = true;
      if (!have_cycle0_) {
        have_cycle0_ = true;
        board_cycles_ = 0;
      }
    } else {
      board_cycles_ += static_cast<std::uint16_t>(r.cycle - last_cycle_);
    }
    last_cycle_ = r.cycle;
    const double t_s = static_cast<double>(board_cycles_) * o_.scenario.control_period_s;

    // Did the controller answer the previous sample?
    if (sample_seq_ > 0) {
      if (answered_[(sample_seq_ - 1) % kRing]) {
        command_miss_run_ = 0;
      } else {
        ++stats_.command_misses;
        ++command_miss_run_;
      }
    }
    const std::uint64_t k = sample_seq_++;
    answered_[k % kRing] = false;
    report_seq_[k % kRing] = frame_seq;
    report_rx_ns_[k % kRing] = now;
    last_report_seq_ = frame_seq;
    if ((r.status & WMR_STATUS_SAFE_STATE) != 0) ++stats_.board_safe_reports;

    model::Measurement m;
    m.seq = k;
    m.t_s = t_s;
    m.raw = {r.adc_linear, r.adc_rotary};
    m.errors = model::ErrorsFromPotentiometers(m.raw, o_.scenario.plant.sensor.potentiometer);
    m.w_rw_rad_s = r.wheel_speed_right_rad_s;
    m.w_lw_rad_s = r.wheel_speed_left_rad_s;
    m.l_m = r.torch_length_m;
    m.omega_r_rad_s =
        model::Reference(o_.scenario.plant.path, o_.scenario.plant.nu_r_m_s, t_s).omega_r_rad_s;
    msg::SensorSample s = codec::ToSensorSample(m, o_.robot_id, NowNs());
    s.flags(static_cast<std::uint32_t>(r.status) | (static_cast<std::uint32_t>(r.faults) << 8));
    sensor_writer_.Write(s);
    ++stats_.cycles;

    if (command_miss_run_ >= o_.command_timeout_cycles) {
      if (!command_safe_) {
        command_safe_ = true;
        ++stats_.command_safe_entries;
        AddEvent("enter", "no wmr/command for " + std::to_string(command_miss_run_) + " cycles",
                 now);
        PublishHealth(msg::SAFE_STATE, "no command: SETPOINT zero");
      }
      SendSafeSetpoint();
    }
  }

  void OnCommand(const msg::Command& c, std::int64_t now) {
    if (c.robot_id() != o_.robot_id) return;
    if (sample_seq_ == 0 || c.seq() >= sample_seq_ || c.seq() + 8 < sample_seq_ ||
        answered_[c.seq() % kRing]) {
      ++stats_.stale_commands;
      return;
    }
    answered_[c.seq() % kRing] = true;
    const std::uint8_t answers = report_seq_[c.seq() % kRing];
    if (latency_ns_.size() < latency_ns_.capacity()) {
      latency_ns_.push_back(now - report_rx_ns_[c.seq() % kRing]);
    }
    bool valid = false;
    const model::Command cmd = codec::ToCommand(c, &valid);
    if (command_safe_ && c.seq() + 1 == sample_seq_) {
      command_safe_ = false;
      command_miss_run_ = 0;
      AddEvent("resume", "wmr/command answers again", now);
      PublishHealth(msg::RUNNING, "commands resumed");
    }
    if (link_safe_ || command_safe_ || link_bad_) {
      SendSafeSetpoint();
      return;
    }
    if (!valid || cmd.mode != model::CommandMode::kWheelSpeed) {
      ++stats_.refused_commands;
      if (!warned_torque_) {
        warned_torque_ = true;
        WMR_LOG_ERROR(
            "wmr/command is not in WHEEL_SPEED mode: the boards take wheel speed "
            "set-points (run wmr-controller with --set controller.output=wheel_speed);"
            " sending SETPOINT zero");
      }
      SendSafeSetpoint();
      return;
    }
    Setpoint sp;
    sp.wheel_speed_right_rad_s = cmd.wheel_speed_sp_rad_s(0);
    sp.wheel_speed_left_rad_s = cmd.wheel_speed_sp_rad_s(1);
    sp.torch_rate_m_s = cmd.torch_rate_m_s;
    sp.answers = answers;
    sp.enable = true;
    if (!Send(sp)) {
      ++stats_.refused_commands;  // NaN or out of the wire range: nothing plausible on the wire
      SendSafeSetpoint();
    } else {
      ++stats_.setpoints;
    }
  }

  // ---- controller role -------------------------------------------------------------------------

  void OnSensorSample(const msg::SensorSample& s, std::int64_t now) {
    if (s.robot_id() != o_.robot_id) return;
    ++stats_.cycles;
    // The previous sample's answer is due by now.
    if (have_sample_ && !last_sample_answered_) {
      ++stats_.board_deadline_misses;
      ++board_miss_run_;
    } else {
      board_miss_run_ = 0;
    }
    have_sample_ = true;
    last_sample_rx_ns_ = now;
    last_sample_answered_ = false;
    last_sample_seq_ = s.seq();
    if (!in_session_ || link_safe_ || link_bad_ || board_miss_run_ >= 2) {
      // The simulated robot's safe state: wheels stopped, torch held. A board answer to this
      // sample, if it comes, replaces it (not while the link is bad: the board is stopped).
      PublishCommand(model::SafeCommand(), s.seq());
      ++stats_.safe_commands;
      if (!in_session_ || link_bad_) return;
    }
    if (s.pot_linear_raw() == 0 && s.pot_angle_raw() == 0 && !warned_raw_) {
      warned_raw_ = true;
      WMR_LOG_WARN(
          "wmr/sensor carries no potentiometer counts: run wmr-plant with a "
          "potentiometer scenario (sensor.errors: potentiometer)");
    }
    SimSensor sim;
    sim.adc_linear = std::min<std::uint16_t>(s.pot_linear_raw(), WMR_ADC_MAX);
    sim.adc_rotary = std::min<std::uint16_t>(s.pot_angle_raw(), WMR_ADC_MAX);
    sim.wheel_speed_right_rad_s = s.w_rw_rad_s();
    sim.wheel_speed_left_rad_s = s.w_lw_rad_s();
    sim.torch_length_m = s.l_m();
    sim.omega_ref_rad_s = s.omega_r_rad_s();
    const std::uint8_t frame_seq = tx_seq_;
    if (Send(sim)) {
      sim_dds_seq_[frame_seq] = s.seq();
      sim_t_s_[frame_seq] = s.t_s();
      sim_sent_ns_[frame_seq] = now;
      sim_valid_[frame_seq] = true;
    }
  }

  void OnBoardSetpoint(const BoardSetpoint& b, std::int64_t now) {
    if (!sim_valid_[b.answers]) {
      ++stats_.stale_board_setpoints;
      return;
    }
    sim_valid_[b.answers] = false;
    const std::uint64_t seq = sim_dds_seq_[b.answers];
    if (latency_ns_.size() < latency_ns_.capacity()) {
      latency_ns_.push_back(now - sim_sent_ns_[b.answers]);
    }
    if (seq == last_sample_seq_) last_sample_answered_ = true;
    if (seq + 1 < last_sample_seq_ || link_bad_) {
      ++stats_.stale_board_setpoints;
      return;
    }
    model::Command c = model::SafeCommand();
    c.wheel_speed_sp_rad_s = {b.wheel_speed_right_rad_s, b.wheel_speed_left_rad_s};
    c.torch_rate_m_s = b.torch_rate_m_s;
    PublishCommand(c, seq);
    PublishBoardState(b, seq, sim_t_s_[b.answers]);
    ++stats_.setpoints;
  }

  // The board's sliding variables (BOARD_SETPOINT s1, s2, Eq. (33), in wire resolution: 1e-4 m/s,
  // 1e-3 rad/s) on wmr/controller_state, for the sample they answer. u1, u2 and the error rates
  // are not on the wire: NaN.
  void PublishBoardState(const BoardSetpoint& b, std::uint64_t seq, double t_s) {
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    msg::ControllerState st;
    st.robot_id(o_.robot_id);
    st.seq(seq);
    st.t_s(t_s);
    st.stamp_ns(NowNs());
    st.s1(b.s1_m_s);
    st.s2(b.s2_rad_s);
    st.u1(kUnknown);
    st.u2(kUnknown);
    st.e1_dot(kUnknown);
    st.e3_dot(kUnknown);
    st.saturated(0);
    if (state_writer_.Write(st)) ++stats_.controller_states;
  }

  void PublishCommand(const model::Command& c, std::uint64_t seq) {
    command_writer_.Write(codec::ToCommandMsg(c, o_.robot_id, seq, NowNs()));
  }

  // ---- DDS, periodic work
  // ------------------------------------------------------------------------

  void ServeDds() {
    const std::int64_t now = NowNs();
    if (o_.role == Role::kRobot) {
      msg::Command c;
      while (command_reader_.Take(c)) OnCommand(c, now);
    } else {
      msg::SensorSample s;
      while (sensor_reader_.Take(s)) OnSensorSample(s, now);
    }
  }

  void Periodic(std::int64_t now) {
    if (link_.state() == LinkState::kOpen) {
      if (!in_session_ && now >= next_hello_ns_) SendHello(now);
      if (in_session_) {
        if (rtt_probe_ns_ != 0 && now - rtt_probe_ns_ > 10 * kRttProbeNs / 10) rtt_probe_ns_ = 0;
        if (rtt_probe_ns_ == 0 && now - last_probe_ns_ >= kRttProbeNs) {
          Heartbeat hb;
          hb.cycle = static_cast<std::uint16_t>(stats_.frames_out);
          if (Send(hb)) rtt_probe_ns_ = last_probe_ns_ = now;
        } else if (now - last_tx_ns_ >= kIdleHeartbeatNs) {
          Send(Heartbeat{});
        }
      }
    }
    // Watchdog: the board has gone quiet.
    // Cyclic traffic (robot role; controller role while samples flow) is held to the link
    // timeout; an idle board sends only a HEARTBEAT every 100 ms, held to 300 ms (PROTOCOL.md 3).
    const auto timeout_ns = static_cast<std::int64_t>(o_.link_timeout_s * 1e9);
    const bool cyclic = o_.role == Role::kRobot || now - last_sample_rx_ns_ < timeout_ns;
    if (session_start_ns_ != 0 && !link_safe_ &&
        now - last_valid_ns_ > (cyclic ? timeout_ns : 300 * kMs)) {
      EnterLinkSafe(now);
    }
    CheckQuality(now);
    if ((link_safe_ || link_bad_) && o_.role == Role::kRobot && link_.state() == LinkState::kOpen &&
        now - last_safe_tx_ns_ >= kSafeRepeatNs) {
      SendSafeSetpoint();
    }
    if (now - last_health_ns_ >= 1000 * kMs) {
      PublishHealth(link_safe_ || command_safe_ || link_bad_ ? msg::SAFE_STATE : msg::RUNNING,
                    LinkSummary());
    }
  }

  // ---- link quality (PROTOCOL.md 3) ------------------------------------------------------

  // The decoder's accepted and rejected frames since the last call into the window.
  void CountQuality(std::int64_t now) {
    const DecoderCounters& c = decoder_.counters();
    quality_.Add(now, c.frames_ok - seen_ok_, c.rejected_frames() - seen_rejected_);
    seen_ok_ = c.frames_ok;
    seen_rejected_ = c.rejected_frames();
  }

  // Link bad: ESTOP reason 10 (repeated every 100 ms, frames get lost on a bad link) and the
  // safe state. Left once a whole window since has not been bad: a new HELLO clears the board's
  // latched ESTOP, and the board drives again on the next enabled set-point.
  void CheckQuality(std::int64_t now) {
    const LinkQuality q = quality_.Evaluate(now);
    if (q.frames >= o_.link_quality.min_frames)
      max_ratio_seen_ = std::max(max_ratio_seen_, q.ratio);
    if (!link_bad_) {
      if (in_session_ && q.bad) EnterLinkBad(now, q);
      return;
    }
    if (link_.state() == LinkState::kOpen && now - last_estop_tx_ns_ >= kEstopRepeatNs) SendEstop();
    if (now - link_bad_since_ >= o_.link_quality.window_ns && !q.bad) {
      link_bad_ = false;
      AddEvent("resume", "link quality back: " + QualityText(q) + "; new handshake", now);
      WMR_LOG_INFO("link quality back after %.0f ms (%s): handshake again",
                   static_cast<double>(now - link_bad_since_) / 1e6, QualityText(q).c_str());
      PublishHealth(msg::RUNNING, "link quality back");
      StartHandshake();
    }
  }

  void EnterLinkBad(std::int64_t now, const LinkQuality& q) {
    link_bad_ = true;
    link_bad_since_ = now;
    ++stats_.link_bad_entries;
    const std::string why = "link bad: " + QualityText(q) + ": ESTOP";
    AddEvent("enter", why, now);
    WMR_LOG_WARN("%s (reason 10), safe state", why.c_str());
    SendEstop();
    if (o_.role == Role::kRobot) SendSafeSetpoint();
    PublishHealth(msg::SAFE_STATE, why);
  }

  std::string QualityText(const LinkQuality& q) const {
    char buf[120];
    std::snprintf(buf, sizeof buf, "%.1f %% of %llu frames rejected over %.0f ms", q.ratio * 100,
                  static_cast<unsigned long long>(q.frames),
                  static_cast<double>(o_.link_quality.window_ns) / 1e6);
    return buf;
  }

  void SendEstop() {
    Estop e;
    e.reason = WMR_REASON_PROTOCOL;
    e.cycle = static_cast<std::uint16_t>(cycle_);
    if (Send(e)) ++stats_.estops_sent;
    last_estop_tx_ns_ = NowNs();
  }

  // A FAULT from the board (its own watchdog, or a hardware fault): reported on wmr/health and
  // in the stats; the board is in its safe state.
  void OnBoardFault(const Fault& f, std::int64_t now) {
    ++stats_.faults;
    char buf[120];
    std::snprintf(buf, sizeof buf, "board FAULT reason %u (%s) detail %u at board cycle %u",
                  f.reason, ReasonName(f.reason), f.detail, f.cycle);
    WMR_LOG_WARN("%s", buf);
    if (board_faults_.size() < 1000) {
      board_faults_.push_back({{"reason", f.reason},
                               {"name", ReasonName(f.reason)},
                               {"detail", f.detail},
                               {"board_cycle", f.cycle},
                               {"stamp_ns", now},
                               {"cycle", cycle_}});
    }
    PublishHealth(msg::SAFE_STATE, buf);
  }

  static const char* ReasonName(std::uint8_t reason) {
    switch (reason) {
      case WMR_REASON_OPERATOR:
        return "operator";
      case WMR_REASON_LINK_TIMEOUT:
        return "link timeout";
      case WMR_REASON_SETPOINT_INVALID:
        return "invalid set-point";
      case WMR_REASON_I2C:
        return "I2C";
      case WMR_REASON_ADC:
        return "A/D";
      case WMR_REASON_SERVO:
        return "servo";
      case WMR_REASON_TORCH_LIMIT:
        return "torch limit";
      case WMR_REASON_OVERRUN:
        return "cycle overrun";
      case WMR_REASON_TRACKING_LIMIT:
        return "tracking limit";
      case WMR_REASON_PROTOCOL:
        return "protocol";
      case WMR_REASON_SHUTDOWN:
        return "shutdown";
      default:
        return "unknown";  // accepted all the same (PROTOCOL.md 2)
    }
  }

  void EnterLinkSafe(std::int64_t now) {
    link_safe_ = true;
    ++stats_.link_safe_entries;
    AddEvent("enter",
             "no valid frame from the board for " +
                 std::to_string(static_cast<int>(o_.link_timeout_s * 1e3)) + " ms",
             now);
    WMR_LOG_WARN("board link silent for %.0f ms: safe state (%s)",
                 static_cast<double>(now - last_valid_ns_) / 1e6,
                 o_.role == Role::kRobot ? "SETPOINT zero, torch held" : "safe commands");
    if (o_.role == Role::kRobot && link_.state() == LinkState::kOpen) SendSafeSetpoint();
    PublishHealth(msg::SAFE_STATE, "board link lost");
  }

  void LeaveLinkSafe(std::int64_t now) {
    link_safe_ = false;
    AddEvent("resume", "valid frames from the board again", now);
    WMR_LOG_INFO("board link back after %.0f ms",
                 static_cast<double>(now - link_safe_since_) / 1e6);
    PublishHealth(msg::RUNNING, "board link back");
  }

  void AddEvent(const char* event, const std::string& why, std::int64_t now) {
    if (std::string_view(event) == "enter") link_safe_since_ = now;
    events_.push_back({{"event", event},
                       {"stamp_ns", now},
                       {"last_valid_frame_ns", last_valid_ns_},
                       {"silence_ms", static_cast<double>(now - last_valid_ns_) / 1e6},
                       {"cycle", cycle_},
                       {"last_valid_frame_cycle", last_valid_cycle_},
                       {"sample", o_.role == Role::kRobot ? sample_seq_ : last_sample_seq_},
                       {"reason", why}});
  }

  // Opens, disconnects and handshakes (CLOCK_MONOTONIC), for the stats file; bounded.
  void AddLinkEvent(const char* event) {
    if (link_events_.size() < 1000)
      link_events_.push_back({{"event", event}, {"stamp_ns", NowNs()}});
  }

  std::string LinkSummary() const {
    const DecoderCounters& c = decoder_.counters();
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "link %s: in %llu out %llu crc %llu rejected %llu resyncs %llu gaps %llu rtt "
                  "%.2f ms",
                  ToString(link_.state()).data(), static_cast<unsigned long long>(c.frames_ok),
                  static_cast<unsigned long long>(stats_.frames_out),
                  static_cast<unsigned long long>(c.crc_errors),
                  static_cast<unsigned long long>(c.rejected_frames()),
                  static_cast<unsigned long long>(c.resyncs),
                  static_cast<unsigned long long>(c.sequence_gaps),
                  static_cast<double>(last_rtt_ns_) / 1e6);
    return buf;
  }

  void PublishHealth(msg::ProcessState state, const std::string& message) {
    last_health_ns_ = NowNs();
    msg::Health h;
    h.robot_id(o_.robot_id);
    h.process("wmr-serial-bridge");
    h.stamp_ns(last_health_ns_);
    h.state(state);
    h.cycles(stats_.cycles);
    h.deadline_misses(stats_.command_misses + stats_.board_deadline_misses);
    h.late_samples(stats_.stale_commands + stats_.stale_board_setpoints);
    h.overruns(0);
    h.liveliness_lost(0);
    h.message(message.substr(0, 255));
    health_.Write(h);
  }

  int Finish(int rc) {
    PublishHealth(rc == kBridgeExitOk ? msg::STOPPING : msg::FAULT, exit_reason_);
    const DecoderCounters& c = decoder_.counters();
    WMR_LOG_INFO("%s: %s", exit_reason_.c_str(), LinkSummary().c_str());
    if (!o_.stats_file.empty()) {
      nlohmann::json j = {
          {"process", "wmr-serial-bridge"},
          {"role", o_.role == Role::kRobot ? "robot" : "controller"},
          {"cycles", stats_.cycles},
          {"clock_cycles", cycle_},
          {"skipped_clock_cycles", skipped_cycles_},
          {"link_timeout_cycles",
           static_cast<int>(std::ceil(o_.link_timeout_s * 1e9 / kCyclePeriodNs - 1e-9))},
          {"frames_in", c.frames_ok},
          {"frames_out", stats_.frames_out},
          {"bytes_in", c.bytes},
          {"decoder",
           {{"crc_errors", c.crc_errors},
            {"length_errors", c.length_errors},
            {"version_errors", c.version_errors},
            {"unknown_id_errors", c.unknown_id_errors},
            {"cobs_errors", c.cobs_errors},
            {"overlong_errors", c.overlong_errors},
            {"range_errors", c.range_errors},
            {"rejected_frames", c.rejected_frames()},
            {"garbage_bytes", c.garbage_bytes},
            {"resyncs", c.resyncs},
            {"sequence_gaps", c.sequence_gaps},
            {"frames_missed", c.frames_missed}}},
          {"opens", stats_.opens},
          {"reconnects", stats_.reconnects},
          {"disconnects", stats_.disconnects},
          {"hellos", stats_.hellos},
          {"handshakes", stats_.handshakes},
          {"setpoints", stats_.setpoints},
          {"controller_states", stats_.controller_states},
          {"safe_setpoints", stats_.safe_setpoints},
          {"safe_commands", stats_.safe_commands},
          {"command_misses", stats_.command_misses},
          {"board_deadline_misses", stats_.board_deadline_misses},
          {"stale_commands", stats_.stale_commands},
          {"refused_commands", stats_.refused_commands},
          {"stale_board_setpoints", stats_.stale_board_setpoints},
          {"board_safe_reports", stats_.board_safe_reports},
          {"link_safe_entries", stats_.link_safe_entries},
          {"command_safe_entries", stats_.command_safe_entries},
          {"link_bad_entries", stats_.link_bad_entries},
          {"estops_sent", stats_.estops_sent},
          {"link_quality",
           {{"max_rejected_ratio", o_.link_quality.max_rejected_ratio},
            {"window_ms", static_cast<double>(o_.link_quality.window_ns) / 1e6},
            {"min_frames", o_.link_quality.min_frames},
            {"max_ratio_seen", max_ratio_seen_}}},
          {"board_faults_received", stats_.faults},
          {"board_faults", board_faults_},
          {"safe_state_events", events_},
          {"link_events", link_events_},
          {"rtt_us", Percentiles(rtt_ns_)},
          {o_.role == Role::kRobot ? "report_to_setpoint_us" : "sim_sensor_to_board_setpoint_us",
           Percentiles(latency_ns_)},
          {"exit_code", rc},
          {"exit_reason", exit_reason_}};
      std::ofstream(o_.stats_file) << j.dump(2) << "\n";
    }
    health_.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
    return rc;
  }

  struct Stats {
    std::uint64_t cycles = 0, frames_in = 0, frames_out = 0, opens = 0, reconnects = 0;
    std::uint64_t disconnects = 0, hellos = 0, handshakes = 0, setpoints = 0;
    std::uint64_t safe_setpoints = 0, safe_commands = 0, command_misses = 0;
    std::uint64_t board_deadline_misses = 0, stale_commands = 0, refused_commands = 0;
    std::uint64_t stale_board_setpoints = 0, board_safe_reports = 0, link_safe_entries = 0;
    std::uint64_t command_safe_entries = 0, faults = 0, estops = 0, controller_states = 0;
    std::uint64_t link_bad_entries = 0, estops_sent = 0;
  };

  static constexpr std::size_t kRing = 256;
  static constexpr long kReadTimeoutMs = 5;

  const BridgeOptions& o_;
  app::StopSignal& stop_;
  AsioSerialLink link_;
  ReconnectBackoff backoff_;
  std::error_code last_open_error_;
  dds::ParticipantFactory factory_;
  dds::Node node_;
  dds::Writer<msg::SensorSample> sensor_writer_;
  dds::Reader<msg::Command> command_reader_;
  dds::Writer<msg::Command> command_writer_;
  dds::Writer<msg::ControllerState> state_writer_;
  dds::Reader<msg::SensorSample> sensor_reader_;
  dds::Writer<msg::Health> health_;

  StreamDecoder decoder_;
  LinkQualityWindow quality_;
  std::uint64_t seen_ok_ = 0, seen_rejected_ = 0;  // decoder counters already in quality_
  bool link_bad_ = false;
  std::int64_t link_bad_since_ = 0;
  std::int64_t last_estop_tx_ns_ = 0;
  double max_ratio_seen_ = 0.0;  // over windows with at least min_frames
  nlohmann::json board_faults_ = nlohmann::json::array();
  std::vector<Message> frames_;
  std::vector<std::uint8_t> tx_;
  std::uint8_t tx_seq_ = 0;
  std::uint16_t nonce_ = 0;
  bool in_session_ = false;
  int hello_attempts_ = 0;
  std::int64_t next_hello_ns_ = 0;
  std::int64_t session_start_ns_ = 0;
  std::int64_t last_valid_ns_ = 0;
  std::int64_t last_tx_ns_ = 0;
  std::int64_t last_safe_tx_ns_ = 0;
  std::int64_t last_health_ns_ = 0;
  std::int64_t rtt_probe_ns_ = 0;
  std::int64_t last_probe_ns_ = 0;
  std::int64_t last_rtt_ns_ = 0;
  std::int64_t link_safe_since_ = 0;
  std::int64_t next_cycle_ns_ = 0;
  std::uint64_t cycle_ = 0;             // the cycle clock: cycles lived through
  std::uint64_t skipped_cycles_ = 0;    // periods slept through (host stalls)
  std::uint64_t last_valid_cycle_ = 0;  // cycle_ when the last valid frame arrived
  bool link_safe_ = false;
  bool command_safe_ = false;
  bool warned_torque_ = false;
  bool warned_raw_ = false;

  // robot role
  bool have_report_cycle_ = false;
  bool have_cycle0_ = false;
  std::uint16_t last_cycle_ = 0;
  std::uint64_t board_cycles_ = 0;
  std::uint64_t sample_seq_ = 0;
  int command_miss_run_ = 0;
  std::uint8_t last_report_seq_ = 0;
  std::array<bool, kRing> answered_{};
  std::array<std::uint8_t, kRing> report_seq_{};
  std::array<std::int64_t, kRing> report_rx_ns_{};

  // controller role
  bool have_sample_ = false;
  bool last_sample_answered_ = false;
  std::uint64_t last_sample_seq_ = 0;
  std::int64_t last_sample_rx_ns_ = 0;
  int board_miss_run_ = 0;
  std::array<std::uint64_t, 256> sim_dds_seq_{};
  std::array<double, 256> sim_t_s_{};
  std::array<std::int64_t, 256> sim_sent_ns_{};
  std::array<bool, 256> sim_valid_{};

  std::vector<std::int64_t> rtt_ns_;
  std::vector<std::int64_t> latency_ns_;
  Stats stats_;
  nlohmann::json events_ = nlohmann::json::array();
  nlohmann::json link_events_ = nlohmann::json::array();
  std::string exit_reason_;
};

}  // namespace

int RunBridge(const BridgeOptions& options, app::StopSignal& stop) {
  BridgeNode node(options, stop);
  return node.Run();
}

}  // namespace wmr::serial
