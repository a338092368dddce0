// BoardSession: the host side of the board link (PROTOCOL.md 3) as a pure state machine.
//
// It takes what happened (bytes received, the link opened or lost, a command or a sample from the
// other side, the passage of time) with the monotonic time in ns, and returns what to do: the
// bytes to write and events (log lines, state changes for wmr/health, samples, commands and
// controller states to publish). No clock reads, no DDS, no Asio, no threads: the caller owns the
// link and the transport (bridge/bridge_node.cpp) or a test steps it (session/test/).
//
// Owned here: the handshake (HELLO until the HELLO_ACK with its nonce), the HEARTBEAT round-trip
// probe, the idle HEARTBEAT, the cycle clock, the link watchdog, the link-quality rule (ESTOP
// reason 10), board FAULTs and resets, both role mappings (board_codec.hpp) and the statistics.
// Not real-time safe in the strict sense (events carry std::string, statistics grow up to their
// reserved capacity), and never throws after construction.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "wmr/gate/command_gate.hpp"
#include "wmr/metrics/latency_histogram.hpp"
#include "wmr/model/command.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/serial/board_codec.hpp"
#include "wmr/serial/link_quality.h"
#include "wmr/serial/messages.h"
#include "wmr/serial/stream_decoder.h"

namespace wmr::serial {

// The cycle the board link protocol v1 is built on (PROTOCOL.md: HELLO period_ms, the board's
// cycle counter, every timeout in cycles of T = 10 ms).
inline constexpr std::int64_t kProtocolPeriodNs = 10'000'000;

// The control period `period_s` [s] in ns if the board link can run at it; else throws
// std::invalid_argument naming the value and why. Version 1 of the protocol runs at 10 ms only
// (the board refuses any other HELLO period_ms, and its cycle counter is 10 ms per count), so a
// scenario with another control_period_s is rejected at start-up instead of silently running
// the board's clock against another plant or controller period.
std::int64_t CheckLinkPeriod(double period_s);

// The bridge's gate: the gate's defaults, but an invalid command is answered with SETPOINT zero.
inline gate::GateConfig DefaultBridgeGate() {
  gate::GateConfig g;
  g.on_invalid = gate::OnInvalid::kSafe;
  return g;
}

struct BoardSessionConfig {
  Role role = Role::kRobot;
  std::string link_name = "link";  // for messages: the port
  // The control period [s] (the scenario's control_period_s): the cycle clock, the safe
  // set-point repeat, t_s = unwrapped board cycle x period. CheckLinkPeriod() must accept it.
  double period_s = 0.01;
  // No valid frame from the board for this long: safe state (cyclic traffic: the robot role
  // always, the controller role while samples flow) ...
  std::int64_t link_timeout_ns = 50'000'000;
  // ... and when only HEARTBEATs are expected (every 100 ms), PROTOCOL.md 3.
  std::int64_t idle_link_timeout_ns = 300'000'000;
  int command_timeout_cycles = 5;    // robot role: reports without an answering command
  int board_misses_before_safe = 2;  // controller role: consecutive unanswered samples
  // Robot role: which wmr/command samples reach the board (services/gate): its window_samples
  // (a command must answer one of the last N reports; at most 255) and on_invalid (the bridge's
  // default is safe: SETPOINT zero for an invalid command of the followed controller).
  gate::GateConfig gate = DefaultBridgeGate();
  LinkQualityParams link_quality;
  std::int64_t hello_interval_ns = 100'000'000;
  int hello_attempts_before_report = 20;  // then "no board" (and still trying)
  std::int64_t idle_heartbeat_ns = 100'000'000;
  std::int64_t rtt_probe_interval_ns = 1'000'000'000;
  std::int64_t estop_repeat_ns = 100'000'000;  // link bad: ESTOP again (it may be lost)
  RobotSensorParams robot;                     // robot role: Eq. (40) and the seam
  // Controller role, live parameters: a PARAM_SET unanswered for this long is sent again (the
  // board acknowledges a request id it applied already without applying it twice), at most
  // param_attempts times in all; then the request is answered "no answer".
  std::int64_t param_ack_timeout_ns = 100'000'000;
  int param_attempts = 3;
};

// Throws std::invalid_argument with the field's name and value.
void Validate(const BoardSessionConfig& config);

// ---- outputs ------------------------------------------------------------------------------------

enum class LogLevel : std::uint8_t { kInfo, kWarn, kError };
struct SessionLog {
  LogLevel level = LogLevel::kInfo;
  std::string text;
};

// The session's state changed; `safe`: the change enters a safe state (wmr/health SAFE_STATE)
// rather than leaving one (RUNNING); `message`: the wmr/health message. kHandshake and
// kBoardReset change no health.
enum class Change : std::uint8_t {
  kHandshake,    // HELLO_ACK with our nonce: in session
  kBoardReset,   // a board frame without HANDSHAKEN: new handshake
  kLinkLost,     // watchdog: no valid frame for the timeout -> safe state
  kLinkBack,     // a valid frame after kLinkLost
  kLinkBad,      // link quality: ESTOP reason 10 sent -> safe state
  kLinkGood,     // a clean window after kLinkBad: new handshake
  kCommandLost,  // robot role: command_timeout_cycles reports unanswered -> SETPOINT zero
  kCommandBack,  // robot role: commands answer again
  kBoardFault,   // FAULT from the board (it is in its safe state)
};
struct SessionStateChange {
  Change what = Change::kHandshake;
  bool safe = false;
  std::string message;
};

// Robot role: a SENSOR_REPORT to publish on wmr/sensor.
struct SamplePublish {
  model::Measurement measurement;
  std::uint32_t flags = 0;  // status | faults << 8
};
// Controller role: a command to publish on wmr/command, answering sample `seq`.
struct CommandPublish {
  model::Command command;
  std::uint64_t seq = 0;
  bool safe = false;  // the safe command (not the board's answer)
};
// Controller role: the board's s1, s2 for wmr/controller_state.
using ControllerStatePublish = BoardControllerState;

// Controller role: a live parameter change for the board (PROTOCOL.md 2, "Live parameters"),
// already validated and converted by the caller (ApplyAssignments, ToBoardParams).
struct ParamRequest {
  std::uint64_t request_id = 0;         // the wmr/parameter_request's; its answers carry it
  std::optional<std::uint64_t> at_seq;  // apply before the update of this sample; none: next
  std::vector<ParamSet> values;         // param_id and value (at least one, at most 16)
  std::string text;                     // "controller.gains.k1=2": for messages
};
// Controller role: what became of a ParamRequest. `reason` is WMR_PARAM_OK when applied, else a
// WMR_PARAM_* reason (the wire's ParameterReason numbering). Applied: `seq` is the first sample
// whose command the board computed with it, `t_s` that sample's time.
struct ParamOutcomePublish {
  std::uint64_t request_id = 0;
  bool applied = false;
  std::uint8_t reason = WMR_PARAM_OK;
  std::uint64_t seq = 0;
  double t_s = 0.0;
  std::string message;
};

using SessionEvent = std::variant<SessionLog, SessionStateChange, SamplePublish, CommandPublish,
                                  ControllerStatePublish, ParamOutcomePublish>;

// What one call produced. The caller writes `tx` to the link (in one write) and executes
// `events` in order. Cleared at the start of every call that takes input.
struct SessionOutput {
  std::vector<std::uint8_t> tx;
  std::vector<SessionEvent> events;
};

// ---- statistics ---------------------------------------------------------------------------------

struct SessionCounters {
  std::uint64_t cycles = 0, frames_in = 0, frames_out = 0, opens = 0, reconnects = 0;
  std::uint64_t disconnects = 0, hellos = 0, handshakes = 0, setpoints = 0;
  std::uint64_t safe_setpoints = 0, safe_commands = 0, command_misses = 0;
  std::uint64_t board_deadline_misses = 0, stale_commands = 0, refused_commands = 0;
  std::uint64_t stale_board_setpoints = 0, board_safe_reports = 0, link_safe_entries = 0;
  std::uint64_t command_safe_entries = 0, faults = 0, estops = 0;
  std::uint64_t link_bad_entries = 0, estops_sent = 0;
  std::uint64_t param_sets_sent = 0, param_resends = 0, params_applied = 0, params_rejected = 0;
};

// A safe-state entry or exit, stamped on the monotonic clock and on the session's cycle clock.
struct SafeStateEvent {
  std::string event;  // "enter" or "resume"
  std::int64_t stamp_ns = 0;
  std::int64_t last_valid_frame_ns = 0;
  std::uint64_t cycle = 0;
  std::uint64_t last_valid_frame_cycle = 0;
  std::uint64_t sample = 0;  // robot: samples published; controller: the last sample's seq
  std::string reason;
};

struct LinkEvent {
  std::string event;  // "open", "disconnect", "handshake"
  std::int64_t stamp_ns = 0;
};

struct BoardFaultRecord {
  Fault fault;
  std::int64_t stamp_ns = 0;
  std::uint64_t cycle = 0;
};

const char* ReasonName(std::uint8_t reason);
// A PARAM_ACK status / ParamOutcomePublish reason: "out of range", "not supported", ...
const char* ParamStatusName(std::uint8_t status);

// ---- the session --------------------------------------------------------------------------------

class BoardSession {
 public:
  // Throws std::invalid_argument for a bad configuration (Validate).
  explicit BoardSession(const BoardSessionConfig& config);
  BoardSession(const BoardSession&) = delete;
  BoardSession& operator=(const BoardSession&) = delete;

