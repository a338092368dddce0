// The bridge process as a thin shell around BoardSession (session/): the DDS readers and
// writers, the serial link, and one loop that feeds bytes, samples, commands and time into the
// session and executes what it returns (bytes to write, samples and commands to publish, log
// lines, health). Every protocol decision is the session's.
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

#include "board_constants.hpp"
#include "wmr/app/child_process.hpp"
#include "wmr/app/log.hpp"
#include "wmr/codec/codec.hpp"
#include "wmr/codec/parameter.hpp"
#include "wmr/control/parameter_change.hpp"
#include "wmr/dds/health_reporter.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/dds/writer_id.hpp"
#include "wmr/gate/gate_json.hpp"
#include "wmr/loop/cycle.hpp"
#include "wmr/loop/pacer.hpp"
#include "wmr/metrics/latency_histogram.hpp"
#include "wmr/serial/asio_serial_link.hpp"
#include "wmr/serial/baud_rate.hpp"
#include "wmr/serial/board_session.hpp"
#include "wmr/serial/counters_json.hpp"

namespace wmr::serial {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr long kReadTimeoutMs = 5;  // the loop's pass: at most this long between session ticks

// The process name parameter requests are addressed to (and answers come from).
constexpr std::string_view kProcessName = "wmr-serial-bridge";

// PARAM_ACK statuses are the wire's ParameterReason numbering (PROTOCOL.md 2).
static_assert(WMR_PARAM_UNKNOWN == static_cast<int>(control::ParameterProblem::kUnknownName));
static_assert(WMR_PARAM_OUT_OF_RANGE == static_cast<int>(control::ParameterProblem::kOutOfRange));
static_assert(WMR_PARAM_MALFORMED == static_cast<int>(control::ParameterProblem::kMalformed));
static_assert(WMR_PARAM_TOO_LATE == static_cast<int>(control::ParameterProblem::kTooLate));
static_assert(WMR_PARAM_INVALID == static_cast<int>(control::ParameterProblem::kInvalid));
static_assert(WMR_PARAM_NOT_SUPPORTED ==
              static_cast<int>(control::ParameterProblem::kNotSupported));
static_assert(WMR_PARAM_NO_ANSWER == static_cast<int>(control::ParameterProblem::kNoAnswer));

// The parameters the board starts with: the scenario's controller as the board computes it (the
// controllable-torch law, whatever the scenario's law; wmr-board-sim does the same).
control::ControllerParams BoardStartParams(const scenario::Scenario& s) {
  control::ControllerParams p = s.controller;
  p.law = control::Law::kControllableTorch;
  p.printed_variant = false;
  p.control_period_s = s.control_period_s;
  return p;
}

std::int64_t NowNs() { return dds::MonotonicNowNs(); }

// Why `port` cannot be opened now, or "" if it can (as far as existence and permissions go).
std::string PortProblem(const std::string& port) {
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

BoardSessionConfig SessionConfig(const BridgeOptions& o) {
  BoardSessionConfig c;
  c.role = o.role;
  c.link_name = o.port;
  c.period_s = o.scenario.control_period_s;
  c.link_timeout_ns = static_cast<std::int64_t>(o.link_timeout_s * 1e9);
  c.command_timeout_cycles = o.command_timeout_cycles;
  c.link_quality = o.link_quality;
  c.gate = o.gate;
  c.gate.robot_id = o.robot_id;
  c.robot.potentiometer = o.scenario.plant.sensor.potentiometer;
  c.robot.path = o.scenario.plant.path;
  c.robot.nu_r_m_s = o.scenario.plant.nu_r_m_s;
  return c;
}

class BridgeNode {
 public:
  BridgeNode(const BridgeOptions& o, SerialLink& link, app::StopSignal& stop)
      : o_(o),
        stop_(stop),
        link_(link),
        backoff_(milliseconds(100), milliseconds(1000)),
        session_(SessionConfig(o)),
        board_params_(BoardStartParams(o.scenario)),
        factory_(o.dds,
                 [](std::string_view line) {
                   WMR_LOG_INFO("%.*s", static_cast<int>(line.size()), line.data());
                 }),
        node_(factory_) {
    auto wake = [this] { link_.Wake(); };
    if (o.role == Role::kRobot) {
      sensor_writer_ = node_.CreateWriter<msg::SensorSample>(o.qos);
      command_reader_ = node_.CreateReader<msg::Command>(
          o.qos, [this](const dds::EndpointEvent& e) { gone_writers_.Watch(e); }, wake);
      gone_buffer_.reserve(dds::GoneWriters::kMax);
    } else {
      command_writer_ = node_.CreateWriter<msg::Command>(o.qos);
      state_writer_ = node_.CreateWriter<msg::ControllerState>(o.qos);
      sensor_reader_ = node_.CreateReader<msg::SensorSample>(o.qos, {}, wake);
      // Live parameters (issue 15) for the board, addressed to this process; the same QoS as
      // wmr-controller's (idl/README.md). The listener only wakes the serial thread.
      param_answers_ = node_.CreateWriter<msg::ParameterAnswer>();
      param_requests_ =
          node_.CreateReader<msg::ParameterRequest>(dds::QosVariant::kDefault, {}, wake);
    }
    health_ = dds::HealthReporter(node_, "wmr-serial-bridge", o.robot_id);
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
    session_.Start(NowNs());
    // services/loop's cycle skeleton at the scenario's control period (CheckLinkPeriod accepted
    // it), on the link's clock (ServingPacer): between two deadlines the port is served as
    // bytes and DDS samples arrive (a frame is answered when it is whole, not at the next
    // cycle), in passes at most kReadTimeoutMs apart; each cycle is Read (the DDS samples
    // waiting), Update (the session's periodic work: watchdog, heartbeats, safe set-points)
    // and Write (health, the duration). The session counts the cycles a host stall skipped on
    // its own cycle clock (skipped_clock_cycles), so a skipped slot is not run again here.
    ServingPacer pacer(*this);
    loop::ExecutorOptions eo;
    eo.period = nanoseconds(CheckLinkPeriod(o_.scenario.control_period_s));
    loop::PeriodicExecutor executor(pacer, eo);
    stop_.OnStop([&executor] { executor.RequestStop(); });
    BridgeCycle cycle(*this);
    loop::RunCycles(executor, cycle);
    stop_.OnStop({});
    if (exit_reason_.empty()) exit_reason_ = "stopped by signal";
    Execute(session_.Stop(NowNs()));  // robot role: leave the robot stopped
    return Finish(bad_rate_ ? kBridgeExitBadConfig : kBridgeExitOk);
  }

 private:
  // The link's clock: waits for each deadline by serving the port, DDS and the session.
  class ServingPacer final : public loop::Pacer {
   public:
    explicit ServingPacer(BridgeNode& n) : n_(n) {}
    loop::Nanoseconds Now() override { return loop::Nanoseconds{NowNs()}; }
    void SleepUntil(loop::Nanoseconds deadline) override { n_.ServeUntil(deadline.count()); }

   private:
    BridgeNode& n_;
  };

  class BridgeCycle final : public loop::CycleComponent {
   public:
    explicit BridgeCycle(BridgeNode& n) : n_(n) {}
    loop::CycleResult Read(const loop::CycleInfo&) override {
      if (n_.stop_.requested()) return loop::CycleResult::kStop;
      n_.ServeDds();
      return loop::CycleResult::kContinue;
    }
    loop::CycleResult Update(const loop::CycleInfo&) override {
      n_.Execute(n_.session_.Tick(NowNs()));
      return loop::CycleResult::kContinue;
    }
    loop::CycleResult Write(const loop::CycleInfo&) override {
      return n_.WriteCycle() ? loop::CycleResult::kContinue : loop::CycleResult::kStop;
    }

   private:
    BridgeNode& n_;
  };

  // Passes of port, DDS and session until `deadline` (or a stop request).
  void ServeUntil(std::int64_t deadline) {
    while (!stop_.requested()) {
      ServicePort();
      ReadLink(deadline);
      ServeDds();
      Execute(session_.Tick(NowNs()));
      if (NowNs() >= deadline) return;
    }
  }

  // Health when due; false once the duration is reached.
  bool WriteCycle() {
    if (health_.Due()) {
      PublishHealth(session_.safe() ? msg::SAFE_STATE : msg::RUNNING, LinkSummary());
    }
    if (o_.duration_s > 0.0 && session_.session_start_ns() > 0 &&
        static_cast<double>(NowNs() - session_.session_start_ns()) * 1e-9 > o_.duration_s) {
      exit_reason_ = "duration reached";
      return false;
    }
    return true;
  }

  // A closed or lost link is reopened when the backoff allows; a new open starts a handshake.
  void ServicePort() {
    if (link_.state() == LinkState::kOpen) return;
    bool reopened = false;
    std::error_code ec;
    if (ServiceLink(link_, backoff_, nanoseconds(NowNs()), reopened, ec)) {
      if (reopened) {
        last_open_error_ = {};
        if (const std::string d = link_.detail(); !d.empty() && d != last_open_detail_) {
          WMR_LOG_INFO("%s open at %s", o_.port.c_str(), d.c_str());
          last_open_detail_ = d;
        }
        Execute(session_.OnLinkOpened(NowNs()));
      }
    } else if (ec && ec.category() == BaudRateCategory()) {
      // The device will refuse the rate again on every retry: a configuration error.
      const std::string d = link_.detail();
      WMR_LOG_ERROR("serial port %s: %s%s%s", o_.port.c_str(), ec.message().c_str(),
                    d.empty() ? "" : " [", d.empty() ? "" : (d + "]").c_str());
      exit_reason_ = "serial port " + o_.port + ": " + ec.message();
      bad_rate_ = true;
      stop_.Request();
    } else if (ec && ec != last_open_error_) {
      last_open_error_ = ec;
      WMR_LOG_WARN("cannot open %s: %s (retrying with backoff)", o_.port.c_str(),
                   ec.message().c_str());
    }
  }

  // Waits up to kReadTimeoutMs, and not past `deadline`, for bytes (a DDS sample wakes it) and
  // hands them to the session.
  void ReadLink(std::int64_t deadline) {
    const auto timeout = std::clamp(nanoseconds(deadline - NowNs()), nanoseconds(0),
                                    nanoseconds(milliseconds(kReadTimeoutMs)));
    if (link_.state() != LinkState::kOpen) {
      stop_.WaitFor(timeout);
      return;
    }
    std::error_code ec;
    const std::size_t n = link_.Read(rx_buf_, timeout, ec);
    if (ec) {
      OnLinkError(ec);
    } else if (n > 0) {
      Execute(session_.OnBytes(std::span<const std::uint8_t>(rx_buf_.data(), n), NowNs()));
    }
  }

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

  void ServeDds() {
    if (o_.role == Role::kRobot) {
      gone_writers_.Take(gone_buffer_);
      for (const gate::WriterId& id : gone_buffer_) session_.OnCommandWriterGone(id);
      msg::Command c;
      eprosima::fastdds::dds::SampleInfo info;
      while (command_reader_.Take(c, &info)) {
        Execute(session_.OnCommand(dds::OfferedOf(c, info), NowNs()));
      }
    } else {
      ServeParameterRequests();
      msg::SensorSample s;
      while (sensor_reader_.Take(s)) {
        if (s.robot_id() != o_.robot_id) continue;
        have_sample_ = true;
        last_sample_seq_ = s.seq();
        Execute(session_.OnSample(codec::ToMeasurement(s), NowNs()));
      }
    }
  }

  // Each request is checked as wmr-controller checks it (ApplyAssignments: the scenario's
  // reader against the parameters the board holds), then put in the board's format
  // (ToBoardParams); a valid one goes to the session, which sends it before its sample and
  // answers when the board has.
  void ServeParameterRequests() {
    msg::ParameterRequest request;
    while (param_requests_.Take(request)) {
      if (request.robot_id() != o_.robot_id || request.process().to_string() != kProcessName) {
        continue;
      }
      const control::ParameterChange change = codec::ToParameterChange(request);
      control::ChangeOutcome outcome;
      outcome.request_id = change.request_id;
      control::ControllerParams after;
      outcome.verdict = control::ApplyAssignments(
          board_params_, change.assignments, "request " + std::to_string(change.request_id), after);
      if (!outcome.verdict.ok()) {
        Answer(outcome, 0.0);
        continue;
      }
      std::vector<std::string> names;
      std::string text;
      for (const control::ParameterAssignment& a : change.assignments) {
        names.push_back(a.name);
        text += (text.empty() ? "" : ",") + a.name + "=" + a.value;
      }
      BoardParamConversion board = ToBoardParams(names, after);
      if (!board.ok()) {
        outcome.verdict = {static_cast<control::ParameterProblem>(board.problem), board.name,
                           "request " + std::to_string(change.request_id) + ": " + board.message};
        Answer(outcome, 0.0);
        continue;
      }
      const std::size_t before = session_.params_waiting();
      Execute(session_.OnParamRequest(
          ParamRequest{change.request_id, change.at_seq, std::move(board.values), text}, NowNs()));
      if (session_.params_waiting() > before) {
        held_changes_.push_back(change);
        outcome.state = control::ChangeState::kScheduled;
        outcome.verdict.message = text;
        outcome.seq = change.at_seq.value_or(have_sample_ ? last_sample_seq_ + 1 : 0);
        Answer(outcome, 0.0);
      }
    }
  }

  void Answer(const control::ChangeOutcome& outcome, double t_s) {
    (outcome.state == control::ChangeState::kRejected ? changes_rejected_ : changes_applied_) +=
        outcome.state == control::ChangeState::kScheduled ? 0 : 1;
    if (outcome.state == control::ChangeState::kRejected) {
      WMR_LOG_WARN("parameter request %llu rejected (%s): %s",
                   static_cast<unsigned long long>(outcome.request_id),
                   control::ProblemName(outcome.verdict.problem), outcome.verdict.message.c_str());
    }
    if (!param_answers_.Write(
            codec::ToParameterAnswerMsg(outcome, o_.robot_id, kProcessName, t_s, NowNs()))) {
      WMR_LOG_WARN("could not write the answer to parameter request %llu",
                   static_cast<unsigned long long>(outcome.request_id));
    }
  }

  // Does what the session asked: the bytes first (they are due now), then the events in order.
  // A write error is handed back to the session after the events (the output is its buffer).
  void Execute(const SessionOutput& out) {
    std::error_code write_error;
    if (!out.tx.empty() && link_.state() == LinkState::kOpen) link_.Write(out.tx, write_error);
    for (const SessionEvent& e : out.events) std::visit([this](const auto& x) { Do(x); }, e);
    if (write_error) OnLinkError(write_error);
  }

  void OnLinkError(const std::error_code& ec) {
    backoff_.Reset(nanoseconds(NowNs()));
    backoff_.Failed(nanoseconds(NowNs()));  // first retry after the initial delay
    Execute(session_.OnLinkLost(NowNs(), ec.message()));
  }

  void Do(const SessionLog& l) {
    switch (l.level) {
      case LogLevel::kInfo:
        WMR_LOG_INFO("%s", l.text.c_str());
        break;
      case LogLevel::kWarn:
        WMR_LOG_WARN("%s", l.text.c_str());
        break;
      case LogLevel::kError:
        WMR_LOG_ERROR("%s", l.text.c_str());
        break;
    }
  }

  void Do(const SessionStateChange& c) {
    if (c.what == Change::kHandshake || c.what == Change::kBoardReset) return;
    PublishHealth(c.safe ? msg::SAFE_STATE : msg::RUNNING, c.message);
  }

  void Do(const SamplePublish& p) {
    msg::SensorSample s = codec::ToSensorSample(p.measurement, o_.robot_id, NowNs());
    s.flags(p.flags);
    sensor_writer_.Write(s);
  }

  void Do(const CommandPublish& p) {
    command_writer_.Write(codec::ToCommandMsg(p.command, o_.robot_id, p.seq, NowNs()));
  }

  // What the board did with a change: applied (the parameters the bridge holds for the board
  // follow) or refused.
  void Do(const ParamOutcomePublish& p) {
    control::ChangeOutcome outcome;
    outcome.request_id = p.request_id;
    outcome.seq = p.seq;
    outcome.verdict.message = p.message;
    auto held = std::find_if(
        held_changes_.begin(), held_changes_.end(),
        [&p](const control::ParameterChange& c) { return c.request_id == p.request_id; });
    if (p.applied) {
      outcome.state = control::ChangeState::kApplied;
      if (held != held_changes_.end()) {
        control::ApplyAssignments(board_params_, held->assignments, "applied", board_params_);
      }
    } else {
      outcome.state = control::ChangeState::kRejected;
      outcome.verdict.problem = static_cast<control::ParameterProblem>(p.reason);
      outcome.verdict.message = "request " + std::to_string(p.request_id) + ": " + p.message;
    }
    if (held != held_changes_.end()) held_changes_.erase(held);
    Answer(outcome, p.t_s);
  }

  // The board's sliding variables (BOARD_SETPOINT s1, s2, Eq. (33), in wire resolution: 1e-4 m/s,
  // 1e-3 rad/s) on wmr/controller_state, for the sample they answer. u1, u2 and the error rates
  // are not on the wire: NaN.
  void Do(const ControllerStatePublish& b) {
    constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
    msg::ControllerState st;
    st.robot_id(o_.robot_id);
    st.seq(b.seq);
    st.t_s(b.t_s);
    st.stamp_ns(NowNs());
    st.s1(b.s1_m_s);
    st.s2(b.s2_rad_s);
    st.u1(kUnknown);
    st.u2(kUnknown);
    st.e1_dot(kUnknown);
    st.e3_dot(kUnknown);
    st.saturated(0);
    if (state_writer_.Write(st)) ++controller_states_;
  }

  // ---- health and statistics (the one place; a shared health reporter will replace it) ----

  std::string LinkSummary() const {
    const DecoderCounters& c = session_.decoder_counters();
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "link %s: in %llu out %llu crc %llu rejected %llu resyncs %llu gaps %llu rtt "
                  "%.2f ms",
                  ToString(link_.state()).data(), static_cast<unsigned long long>(c.frames_ok),
                  static_cast<unsigned long long>(session_.counters().frames_out),
                  static_cast<unsigned long long>(c.crc_errors),
                  static_cast<unsigned long long>(c.rejected_frames()),
                  static_cast<unsigned long long>(c.resyncs),
                  static_cast<unsigned long long>(c.sequence_gaps),
                  static_cast<double>(session_.last_rtt_ns()) / 1e6);
    return buf;
  }

  void PublishHealth(msg::ProcessState state, const std::string& message) {
    const SessionCounters& n = session_.counters();
    codec::HealthFigures f;
    f.cycles = n.cycles;
    f.deadline_misses = n.command_misses + n.board_deadline_misses;
    f.late_samples = n.stale_commands + n.stale_board_setpoints;
    health_.Publish(state, f, message);
  }

  nlohmann::json BoardFaultsJson() const {
    nlohmann::json faults = nlohmann::json::array();
    for (const BoardFaultRecord& f : session_.board_faults()) {
      faults.push_back({{"reason", f.fault.reason},
                        {"name", ReasonName(f.fault.reason)},
                        {"detail", f.fault.detail},
                        {"board_cycle", f.fault.cycle},
                        {"stamp_ns", f.stamp_ns},
                        {"cycle", f.cycle}});
    }
    return faults;
  }

  nlohmann::json SafeStateEventsJson() const {
    nlohmann::json events = nlohmann::json::array();
    for (const SafeStateEvent& e : session_.safe_state_events()) {
      events.push_back(
          {{"event", e.event},
           {"stamp_ns", e.stamp_ns},
           {"last_valid_frame_ns", e.last_valid_frame_ns},
           {"silence_ms", static_cast<double>(e.stamp_ns - e.last_valid_frame_ns) / 1e6},
           {"cycle", e.cycle},
           {"last_valid_frame_cycle", e.last_valid_frame_cycle},
           {"sample", e.sample},
           {"reason", e.reason}});
    }
    return events;
  }

  nlohmann::json LinkEventsJson() const {
    nlohmann::json links = nlohmann::json::array();
    for (const LinkEvent& e : session_.link_events()) {
      links.push_back({{"event", e.event}, {"stamp_ns", e.stamp_ns}});
    }
    return links;
  }

  // The stats file: the same fields as before the session moved out of the shell.
  static nlohmann::json DecoderJson(const DecoderCounters& c) {
    nlohmann::json j = ReceiveErrorsJson(c);
    j["rejected_frames"] = c.rejected_frames();
    j["garbage_bytes"] = c.garbage_bytes;
    j["resyncs"] = c.resyncs;
    j["sequence_gaps"] = c.sequence_gaps;
    j["frames_missed"] = c.frames_missed;
    return j;
  }

  nlohmann::json Stats(int rc) const {
    const SessionCounters& n = session_.counters();
    const DecoderCounters& c = session_.decoder_counters();
    const LinkQualityParams& q = session_.config().link_quality;
    return {{"process", "wmr-serial-bridge"},
            {"role", o_.role == Role::kRobot ? "robot" : "controller"},
            {"cycles", n.cycles},
            {"clock_cycles", session_.clock_cycles()},
            {"skipped_clock_cycles", session_.skipped_clock_cycles()},
            {"link_timeout_cycles", session_.link_timeout_cycles()},
            {"frames_in", c.frames_ok},
            {"frames_out", n.frames_out},
            {"bytes_in", c.bytes},
            {"decoder", DecoderJson(c)},
            {"opens", n.opens},
            {"reconnects", n.reconnects},
            {"disconnects", n.disconnects},
            {"hellos", n.hellos},
            {"handshakes", n.handshakes},
            {"setpoints", n.setpoints},
            {"controller_states", controller_states_},
            {"safe_setpoints", n.safe_setpoints},
            {"safe_commands", n.safe_commands},
            {"command_misses", n.command_misses},
            {"board_deadline_misses", n.board_deadline_misses},
            {"stale_commands", n.stale_commands},
            {"refused_commands", n.refused_commands},
            {"command_gate", gate::ToJson(session_.gate())},
            {"stale_board_setpoints", n.stale_board_setpoints},
            {"board_safe_reports", n.board_safe_reports},
            {"link_safe_entries", n.link_safe_entries},
            {"command_safe_entries", n.command_safe_entries},
            {"link_bad_entries", n.link_bad_entries},
            {"estops_sent", n.estops_sent},
            {"param_sets_sent", n.param_sets_sent},
            {"param_resends", n.param_resends},
            {"parameter_changes_applied", changes_applied_},
            {"parameter_changes_rejected", changes_rejected_},
            {"link_quality",
             {{"max_rejected_ratio", q.max_rejected_ratio},
              {"window_ms", static_cast<double>(q.window_ns) / 1e6},
              {"min_frames", q.min_frames},
              {"max_ratio_seen", session_.max_ratio_seen()}}},
            {"board_faults_received", n.faults},
            {"board_faults", BoardFaultsJson()},
            {"safe_state_events", SafeStateEventsJson()},
            {"link_events", LinkEventsJson()},
            {"rtt_us", metrics::LatencyPercentilesUs(session_.rtt())},
            {o_.role == Role::kRobot ? "report_to_setpoint_us" : "sim_sensor_to_board_setpoint_us",
             metrics::LatencyPercentilesUs(session_.latency())},
            {"exit_code", rc},
            {"exit_reason", exit_reason_}};
  }

  int Finish(int rc) {
    PublishHealth(rc == kBridgeExitOk ? msg::STOPPING : msg::FAULT, exit_reason_);
    WMR_LOG_INFO("%s: %s", exit_reason_.c_str(), LinkSummary().c_str());
    if (!o_.stats_file.empty()) std::ofstream(o_.stats_file) << Stats(rc).dump(2) << "\n";
    dds::WaitForAcknowledgments(health_.writer().get(), app::StopAckWait(std::chrono::seconds(1)));
    return rc;
  }

  const BridgeOptions& o_;
  app::StopSignal& stop_;
  SerialLink& link_;
  ReconnectBackoff backoff_;
  std::error_code last_open_error_;
  std::string last_open_detail_;  // the link's detail() at the last open, logged when it changes
  bool bad_rate_ = false;         // the device refused the baud rate: exit 2
  BoardSession session_;
  control::ControllerParams board_params_;  // what the board holds (as far as it has answered)
  std::vector<control::ParameterChange> held_changes_;  // sent to the session, not yet answered
  bool have_sample_ = false;
  std::uint64_t last_sample_seq_ = 0;
  std::uint64_t changes_applied_ = 0, changes_rejected_ = 0;
  // Before the node: its command reader's listener fills it from Fast DDS's thread.
  dds::GoneWriters gone_writers_;
  std::vector<gate::WriterId> gone_buffer_;
  dds::ParticipantFactory factory_;
  dds::Node node_;
  dds::Writer<msg::SensorSample> sensor_writer_;
  dds::Reader<msg::Command> command_reader_;
  dds::Writer<msg::Command> command_writer_;
  dds::Writer<msg::ControllerState> state_writer_;
  dds::Reader<msg::SensorSample> sensor_reader_;
  dds::Writer<msg::ParameterAnswer> param_answers_;
  dds::Reader<msg::ParameterRequest> param_requests_;
  dds::HealthReporter health_;
  std::array<std::uint8_t, 512> rx_buf_{};
  std::uint64_t controller_states_ = 0;
  std::string exit_reason_;
};

}  // namespace

int RunBridge(const BridgeOptions& options, SerialLink& link, app::StopSignal& stop) {
  BridgeNode node(options, link, stop);
  return node.Run();
}

int RunBridge(const BridgeOptions& options, app::StopSignal& stop) {
  AsioSerialLink link(AsioSerialLinkOptions{options.port, options.baud_rate});
  return RunBridge(options, link, stop);
}

}  // namespace wmr::serial
