#include "wmr/serial/board_session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "wmr/serial/codec.h"

namespace wmr::serial {
namespace {

std::string Fmt(const char* format, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}

[[noreturn]] void Bad(const char* name, double value, const char* why) {
  throw std::invalid_argument(Fmt("BoardSessionConfig.%s = %g: %s", name, value, why));
}

}  // namespace

std::int64_t CheckLinkPeriod(double period_s) {
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    throw std::invalid_argument(
        Fmt("control_period_s = %g: must be positive and finite", period_s));
  }
  const auto ns = static_cast<std::int64_t>(std::llround(period_s * 1e9));
  if (ns != kProtocolPeriodNs) {
    throw std::invalid_argument(
        Fmt("control_period_s = %g s: the board link protocol v1 runs at 10 ms only (HELLO "
            "period_ms, the board's cycle counter and its timeouts are in 10 ms cycles; "
            "PROTOCOL.md 2, 3); set control_period_s: 0.01 for serial HIL runs",
            period_s));
  }
  return ns;
}

void Validate(const BoardSessionConfig& c) {
  if (c.role != Role::kRobot && c.role != Role::kController) {
    Bad("role", static_cast<double>(c.role), "must be robot or controller");
  }
  CheckLinkPeriod(c.period_s);
  auto positive = [](const char* name, std::int64_t v) {
    if (v <= 0) Bad(name, static_cast<double>(v), "must be positive");
  };
  positive("link_timeout_ns", c.link_timeout_ns);
  positive("idle_link_timeout_ns", c.idle_link_timeout_ns);
  positive("hello_interval_ns", c.hello_interval_ns);
  positive("idle_heartbeat_ns", c.idle_heartbeat_ns);
  positive("rtt_probe_interval_ns", c.rtt_probe_interval_ns);
  positive("estop_repeat_ns", c.estop_repeat_ns);
  if (c.command_timeout_cycles < 1) {
    Bad("command_timeout_cycles", c.command_timeout_cycles, "must be at least 1");
  }
  if (c.board_misses_before_safe < 1) {
    Bad("board_misses_before_safe", c.board_misses_before_safe, "must be at least 1");
  }
  gate::Validate(c.gate);
  if (c.gate.window_samples > 255) {
    Bad("gate.window_samples", static_cast<double>(c.gate.window_samples), "must be in 1 .. 255");
  }
  positive("param_ack_timeout_ns", c.param_ack_timeout_ns);
  if (c.param_attempts < 1) Bad("param_attempts", c.param_attempts, "must be at least 1");
  if (c.hello_attempts_before_report < 1) {
    Bad("hello_attempts_before_report", c.hello_attempts_before_report, "must be at least 1");
  }
  if (!(c.link_quality.max_rejected_ratio >= 0.0 && c.link_quality.max_rejected_ratio <= 1.0)) {
    Bad("link_quality.max_rejected_ratio", c.link_quality.max_rejected_ratio, "must be in [0, 1]");
  }
  // LinkQualityWindow checks its own window and bucket count at construction.
}