  // Starts the cycle clock at `now_ns` (its first cycle ends one period later).
  void Start(std::int64_t now_ns);

  // The link was opened (again): handshake.
  const SessionOutput& OnLinkOpened(std::int64_t now_ns);
  // The link failed (read/write error, EOF): out of session until it is opened again.
  const SessionOutput& OnLinkLost(std::int64_t now_ns, const std::string& why);
  // Bytes received from the board.
  const SessionOutput& OnBytes(std::span<const std::uint8_t> bytes, std::int64_t now_ns);
  // Robot role: a command from a DDS writer, answering sample `command.seq` (the seq of a
  // SamplePublish). The gate (config().gate) decides whether it reaches the board: refused ones
  // are counted by reason (gate().counters()); the followed controller's invalid one is answered
  // with SETPOINT zero when on_invalid is safe.
  const SessionOutput& OnCommand(const gate::Offered& command, std::int64_t now_ns);
  // Robot role: DDS says this wmr/command writer went away (liveliness lost, unmatched).
  void OnCommandWriterGone(const gate::WriterId& writer) { gate_.OnWriterGone(writer); }
  // Controller role: a sample from the simulated plant. A live parameter change due at this
  // sample goes out first, as PARAM_SETs right before its SIM_SENSOR (apply next).
  const SessionOutput& OnSample(const model::Measurement& sample, std::int64_t now_ns);
  // Controller role: a live parameter change. Held until its sample (one change on the link at
  // a time, in the order received); answered by a ParamOutcomePublish (applied when the board's
  // PARAM_ACK says so, rejected at once for a sample already sent, the robot role, a board that
  // does not announce WMR_CAP_PARAM_SET, or when the board refuses or does not answer).
  const SessionOutput& OnParamRequest(ParamRequest request, std::int64_t now_ns);
  // Changes held or on the link.
  std::size_t params_waiting() const { return params_.size(); }
  // Time passes: the handshake, heartbeats and probes, the watchdog, the link quality, the safe
  // set-points. Call it at least every few ms (the bridge: every loop pass, <= 5 ms apart).
  const SessionOutput& Tick(std::int64_t now_ns);
  // Stopping: the robot role leaves the robot stopped (one SETPOINT ENABLE = 0).
  const SessionOutput& Stop(std::int64_t now_ns);

