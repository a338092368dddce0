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

#include "wmr/app/child_process.hpp"
#include "wmr/app/log.hpp"
#include "wmr/codec/codec.hpp"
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
      msg::SensorSample s;
      while (sensor_reader_.Take(s)) {
        if (s.robot_id() != o_.robot_id) continue;
        Execute(session_.OnSample(codec::ToMeasurement(s), NowNs()));
      }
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