const char* ReasonName(std::uint8_t reason) {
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

const char* ParamStatusName(std::uint8_t status) {
  switch (status) {
    case WMR_PARAM_OK:
      return "ok";
    case WMR_PARAM_UNKNOWN:
      return "unknown name";
    case WMR_PARAM_OUT_OF_RANGE:
      return "out of range";
    case 3:
      return "not finite";
    case 4:
      return "wrong type";
    case WMR_PARAM_MALFORMED:
      return "malformed";
    case WMR_PARAM_TOO_LATE:
      return "too late";
    case WMR_PARAM_INVALID:
      return "invalid";
    case WMR_PARAM_NOT_SUPPORTED:
      return "not supported";
    case WMR_PARAM_NO_ANSWER:
      return "no answer";
    default:
      return "unknown status";
  }
}

BoardSession::BoardSession(const BoardSessionConfig& config)
    : c_((Validate(config), config)),
      period_ns_(CheckLinkPeriod(config.period_s)),
      gate_(config.gate),
      quality_(config.link_quality) {
  frames_.reserve(64);
  out_.tx.reserve(8 * kMaxEncodedFrame);
  out_.events.reserve(16);
}

int BoardSession::link_timeout_cycles() const {
  return static_cast<int>(
      std::ceil(static_cast<double>(c_.link_timeout_ns) / static_cast<double>(period_ns_) - 1e-9));
}

// ---- entry points ---------------------------------------------------------------------------

void BoardSession::Begin(std::int64_t now) {
  out_.tx.clear();
  out_.events.clear();
  now_ = now;
  if (!clock_started_) Start(now);
  AdvanceCycleClock(now);
}

void BoardSession::Start(std::int64_t now_ns) {
  clock_started_ = true;
  next_cycle_ns_ = now_ns + period_ns_;
}

// The session's cycle clock on absolute deadlines: one cycle per period the caller actually
// lived through. Periods the process slept through (a host stall) are skipped and counted, so a
// watchdog lag counted in these cycles is what the host itself could have done, not how long it
// was away. Advanced on every call.
void BoardSession::AdvanceCycleClock(std::int64_t now) {
  if (now < next_cycle_ns_) return;
  const std::int64_t late = (now - next_cycle_ns_) / period_ns_;
  ++cycle_;
  skipped_cycles_ += static_cast<std::uint64_t>(late);
  next_cycle_ns_ += (late + 1) * period_ns_;
}

const SessionOutput& BoardSession::OnLinkOpened(std::int64_t now_ns) {
  Begin(now_ns);
  link_open_ = true;
  ++n_.opens;
  if (n_.opens > 1) ++n_.reconnects;
  AddLinkEvent("open");
  Log(LogLevel::kInfo, Fmt("%s open (open #%llu): handshake", c_.link_name.c_str(),
                           static_cast<unsigned long long>(n_.opens)));
  StartHandshake();
  return out_;
}

const SessionOutput& BoardSession::OnLinkLost(std::int64_t now_ns, const std::string& why) {
  Begin(now_ns);
  if (!link_open_) return out_;
  link_open_ = false;
  ++n_.disconnects;
  AddLinkEvent("disconnect");
  Log(LogLevel::kWarn, Fmt("%s lost: %s; reconnecting", c_.link_name.c_str(), why.c_str()));
  in_session_ = false;
  return out_;
}

const SessionOutput& BoardSession::OnBytes(std::span<const std::uint8_t> bytes,
                                           std::int64_t now_ns) {
  Begin(now_ns);
  frames_.clear();
  decoder_.Push(bytes, frames_);
  CountQuality();
  for (const Message& m : frames_) OnFrame(m);
  return out_;
}

const SessionOutput& BoardSession::Tick(std::int64_t now_ns) {
  Begin(now_ns);
  Periodic();
  return out_;
}

const SessionOutput& BoardSession::Stop(std::int64_t now_ns) {
  Begin(now_ns);
  if (link_open_ && in_session_ && c_.role == Role::kRobot) SendSafeSetpoint();
  return out_;
}

// ---- outputs --------------------------------------------------------------------------------

void BoardSession::Log(LogLevel level, std::string text) {
  out_.events.emplace_back(SessionLog{level, std::move(text)});
}

void BoardSession::StateChange(Change what, std::string message) {
  const bool enters_safe = what == Change::kLinkLost || what == Change::kLinkBad ||
                           what == Change::kCommandLost || what == Change::kBoardFault;
  out_.events.emplace_back(SessionStateChange{what, enters_safe, std::move(message)});
}

// Encodes one frame into the output. Not encoded (a NaN or out-of-range set-point, PROTOCOL.md
// 4) or no open link: nothing is sent and false is returned.
template <class P>
bool BoardSession::Send(const P& payload) {
  if (!link_open_) return false;
  Message m;
  m.seq = tx_seq_;
  m.payload = payload;
  if (!IsEncoded(EncodeTo(m, out_.tx))) return false;
  ++tx_seq_;
  ++n_.frames_out;
  last_tx_ns_ = now_;
  return true;
}

void BoardSession::SendSafeSetpoint() {
  if (Send(SafeSetpoint(last_report_seq_))) ++n_.safe_setpoints;
  last_safe_tx_ns_ = now_;
}

void BoardSession::SendEstop() {
  Estop e;
  e.reason = WMR_REASON_PROTOCOL;
  e.cycle = static_cast<std::uint16_t>(cycle_);
  if (Send(e)) ++n_.estops_sent;
  last_estop_tx_ns_ = now_;
}

// ---- the handshake and the frames -------------------------------------------------------------

void BoardSession::StartHandshake() {
  // A change on the link when it went down (or the board reset) goes out again in the new
  // session; the board acknowledges a request id it has applied already without applying it
  // twice (PROTOCOL.md 2, "Live parameters").
  if (!params_.empty() && params_.front().sent) params_.front().resend = true;
  in_session_ = false;
  hello_attempts_ = 0;
  next_hello_ns_ = 0;
  have_report_cycle_ = false;
}

void BoardSession::SendHello() {
  tx_seq_ = 0;  // the host's counter restarts with HELLO
  nonce_ = static_cast<std::uint16_t>((now_ / 1000) & 0xFFFF);
  if (!param_ids_seeded_) {
    // PARAM_SET request ids start from the first nonce, not from 1: a board that outlives this
    // bridge remembers the last id it applied, and a restarted bridge must not repeat it.
    param_ids_seeded_ = true;
    next_param_wire_id_ = nonce_ == 0 ? std::uint16_t{1} : nonce_;
  }
  Hello h;
  h.role = c_.role;
  h.period_ms = static_cast<std::uint8_t>(period_ns_ / 1'000'000);
  h.nonce = nonce_;
  Send(h);
  ++hello_attempts_;
  ++n_.hellos;
  if (hello_attempts_ == c_.hello_attempts_before_report) {
    const DecoderCounters& d = decoder_.counters();
    Log(LogLevel::kWarn,
        Fmt("no board: %d HELLOs unanswered (%llu version errors, last foreign version %u); "
            "still trying",
            hello_attempts_, static_cast<unsigned long long>(d.version_errors),
            d.last_foreign_version));
  }
  next_hello_ns_ = now_ + c_.hello_interval_ns;
}

void BoardSession::OnFrame(const Message& m) {
  last_valid_ns_ = now_;
  last_valid_cycle_ = cycle_;
  ++n_.frames_in;
  if (link_safe_) LeaveLinkSafe();
  if (const auto* ack = std::get_if<HelloAck>(&m.payload)) {
    if (!in_session_ && ack->nonce == nonce_) {
      if (ack->result != WMR_HELLO_OK || ack->role != c_.role) {
        Log(LogLevel::kError, Fmt("the board refused the %s role (result %u)",
                                  c_.role == Role::kRobot ? "robot" : "controller", ack->result));
        return;
      }
      in_session_ = true;
      capabilities_ = ack->capabilities;
      ++n_.handshakes;
      AddLinkEvent("handshake");
      if (session_start_ns_ == 0) session_start_ns_ = now_;
      Log(LogLevel::kInfo, Fmt("session open: board %u, firmware %u, capabilities 0x%04x",
                               ack->board_id, ack->fw_version, ack->capabilities));
      StateChange(Change::kHandshake, "");
    }
    return;
  }
  if (const auto* hb = std::get_if<Heartbeat>(&m.payload)) {
    if (rtt_probe_ns_ != 0) {
      rtt_.Add(now_ - rtt_probe_ns_);
      last_rtt_ns_ = now_ - rtt_probe_ns_;
      rtt_probe_ns_ = 0;
    }
    CheckBoardSession(hb->status);
    return;
  }
  if (const auto* f = std::get_if<Fault>(&m.payload)) {
    OnBoardFault(*f);
    return;
  }
  if (const auto* e = std::get_if<Estop>(&m.payload)) {
    ++n_.estops;
    Log(LogLevel::kWarn, Fmt("board ESTOP reason %u", e->reason));
    return;
  }
  if (!in_session_) return;
  if (const auto* r = std::get_if<SensorReport>(&m.payload)) {
    if (c_.role == Role::kRobot) OnSensorReport(m.seq, *r);
    CheckBoardSession(r->status);
  } else if (const auto* b = std::get_if<BoardSetpoint>(&m.payload)) {
    if (c_.role == Role::kController) OnBoardSetpoint(*b);
    CheckBoardSession(b->status);
  } else if (const auto* a = std::get_if<ParamAck>(&m.payload)) {
    if (c_.role == Role::kController) OnParamAck(*a);
  }
}

// A board that reports no session (it was reset) gets a new HELLO.
void BoardSession::CheckBoardSession(std::uint8_t status) {
  if (in_session_ && (status & WMR_STATUS_HANDSHAKEN) == 0) {
    Log(LogLevel::kWarn, "the board lost its session (reset?): handshake again");
    StartHandshake();
    StateChange(Change::kBoardReset, "");
  }
}

// A FAULT from the board (its own watchdog, or a hardware fault): reported on wmr/health and in
// the statistics; the board is in its safe state.
void BoardSession::OnBoardFault(const Fault& f) {
  ++n_.faults;
  std::string text = Fmt("board FAULT reason %u (%s) detail %u at board cycle %u", f.reason,
                         ReasonName(f.reason), f.detail, f.cycle);
  Log(LogLevel::kWarn, text);
  if (board_faults_.size() < 1000) board_faults_.push_back({f, now_, cycle_});
  StateChange(Change::kBoardFault, std::move(text));
}

// ---- robot role ---------------------------------------------------------------------------------

void BoardSession::OnSensorReport(std::uint8_t frame_seq, const SensorReport& r) {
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
  const double t_s = static_cast<double>(board_cycles_) * c_.period_s;

  // Did the controller answer the previous sample?
  if (sample_seq_ > 0) {
    if (answered_[(sample_seq_ - 1) % kRing]) {
      command_miss_run_ = 0;
    } else {
      ++n_.command_misses;
      ++command_miss_run_;
    }
  }
  const std::uint64_t k = sample_seq_++;
  answered_[k % kRing] = false;
  report_seq_[k % kRing] = frame_seq;
  report_rx_ns_[k % kRing] = now_;
  last_report_seq_ = frame_seq;
  if ((r.status & WMR_STATUS_SAFE_STATE) != 0) ++n_.board_safe_reports;

  out_.events.emplace_back(
      SamplePublish{MeasurementFromReport(r, k, t_s, c_.robot), SampleFlags(r)});
  ++n_.cycles;

  if (command_miss_run_ >= c_.command_timeout_cycles) {
    if (!command_safe_) {
      command_safe_ = true;
      ++n_.command_safe_entries;
      AddEvent("enter", "no wmr/command for " + std::to_string(command_miss_run_) + " cycles");
      StateChange(Change::kCommandLost, "no command: SETPOINT zero");
    }
    SendSafeSetpoint();
  }
}

const SessionOutput& BoardSession::OnCommand(const gate::Offered& offered, std::int64_t now_ns) {
  Begin(now_ns);
  if (c_.role != Role::kRobot) return out_;
  const std::uint64_t seq = offered.seq;
  const gate::Verdict verdict = gate_.Offer(offered, sample_seq_ - 1, sample_seq_ > 0);
  if (gate_.followed_first() || gate_.switched()) {
    Log(LogLevel::kInfo, std::string(gate_.switched() ? "switched to" : "following") +
                             " wmr/command writer " + gate::ToString(offered.writer) +
                             " at sample " + std::to_string(seq));
  }
  switch (verdict) {
    case gate::Verdict::kAccepted:
      break;
    case gate::Verdict::kFutureSample:
    case gate::Verdict::kOldSample:
    case gate::Verdict::kDuplicate:
      ++n_.stale_commands;
      return out_;
    case gate::Verdict::kNotFinite:
    case gate::Verdict::kUnknownMode:
    case gate::Verdict::kOutOfRange:
      ++n_.refused_commands;
      if (gate_.wants_safe_state()) {
        // The controller's answer was unusable: the board is told to stop (the answer is
        // SETPOINT zero), as for a value the wire cannot carry.
        answered_[seq % kRing] = true;
        SendSafeSetpoint();
      }
      return out_;
    case gate::Verdict::kWrongRobot:
    case gate::Verdict::kOtherWriter:
      return out_;  // counted by the gate only
  }
  const model::Command& command = offered.command;
  answered_[seq % kRing] = true;
  const std::uint8_t answers = report_seq_[seq % kRing];
  latency_.Add(now_ - report_rx_ns_[seq % kRing]);
  if (command_safe_ && seq + 1 == sample_seq_) {
    command_safe_ = false;
    command_miss_run_ = 0;
    AddEvent("resume", "wmr/command answers again");
    StateChange(Change::kCommandBack, "commands resumed");
  }
  if (safe()) {
    SendSafeSetpoint();
    return out_;
  }
  Setpoint sp;
  if (SetpointFromCommand(command, answers, sp) != SetpointMapping::kOk) {
    ++n_.refused_commands;
    if (!warned_torque_) {
      warned_torque_ = true;
      Log(LogLevel::kError,
          "wmr/command is not in WHEEL_SPEED mode: the boards take wheel speed set-points (run "
          "wmr-controller with --set controller.output=wheel_speed); sending SETPOINT zero");
    }
    SendSafeSetpoint();
    return out_;
  }
  if (!Send(sp)) {
    ++n_.refused_commands;  // NaN or out of the wire range: nothing plausible on the wire
    SendSafeSetpoint();
  } else {
    ++n_.setpoints;
  }
  return out_;
}

// ---- controller role ----------------------------------------------------------------------------

const SessionOutput& BoardSession::OnSample(const model::Measurement& s, std::int64_t now_ns) {
  Begin(now_ns);
  if (c_.role != Role::kController) return out_;
  ++n_.cycles;
  // The previous sample's answer is due by now.
  if (have_sample_ && !last_sample_answered_) {
    ++n_.board_deadline_misses;
    ++board_miss_run_;
  } else {
    board_miss_run_ = 0;
  }
  have_sample_ = true;
  last_sample_rx_ns_ = now_;
  last_sample_answered_ = false;
  last_sample_seq_ = s.seq;
  if (!in_session_ || link_safe_ || link_bad_ || board_miss_run_ >= c_.board_misses_before_safe) {
    // The simulated robot's safe state: wheels stopped, torch held. A board answer to this
    // sample, if it comes, replaces it (not while the link is bad: the board is stopped).
    out_.events.emplace_back(CommandPublish{model::SafeCommand(), s.seq, true});
    ++n_.safe_commands;
    if (!in_session_ || link_bad_) return out_;
  }
  if (s.raw.linear_raw == 0 && s.raw.angle_raw == 0 && !warned_raw_) {
    warned_raw_ = true;
    Log(LogLevel::kWarn,
        "wmr/sensor carries no potentiometer counts: run wmr-plant with a potentiometer "
        "scenario (sensor.errors: potentiometer)");
  }
  SendDueParams(s);
  const std::uint8_t frame_seq = tx_seq_;
  if (Send(SimSensorFromMeasurement(s))) {
    sim_sample_seq_[frame_seq] = s.seq;
    sim_t_s_[frame_seq] = s.t_s;
    sim_sent_ns_[frame_seq] = now_;
    sim_valid_[frame_seq] = true;
  }
  return out_;
}

void BoardSession::OnBoardSetpoint(const BoardSetpoint& b) {
  if (!sim_valid_[b.answers]) {
    ++n_.stale_board_setpoints;
    return;
  }
  sim_valid_[b.answers] = false;
  const std::uint64_t seq = sim_sample_seq_[b.answers];
  latency_.Add(now_ - sim_sent_ns_[b.answers]);
  if (seq == last_sample_seq_) last_sample_answered_ = true;
  if (seq + 1 < last_sample_seq_ || link_bad_) {
    ++n_.stale_board_setpoints;
    return;
  }
  out_.events.emplace_back(CommandPublish{CommandFromBoardSetpoint(b), seq, false});
  out_.events.emplace_back(ControllerStatePublish{seq, sim_t_s_[b.answers], b.s1_m_s, b.s2_rad_s});
  ++n_.setpoints;
}

// ---- live parameters ----------------------------------------------------------------------------

const SessionOutput& BoardSession::OnParamRequest(ParamRequest r, std::int64_t now_ns) {
  Begin(now_ns);
  HeldParams h;
  h.request = std::move(r);
  const ParamRequest& q = h.request;
  if (c_.role != Role::kController) {
    ParamOutcome(q, false, WMR_PARAM_INVALID, 0, 0.0,
                 "the bridge is in the robot role: the board runs no control law");
    return out_;
  }
  if (q.values.empty() || q.values.size() > 16) {
    ParamOutcome(q, false, WMR_PARAM_MALFORMED, 0, 0.0,
                 Fmt("%zu board parameters (1 to 16)", q.values.size()));
    return out_;
  }
  if (in_session_ && (capabilities_ & WMR_CAP_PARAM_SET) == 0) {
    ParamOutcome(q, false, WMR_PARAM_NOT_SUPPORTED, 0, 0.0,
                 Fmt("not supported by this board: its HELLO_ACK does not announce PARAM_SET "
                     "(capabilities 0x%04x, bit 7 clear)",
                     capabilities_));
    return out_;
  }
  if (q.at_seq && have_sample_ && *q.at_seq <= last_sample_seq_) {
    ParamOutcome(q, false, WMR_PARAM_TOO_LATE, 0, 0.0,
                 Fmt("seq %llu has been sent to the board already (the last was %llu)",
                     static_cast<unsigned long long>(*q.at_seq),
                     static_cast<unsigned long long>(last_sample_seq_)));
    return out_;
  }
  params_.push_back(std::move(h));
  return out_;
}

// Before the SIM_SENSOR of `sample`: the front change, if due (or to be sent again), as
// PARAM_SETs with apply next, so the board applies it before this sample's update, and the
// serial link's order makes "this sample" exact. One change on the link at a time.
void BoardSession::SendDueParams(const model::Measurement& sample) {
  if (params_.empty() || !in_session_ || link_bad_) return;
  HeldParams& h = params_.front();
  if (h.sent && !h.resend) return;
  if (!h.sent && h.request.at_seq && *h.request.at_seq > sample.seq) return;
  if ((capabilities_ & WMR_CAP_PARAM_SET) == 0) {
    const ParamRequest r = std::move(h.request);
    params_.pop_front();
    ParamOutcome(r, false, WMR_PARAM_NOT_SUPPORTED, 0, 0.0,
                 Fmt("not supported by this board: its HELLO_ACK does not announce PARAM_SET "
                     "(capabilities 0x%04x, bit 7 clear)",
                     capabilities_));
    return;
  }
  if (!h.sent) {
    h.wire_id = next_param_wire_id_;
    next_param_wire_id_ = static_cast<std::uint16_t>(next_param_wire_id_ + 1);
    if (next_param_wire_id_ == 0) next_param_wire_id_ = 1;
    h.first_seq = sample.seq;
    h.first_t_s = sample.t_s;
    h.handshake = n_.handshakes;
  }
  const std::size_t n = h.request.values.size();
  for (std::size_t i = 0; i < n; ++i) {
    ParamSet ps = h.request.values[i];
    ps.request_id = h.wire_id;
    ps.apply_seq = WMR_PARAM_APPLY_NEXT;
    ps.more = i + 1 < n;
    if (Send(ps)) ++n_.param_sets_sent;
  }
  if (h.attempts > 0) ++n_.param_resends;
  ++h.attempts;
  h.sent = true;
  h.resend = false;
  h.sent_ns = now_;
}

void BoardSession::OnParamAck(const ParamAck& a) {
  if (params_.empty() || !params_.front().sent || a.request_id != params_.front().wire_id) {
    Log(LogLevel::kWarn,
        Fmt("PARAM_ACK for request %u, which is not on the link: ignored", a.request_id));
    return;
  }
  const HeldParams h = std::move(params_.front());
  params_.pop_front();
  if (a.status != WMR_PARAM_OK) {
    ParamOutcome(h.request, false, a.status, 0, 0.0,
                 Fmt("the board refused %s: %s (PARAM_ACK status %u); nothing changed",
                     h.request.text.c_str(), ParamStatusName(a.status), a.status));
    return;
  }
  if (!a.duplicate || n_.handshakes == h.handshake) {
    // The ACK names the SIM_SENSOR frame of this session first computed with the change.
    ParamOutcome(h.request, true, WMR_PARAM_OK, sim_sample_seq_[a.answers], sim_t_s_[a.answers],
                 h.request.text);
    return;
  }
  // Applied in an earlier session (its ACK was lost with the link): the board applies a change
  // at the first SIM_SENSOR after its PARAM_SETs, which was the first write's sample unless that
  // very frame was lost too.
  ParamOutcome(h.request, true, WMR_PARAM_OK, h.first_seq, h.first_t_s,
               h.request.text + " (applied before the link was lost, whose ACK was lost with it)");
}

void BoardSession::ParamOutcome(const ParamRequest& r, bool applied, std::uint8_t reason,
                                std::uint64_t seq, double t_s, std::string message) {
  ++(applied ? n_.params_applied : n_.params_rejected);
  Log(applied ? LogLevel::kInfo : LogLevel::kWarn,
      applied ? Fmt("parameter request %llu applied by the board at seq %llu: %s",
                    static_cast<unsigned long long>(r.request_id),
                    static_cast<unsigned long long>(seq), message.c_str())
              : Fmt("parameter request %llu rejected (%s): %s",
                    static_cast<unsigned long long>(r.request_id), ParamStatusName(reason),
                    message.c_str()));
  out_.events.emplace_back(
      ParamOutcomePublish{r.request_id, applied, reason, seq, t_s, std::move(message)});
}

// Periodic: a change on the link whose ACK is overdue is sent again before the next sample, at
// most param_attempts times in all (the clock runs only while the link is up and in session).
void BoardSession::CheckParamTimeout() {
  if (params_.empty() || !in_session_ || !link_open_) return;
  HeldParams& h = params_.front();
  if (!h.sent || h.resend || now_ - h.sent_ns <= c_.param_ack_timeout_ns) return;
  if (h.attempts < c_.param_attempts) {
    h.resend = true;
    return;
  }
  const ParamRequest r = std::move(h.request);
  const int attempts = h.attempts;
  params_.pop_front();
  ParamOutcome(r, false, WMR_PARAM_NO_ANSWER, 0, 0.0,
               Fmt("the board did not answer %d PARAM_SETs of %s within %.0f ms each; it may "
                   "or may not have applied it",
                   attempts, r.text.c_str(), static_cast<double>(c_.param_ack_timeout_ns) / 1e6));
}

// ---- time ---------------------------------------------------------------------------------------

void BoardSession::Periodic() {
  const std::int64_t now = now_;
  if (link_open_) {
    if (!in_session_ && now >= next_hello_ns_) SendHello();
    if (in_session_) {
      if (rtt_probe_ns_ != 0 && now - rtt_probe_ns_ > c_.rtt_probe_interval_ns) rtt_probe_ns_ = 0;
      if (rtt_probe_ns_ == 0 && now - last_probe_ns_ >= c_.rtt_probe_interval_ns) {
        Heartbeat hb;
        hb.cycle = static_cast<std::uint16_t>(n_.frames_out);
        if (Send(hb)) rtt_probe_ns_ = last_probe_ns_ = now;
      } else if (now - last_tx_ns_ >= c_.idle_heartbeat_ns) {
        Send(Heartbeat{});
      }
    }
  }
  // Watchdog: the board has gone quiet. Cyclic traffic (robot role; controller role while
  // samples flow) is held to the link timeout; an idle board sends only a HEARTBEAT every
  // 100 ms, held to the idle timeout (PROTOCOL.md 3).
  const bool cyclic = c_.role == Role::kRobot || now - last_sample_rx_ns_ < c_.link_timeout_ns;
  if (session_start_ns_ != 0 && !link_safe_ &&
      now - last_valid_ns_ > (cyclic ? c_.link_timeout_ns : c_.idle_link_timeout_ns)) {
    EnterLinkSafe();
  }
  CheckQuality();
  CheckParamTimeout();
  if ((link_safe_ || link_bad_) && c_.role == Role::kRobot && link_open_ &&
      now - last_safe_tx_ns_ >= period_ns_) {
    SendSafeSetpoint();
  }
}

// ---- link quality (PROTOCOL.md 3) ---------------------------------------------------------------

// The decoder's accepted and rejected frames since the last call into the window.
void BoardSession::CountQuality() {
  const DecoderCounters& d = decoder_.counters();
  quality_.Add(now_, d.frames_ok - seen_ok_, d.rejected_frames() - seen_rejected_);
  seen_ok_ = d.frames_ok;
  seen_rejected_ = d.rejected_frames();
}

// Link bad: ESTOP reason 10 (repeated, frames get lost on a bad link) and the safe state. Left
// once a whole window since has not been bad: a new HELLO clears the board's latched ESTOP, and
// the board drives again on the next enabled set-point.
void BoardSession::CheckQuality() {
  const LinkQuality q = quality_.Evaluate(now_);
  if (q.frames >= c_.link_quality.min_frames) max_ratio_seen_ = std::max(max_ratio_seen_, q.ratio);
  if (!link_bad_) {
    if (in_session_ && q.bad) EnterLinkBad(q);
    return;
  }
  if (link_open_ && now_ - last_estop_tx_ns_ >= c_.estop_repeat_ns) SendEstop();
  if (now_ - link_bad_since_ >= c_.link_quality.window_ns && !q.bad) {
    link_bad_ = false;
    AddEvent("resume", "link quality back: " + QualityText(q) + "; new handshake");
    Log(LogLevel::kInfo,
        Fmt("link quality back after %.0f ms (%s): handshake again",
            static_cast<double>(now_ - link_bad_since_) / 1e6, QualityText(q).c_str()));
    StartHandshake();
    StateChange(Change::kLinkGood, "link quality back");
  }
}

void BoardSession::EnterLinkBad(const LinkQuality& q) {
  link_bad_ = true;
  link_bad_since_ = now_;
  ++n_.link_bad_entries;
  const std::string why = "link bad: " + QualityText(q) + ": ESTOP";
  AddEvent("enter", why);
  Log(LogLevel::kWarn, why + " (reason 10), safe state");
  SendEstop();
  if (c_.role == Role::kRobot) SendSafeSetpoint();
  StateChange(Change::kLinkBad, why);
}

std::string BoardSession::QualityText(const LinkQuality& q) const {
  return Fmt("%.1f %% of %llu frames rejected over %.0f ms", q.ratio * 100,
             static_cast<unsigned long long>(q.frames),
             static_cast<double>(c_.link_quality.window_ns) / 1e6);
}

// ---- the watchdog's safe state ------------------------------------------------------------------

void BoardSession::EnterLinkSafe() {
  link_safe_ = true;
  ++n_.link_safe_entries;
  AddEvent("enter",
           "no valid frame from the board for " +
               std::to_string(static_cast<int>(static_cast<double>(c_.link_timeout_ns) / 1e6)) +
               " ms");
  Log(LogLevel::kWarn,
      Fmt("board link silent for %.0f ms: safe state (%s)",
          static_cast<double>(now_ - last_valid_ns_) / 1e6,
          c_.role == Role::kRobot ? "SETPOINT zero, torch held" : "safe commands"));
  if (c_.role == Role::kRobot) SendSafeSetpoint();
  StateChange(Change::kLinkLost, "board link lost");
}

void BoardSession::LeaveLinkSafe() {
  link_safe_ = false;
  AddEvent("resume", "valid frames from the board again");
  Log(LogLevel::kInfo,
      Fmt("board link back after %.0f ms", static_cast<double>(now_ - link_safe_since_) / 1e6));
  StateChange(Change::kLinkBack, "board link back");
}

void BoardSession::AddEvent(const char* event, const std::string& why) {
  if (std::string_view(event) == "enter") link_safe_since_ = now_;
  events_.push_back({event, now_, last_valid_ns_, cycle_, last_valid_cycle_,
                     c_.role == Role::kRobot ? sample_seq_ : last_sample_seq_, why});
}

// Opens, disconnects and handshakes, for the statistics; bounded.
void BoardSession::AddLinkEvent(const char* event) {
  if (link_events_.size() < 1000) link_events_.push_back({event, now_});
}

}  // namespace wmr::serial