  // ---- state ----
  bool link_open() const { return link_open_; }
  bool in_session() const { return in_session_; }
  bool safe() const { return link_safe_ || command_safe_ || link_bad_; }
  bool link_safe() const { return link_safe_; }
  bool link_bad() const { return link_bad_; }
  bool command_safe() const { return command_safe_; }
  // The first handshake's stamp, 0 before it.
  std::int64_t session_start_ns() const { return session_start_ns_; }

  // ---- statistics ----
  const BoardSessionConfig& config() const { return c_; }
  const SessionCounters& counters() const { return n_; }
  const gate::CommandGate& gate() const { return gate_; }
  const DecoderCounters& decoder_counters() const { return decoder_.counters(); }
  std::uint64_t clock_cycles() const { return cycle_; }
  std::uint64_t skipped_clock_cycles() const { return skipped_cycles_; }
  int link_timeout_cycles() const;  // ceil(link timeout / period)
  double max_ratio_seen() const { return max_ratio_seen_; }
  std::int64_t last_rtt_ns() const { return last_rtt_ns_; }
  const metrics::LatencyHistogram& rtt() const { return rtt_; }
  // Report received -> SETPOINT (robot), SIM_SENSOR sent -> BOARD_SETPOINT received (controller).
  const metrics::LatencyHistogram& latency() const { return latency_; }
  const std::vector<SafeStateEvent>& safe_state_events() const { return events_; }
  const std::vector<LinkEvent>& link_events() const { return link_events_; }
  const std::vector<BoardFaultRecord>& board_faults() const { return board_faults_; }

 private:
  static constexpr std::size_t kRing = 256;

  void Begin(std::int64_t now);
  void AdvanceCycleClock(std::int64_t now);
  void Log(LogLevel level, std::string text);
  void StateChange(Change what, std::string message);
  template <class P>
  bool Send(const P& payload);
  void StartHandshake();
  void SendHello();
  void SendSafeSetpoint();
  void SendEstop();
  void OnFrame(const Message& m);
  void CheckBoardSession(std::uint8_t status);
  void OnSensorReport(std::uint8_t frame_seq, const SensorReport& r);
  void OnBoardSetpoint(const BoardSetpoint& b);
  void OnBoardFault(const Fault& f);
  void SendDueParams(const model::Measurement& sample);
  void OnParamAck(const ParamAck& a);
  void CheckParamTimeout();
  void ParamOutcome(const ParamRequest& r, bool applied, std::uint8_t reason, std::uint64_t seq,
                    double t_s, std::string message);
  void Periodic();
  void CountQuality();
  void CheckQuality();
  void EnterLinkBad(const LinkQuality& q);
  void EnterLinkSafe();
  void LeaveLinkSafe();
  void AddEvent(const char* event, const std::string& why);
  void AddLinkEvent(const char* event);
  std::string QualityText(const LinkQuality& q) const;

  const BoardSessionConfig c_;
  const std::int64_t period_ns_;
  gate::CommandGate gate_;
  SessionOutput out_;
  std::int64_t now_ = 0;  // the time of the call being served

  StreamDecoder decoder_;
  std::vector<Message> frames_;
  LinkQualityWindow quality_;
  std::uint64_t seen_ok_ = 0, seen_rejected_ = 0;  // decoder counters already in quality_
  bool link_bad_ = false;
  std::int64_t link_bad_since_ = 0;
  std::int64_t last_estop_tx_ns_ = 0;
  double max_ratio_seen_ = 0.0;  // over windows with at least min_frames

  bool link_open_ = false;
  std::uint8_t tx_seq_ = 0;
  std::uint16_t nonce_ = 0;
  bool in_session_ = false;
  int hello_attempts_ = 0;
  std::int64_t next_hello_ns_ = 0;
  std::int64_t session_start_ns_ = 0;
  std::int64_t last_valid_ns_ = 0;
  std::int64_t last_tx_ns_ = 0;
  std::int64_t last_safe_tx_ns_ = 0;
  std::int64_t rtt_probe_ns_ = 0;
  std::int64_t last_probe_ns_ = 0;
  std::int64_t last_rtt_ns_ = 0;
  std::int64_t link_safe_since_ = 0;
  bool clock_started_ = false;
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
  std::array<std::uint64_t, kRing> sim_sample_seq_{};
  std::array<double, kRing> sim_t_s_{};
  std::array<std::int64_t, kRing> sim_sent_ns_{};
  std::array<bool, kRing> sim_valid_{};
  std::uint16_t capabilities_ = 0;  // the board's HELLO_ACK

  // Live parameters: the changes in the order received; the front one may be on the link.
  struct HeldParams {
    ParamRequest request;
    bool sent = false;            // PARAM_SETs written, PARAM_ACK awaited
    bool resend = false;          // write them again before the next sample
    std::uint16_t wire_id = 0;    // the PARAM_SETs' request_id (never 0)
    int attempts = 0;             // PARAM_SET writes
    std::int64_t sent_ns = 0;     // the last write
    std::uint64_t first_seq = 0;  // the sample whose SIM_SENSOR followed the first write
    double first_t_s = 0.0;       // its time
    std::uint64_t handshake = 0;  // n_.handshakes at the first write
  };
  std::deque<HeldParams> params_;
  std::uint16_t next_param_wire_id_ = 1;
  bool param_ids_seeded_ = false;

  metrics::LatencyHistogram rtt_;  // fixed memory, whatever the run's length
  metrics::LatencyHistogram latency_;
  SessionCounters n_;
  std::vector<SafeStateEvent> events_;
  std::vector<LinkEvent> link_events_;
  std::vector<BoardFaultRecord> board_faults_;
};

}  // namespace wmr::serial
