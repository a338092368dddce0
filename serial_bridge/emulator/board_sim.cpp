#include "board_sim.hpp"
#include "wmr/app/child_process.hpp"
#include "wmr/plant/truth_codec.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "board_constants.hpp"
#include "pty.hpp"
#include "wmr/app/log.hpp"
#include "wmr/control/sliding_mode.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/loop/cycle.hpp"
#include "wmr/loop/pacer.hpp"
#include "wmr/loop/periodic_executor.hpp"
#include "wmr/metrics/latency_histogram.hpp"
#include "wmr/model/sensor.hpp"
#include "wmr/plant/plant_simulator.hpp"
#include "wmr/serial/board_session.hpp"
#include "wmr/serial/codec.h"
#include "wmr/serial/counters_json.hpp"
#include "wmr_board.h"

namespace wmr::serial {
namespace {

constexpr double kErrorWindowS = 0.5;  // robot role: error log windows of 0.5 s

std::int16_t ClampI16(double x) {
  return static_cast<std::int16_t>(std::clamp(std::lround(x), -32767L, 32767L));
}

// The firmware's constant table, from the scenario: what a firmware build would
// bake in.
wmr_board_config MakeBoardConfig(const BoardSimOptions& o) {
  const scenario::Scenario& s = o.scenario;
  wmr_board_config c{};
  c.roles = o.role == BoardRole::kRobot ? WMR_CAP_ROLE_ROBOT : WMR_CAP_ROLE_CONTROLLER;
  c.timeout_cycles = static_cast<std::uint8_t>(o.timeout_cycles);
  c.recent_frames = 8;
  c.fw_version = 1;
  c.live_params = o.live_params ? 1u : 0u;
  // The controller board's model of the robot is the controller's (its nominal parameters).
  c.law = LawParamsFor(s.controller, scenario::ControllerSliceOf(s).nominal_robot.params(),
                       s.plant.sensor.potentiometer);
  return c;
}

// The DDS side of --publish-truth: one participant, one wmr/ground_truth
// writer.
class TruthPublisher {
 public:
  explicit TruthPublisher(const BoardSimOptions& o)
      : factory_(o.dds), node_(factory_), writer_(node_.CreateWriter<msg::GroundTruth>()) {}
  TruthPublisher(const TruthPublisher&) = delete;
  TruthPublisher& operator=(const TruthPublisher&) = delete;
  bool WaitForReaders(int readers, double timeout_s) const {
    return writer_.WaitForMatched(readers,
                                  std::chrono::milliseconds(static_cast<long>(timeout_s * 1e3)));
  }
  void Write(const msg::GroundTruth& m) {
    if (writer_.Write(m)) ++written_;
  }
  // Lets the last samples reach their readers before the process ends, within wmr-plant's bound
  // (1 s): a reader that died (a SIGKILLed launcher) must not keep the emulator alive, and no
  // component may outlive its launcher by more than a second or two (launcher/README.md).
  void Flush() {
    dds::WaitForAcknowledgments(writer_.get(), app::StopAckWait(std::chrono::seconds(1)));
  }
  std::uint64_t written() const { return written_; }

 private:
  dds::ParticipantFactory factory_;
  dds::Node node_;
  dds::Writer<msg::GroundTruth> writer_;
  std::uint64_t written_ = 0;
};

struct MaxAbs {
  double value = 0.0;
  void Add(double x) { value = std::max(value, std::abs(x)); }
};

// One window of the robot role's error log (LogErrorWindow), held compact until the stats file.
struct ErrorWindow {
  double t_s = 0.0;
  std::int64_t start_ns = 0, end_ns = 0;
  double e1_m = 0.0, e2_m = 0.0, e3_rad = 0.0;
  double truth_e1_m = 0.0, truth_e2_m = 0.0, truth_e3_rad = 0.0;
  std::uint64_t safe_cycles = 0;
};

// The log holds at most this many windows: when full, neighbours are merged in pairs (maxima of
// both, the later end) and windows become twice as long, so a run of any length keeps a fixed
// log (a 0.5 s window as JSON grew the emulator by ~11 MB an hour) at a resolution of at least
// its length / (kMaxErrorWindows / 2).
constexpr std::size_t kMaxErrorWindows = 2048;
// The stats file lists the first this many safe-state events and FAULTs (all are counted).
constexpr std::size_t kMaxLoggedEvents = 1000;

ErrorWindow Merged(const ErrorWindow& a, const ErrorWindow& b) {
  ErrorWindow m = b;
  m.start_ns = a.start_ns;
  m.e1_m = std::max(a.e1_m, b.e1_m);
  m.e2_m = std::max(a.e2_m, b.e2_m);
  m.e3_rad = std::max(a.e3_rad, b.e3_rad);
  m.truth_e2_m = std::max(a.truth_e2_m, b.truth_e2_m);
  m.truth_e3_rad = std::max(a.truth_e3_rad, b.truth_e3_rad);
  m.safe_cycles = a.safe_cycles + b.safe_cycles;
  return m;  // t_s and truth_e1_m: the later window's end
}

class BoardSim final : public loop::CycleComponent {
 public:
  BoardSim(const BoardSimOptions& o, app::StopSignal& stop, TruthPublisher* truth)
      : o_(o),
        period_ns_(CheckLinkPeriod(o.scenario.control_period_s)),
        error_window_ticks_(
            static_cast<std::uint64_t>(std::llround(kErrorWindowS / o.scenario.control_period_s))),
        stop_(stop),
        truth_pub_(truth),
        pty_(o.pty_link),
        plant_(o.scenario.plant),
        robot_model_(scenario::ControllerSliceOf(o.scenario).nominal_robot),
        float_law_(FloatLawParams(o.scenario), robot_model_) {
    const wmr_board_config cfg = MakeBoardConfig(o);
    wmr_board_init(&board_, &cfg);
    wmr_link_rx_init(&rx_);
    if (o.role == BoardRole::kController &&
        o.scenario.controller.law != control::Law::kControllableTorch) {
      WMR_LOG_WARN(
          "the board implements the controllable-torch law only; the "
          "scenario's law "
          "is ignored");
    }
    std::printf("%s\n", pty_.slave_path().c_str());
    std::fflush(stdout);
    WMR_LOG_INFO("%s role on %s (link %s)", o.role == BoardRole::kRobot ? "robot" : "controller",
                 pty_.slave_path().c_str(), o.pty_link.c_str());
  }

  // The board's loop is services/loop's cycle skeleton on the board's clock
  // (ReceivingPacer): between two ticks the pty is read and every frame handled
  // as it arrives (the UART interrupt); each tick is Read (the robot's sensors
  // into the board's inputs), Update (the board's cycle, the servo set-points,
  // one period of the robot) and Write (the truth, the report, a FAULT). A host
  // stall that skipped slots runs each missed tick in turn (the robot's time
  // goes on), counted as skipped_ticks.
  int Run() {
    ReceivingPacer pacer(*this);
    loop::ExecutorOptions eo;
    eo.period = loop::Nanoseconds{period_ns_};
    loop::PeriodicExecutor executor(pacer, eo);
    stop_.OnStop([&executor] { executor.RequestStop(); });
    loop::RunCycles(executor, *this);
    stop_.OnStop({});
    WriteStats();
    return 0;
  }

  loop::CycleResult Read(const loop::CycleInfo&) override {
    if (stop_.requested() || done_) return loop::CycleResult::kStop;
    ReadTick();
    return loop::CycleResult::kContinue;
  }
  loop::CycleResult Update(const loop::CycleInfo&) override {
    UpdateTick();
    return loop::CycleResult::kContinue;
  }
  loop::CycleResult Write(const loop::CycleInfo& info) override {
    WriteTick();
    for (std::uint64_t j = 0; j < info.skipped && !stop_.requested() && !done_; ++j) {
      ++skipped_;
      ReadTick();
      UpdateTick();
      WriteTick();
    }
    return stop_.requested() || done_ ? loop::CycleResult::kStop : loop::CycleResult::kContinue;
  }

  // The board's clock: waits for each deadline by receiving from the pty.
  class ReceivingPacer final : public loop::Pacer {
   public:
    explicit ReceivingPacer(BoardSim& sim) : sim_(sim) {}
    loop::Nanoseconds Now() override { return loop::Nanoseconds{dds::MonotonicNowNs()}; }
    void SleepUntil(loop::Nanoseconds deadline) override { sim_.ReceiveUntil(deadline.count()); }

   private:
    BoardSim& sim_;
  };

 private:
  static control::ControllerParams FloatLawParams(const scenario::Scenario& s) {
    control::ControllerParams p = s.controller;
    p.law = control::Law::kControllableTorch;
    p.output = model::CommandMode::kWheelSpeed;
    p.printed_variant = false;
    p.control_period_s = s.control_period_s;
    return p;
  }

  void ReceiveUntil(std::int64_t deadline) {
    for (;;) {
      std::int64_t now = dds::MonotonicNowNs();
      SendHeld(now);
      if (now >= deadline) return;
      // Wake for the next held answer too (ns resolution: ppoll, not poll's ms).
      const std::int64_t wake = held_.empty() ? deadline : std::min(deadline, held_.front().due_ns);
      pollfd pfd{pty_.master_fd(), POLLIN, 0};
      const std::int64_t wait = std::max<std::int64_t>(0, wake - now);
      const timespec ts{static_cast<time_t>(wait / 1'000'000'000),
                        static_cast<long>(wait % 1'000'000'000)};
      const int r = ppoll(&pfd, 1, &ts, nullptr);
      if (r <= 0) continue;
      std::uint8_t buf[256];
      const ssize_t n = read(pty_.master_fd(), buf, sizeof buf);
      if (n <= 0) continue;
      rx_ns_ = dds::MonotonicNowNs();
      bytes_in_ += static_cast<std::uint64_t>(n);
      for (ssize_t i = 0; i < n; ++i) PushByte(buf[i]);
    }
  }

  void PushByte(std::uint8_t byte) {
    wmr_msg msg{};
    const wmr_link_status st = wmr_link_rx_push(&rx_, byte, &msg);
    if (st == WMR_LINK_MSG_READY) {
      OnFrame(msg);
    } else if (st != WMR_LINK_NEED_MORE && st != WMR_LINK_DISCARDED) {
      board_.rx_errors = 1;
    }
  }

  void OnFrame(const wmr_msg& in) {
    const std::uint32_t accepted_before = board_.counters.setpoints_accepted;
    const bool was_safe = board_.safe != 0;
    wmr_msg reply{};
    const bool answer = wmr_board_on_frame(&board_, &in, &reply) != 0;
    if (in.id == WMR_MSG_HELLO && board_.role != WMR_ROLE_NONE && !started_) {
      started_ = true;
      start_ns_ = dds::MonotonicNowNs();
      WMR_LOG_INFO("HELLO accepted (nonce %u): the run starts", in.u.hello.nonce);
    }
    if (in.id == WMR_MSG_SETPOINT && board_.counters.setpoints_accepted != accepted_before) {
      const std::int64_t sent = report_sent_ns_[in.u.setpoint.answers];
      if (sent != 0) latency_.Add(dds::MonotonicNowNs() - sent);
      if (was_safe && board_.safe == 0) LogEvent("resume", "enabled set-point");
    }
    if (was_safe == false && board_.safe != 0) {
      LogEvent("enter", in.id == WMR_MSG_ESTOP
                            ? "ESTOP reason " + std::to_string(in.u.fault.reason) + " (latched)"
                            : std::string("SETPOINT with ENABLE = 0"));
    }
    // The board applied a change before this sample's update: the float law follows before it
    // is compared, so fixed vs float stays a check of the arithmetic, not of the parameters.
    wmr_msg ack{};
    const bool have_ack = wmr_board_take_param_ack(&board_, &ack) != 0;
    if (have_ack) OnParamAck(ack.u.param_ack);
    if (in.id == WMR_MSG_SIM_SENSOR && answer) CompareWithFloat(in.u.sim_sensor);
    if (answer && reply.id == WMR_MSG_BOARD_SETPOINT && o_.answer_delay_ns > 0) {
      held_.push_back({rx_ns_ + o_.answer_delay_ns, reply});              // written by SendHeld
      if (have_ack) held_.push_back({rx_ns_ + o_.answer_delay_ns, ack});  // after its setpoint
    } else {
      if (answer) Send(reply);
      if (have_ack) Send(ack);  // after the BOARD_SETPOINT it belongs to (PROTOCOL.md 2)
    }
  }

  // Writes the held BOARD_SETPOINTs that are due (--answer-delay-us), in order.
  void SendHeld(std::int64_t now) {
    while (!held_.empty() && held_.front().due_ns <= now) {
      Send(held_.front().msg);
      held_.pop_front();
    }
  }

  // A PARAM_ACK the board produced: logged and kept for the stats file; applied: the float
  // law gets the board's new constants.
  void OnParamAck(const wmr_param_ack& a) {
    nlohmann::json e = {{"request_id", a.request_id},
                        {"status", a.status},
                        {"duplicate", (a.flags & WMR_PARAM_ACK_DUPLICATE) != 0},
                        {"board_sample", a.applied_seq},
                        {"answers", a.answers},
                        {"stamp_ns", dds::MonotonicNowNs()}};
    if (a.status == WMR_PARAM_OK && (a.flags & WMR_PARAM_ACK_DUPLICATE) == 0) {
      const control::ControllerParams p = WithBoardLaw(FloatLawParams(o_.scenario), board_.cfg.law);
      float_law_ = control::SlidingModeController(p, robot_model_);
      e["gains"] = {{"k1", p.gains.k1}, {"k3", p.gains.k3}, {"k22", p.gains.k22},
                    {"p1", p.gains.p1}, {"p2", p.gains.p2}, {"q1", p.gains.q1},
                    {"q2", p.gains.q2}};
      e["boundary_layer"] = p.boundary_layer;
      e["switching"] = p.switching == control::Switching::kSign ? "sgn" : "sat";
      WMR_LOG_INFO("PARAM request %u applied before board sample %u (SIM_SENSOR frame %u)",
                   a.request_id, a.applied_seq, a.answers);
    } else {
      WMR_LOG_INFO(
          "PARAM request %u: status %u%s", a.request_id, a.status,
          (a.flags & WMR_PARAM_ACK_DUPLICATE) != 0 ? " (duplicate: not applied again)" : "");
    }
    if (param_events_.size() < 1000) param_events_.push_back(std::move(e));
  }

  void CompareWithFloat(const wmr_sim_sensor& wire) {
    wmr_msg w{};
    w.version = WMR_LINK_VERSION;
    w.id = WMR_MSG_SIM_SENSOR;
    w.u.sim_sensor = wire;
    const auto si = std::get<SimSensor>(FromWire(w).payload);
    model::Measurement m;
    m.raw = {si.adc_linear, si.adc_rotary};
    m.errors = model::ErrorsFromPotentiometers(m.raw, o_.scenario.plant.sensor.potentiometer);
    m.w_rw_rad_s = si.wheel_speed_right_rad_s;
    m.w_lw_rad_s = si.wheel_speed_left_rad_s;
    m.l_m = si.torch_length_m;
    m.omega_r_rad_s = si.omega_ref_rad_s;
    const control::ControllerOutput f = float_law_.Update(m, memory_);
    const wmr_law_output& q = board_.last_law;
    diff_wheel_.Add(FromQ24(q.wheel_right_sp) - f.command.wheel_speed_sp_rad_s(0));
    diff_wheel_.Add(FromQ24(q.wheel_left_sp) - f.command.wheel_speed_sp_rad_s(1));
    diff_torch_.Add(FromQ24(q.torch_rate) - f.command.torch_rate_m_s);
    diff_s1_.Add(FromQ24(q.s1) - f.s1);
    diff_s2_.Add(FromQ24(q.s2) - f.s2);
    diff_e12_.Add(FromQ24(q.e1) - m.errors.e1_m);
    diff_e12_.Add(FromQ24(q.e2) - m.errors.e2_m);
    diff_e3_.Add(FromQ24(q.e3) - m.errors.e3_rad);
    max_wheel_sp_.Add(f.command.wheel_speed_sp_rad_s(0));
    max_wheel_sp_.Add(f.command.wheel_speed_sp_rad_s(1));
    ++compared_;
    if (static_cast<double>(board_.counters.sim_sensors) * o_.scenario.control_period_s >=
        o_.settle_s) {
      settled_e1_.Add(FromQ24(q.e1));
      settled_e2_.Add(FromQ24(q.e2));
      settled_e3_.Add(FromQ24(q.e3));
    }
  }

  // One tick, in three parts. Read: the robot's sensors as the board's A/D and
  // encoders see them.
  void ReadTick() {
    ++ticks_;
    tick_was_safe_ = board_.safe != 0;
    tick_out_ = wmr_msg{};
    tick_send_ = false;
    tick_robot_ = o_.role == BoardRole::kRobot && started_;
    if (!tick_robot_) return;
    const model::Measurement truth_m = plant_.Measure();
    tick_truth_ = plant_.Truth();
    const model::PotentiometerParams& pot = o_.scenario.plant.sensor.potentiometer;
    tick_raw_ = model::ReadPotentiometers(tick_truth_.errors, pot);
    tick_in_ = wmr_board_inputs{};
    tick_in_.adc_linear = tick_raw_.linear_raw;
    tick_in_.adc_rotary = tick_raw_.angle_raw;
    tick_in_.wheel_right_mrad_s = ClampI16(truth_m.w_rw_rad_s * 1e3);
    tick_in_.wheel_left_mrad_s = ClampI16(truth_m.w_lw_rad_s * 1e3);
    tick_in_.torch_length_10um =
        static_cast<std::uint16_t>(std::clamp(std::lround(truth_m.l_m * 1e5), 0L, 65535L));
  }

  // Update: the board's cycle (its report, its watchdog) and, in the robot
  // role, the scoring and one period of the robot under the set-points the
  // board holds.
  void UpdateTick() {
    if (!tick_robot_) {
      tick_send_ = wmr_board_cycle(&board_, nullptr, &tick_out_) != 0;
      if (o_.role == BoardRole::kController && started_ && o_.duration_s > 0.0 &&
          static_cast<double>(dds::MonotonicNowNs() - start_ns_) * 1e-9 >= o_.duration_s) {
        done_ = true;
      }
      return;
    }
    const plant::GroundTruth& truth = tick_truth_;
    tick_send_ = wmr_board_cycle(&board_, &tick_in_, &tick_out_) != 0;
    if (tick_send_) report_sent_ns_[tick_out_.seq] = dds::MonotonicNowNs();
    // Score what the board reports (Eq. (40) from its A/D) and the truth.
    const model::PotentiometerParams& pot = o_.scenario.plant.sensor.potentiometer;
    const model::TrackingErrors e40 = model::ErrorsFromPotentiometers(tick_raw_, pot);
    if (truth.t_s >= o_.settle_s) {
      reported_e1_.Add(e40.e1_m);
      reported_e2_.Add(e40.e2_m);
      reported_e3_.Add(e40.e3_rad);
      truth_e2_.Add(truth.errors.e2_m);
      truth_e3_.Add(truth.errors.e3_rad);
    }
    final_truth_ = truth;
    final_e40_ = e40;
    LogErrorWindow(truth, e40);
    // The servo boards apply the set-points the main board holds (one I2C cycle
    // late: the ones received during the last period), over the next period.
    tick_cmd_ = model::SafeCommand();
    tick_cmd_.wheel_speed_sp_rad_s = {board_.active.wheel_right_mrad_s * kWheelSpeedLsbRadS,
                                      board_.active.wheel_left_mrad_s * kWheelSpeedLsbRadS};
    tick_cmd_.torch_rate_m_s = board_.active.torch_rate_2um_s * kTorchRateLsbMS;
    if (board_.safe) tick_cmd_ = model::SafeCommand();
    tick_step_ = plant_.Advance(tick_cmd_, o_.scenario.control_period_s);
  }

  // Write: the emulated robot's truth (for scoring), the board's report, a
  // FAULT.
  void WriteTick() {
    if (tick_robot_) {
      const plant::GroundTruth& truth = tick_truth_;
      if (truth_pub_ != nullptr) {
        // The emulated robot's truth, for scoring only; command_seq = the cycle
        // (the bridge numbers its own samples).
        truth_pub_->Write(plant::ToGroundTruthMsg(
            truth, tick_step_, o_.robot_id, dds::MonotonicNowNs(), board_.safe != 0, truth.seq));
      }
      if (board_.safe) ++safe_cycles_;
      if (o_.duration_s > 0.0 && plant_.time_s() >= o_.duration_s) {
        done_ = true;
        // The last sample (t = duration), as wmr-plant's: its command is never
        // integrated.
        if (truth_pub_ != nullptr) {
          const plant::GroundTruth last = plant_.Truth();
          truth_pub_->Write(plant::ToGroundTruthMsg(
              last, plant_.Preview(tick_cmd_, o_.scenario.control_period_s), o_.robot_id,
              dds::MonotonicNowNs(), board_.safe != 0, last.seq));
        }
      }
    }
    if (!tick_was_safe_ && board_.safe != 0) {
      LogEvent("enter", "no valid input for " + std::to_string(o_.timeout_cycles) + " cycles");
    }
    if (tick_send_) Send(tick_out_);
    // A FAULT of this cycle (the board's own watchdog, a hardware fault), after
    // the report.
    wmr_msg fault{};
    if (wmr_board_take_fault(&board_, &fault) != 0) {
      Send(fault);
      if (faults_.size() < kMaxLoggedEvents)
        faults_.push_back({{"reason", fault.u.fault.reason},
                           {"detail", fault.u.fault.detail},
                           {"cycle", fault.u.fault.cycle},
                           {"tick", ticks_},
                           {"stamp_ns", dds::MonotonicNowNs()}});
      WMR_LOG_INFO("FAULT reason %u sent at tick %llu", fault.u.fault.reason,
                   static_cast<unsigned long long>(ticks_));
    }
  }

  // Robot role: for each 0.5 s of plant time (longer in a long run: kMaxErrorWindows), the largest
  // reported (Eq. (40)) errors, the largest true |e2|, |e3|, the true e1 at its end (the
  // along-track lag behind the reference, which Eq. (40) cannot see: it grows
  // by nu_r per second while the robot stands) and the safe cycles; stamped
  // (CLOCK_MONOTONIC) at both ends, so a test can score each phase of a run.
  void LogErrorWindow(const plant::GroundTruth& truth, const model::TrackingErrors& e40) {
    if (window_ticks_ == 0) window_start_ns_ = dds::MonotonicNowNs();
    window_e1_.Add(e40.e1_m);
    window_e2_.Add(e40.e2_m);
    window_e3_.Add(e40.e3_rad);
    window_truth_e2_.Add(truth.errors.e2_m);
    window_truth_e3_.Add(truth.errors.e3_rad);
    if (board_.safe) ++window_safe_;
    if (++window_ticks_ < error_window_ticks_) return;
    if (error_windows_.size() == kMaxErrorWindows) {
      for (std::size_t i = 0; i < kMaxErrorWindows / 2; ++i) {
        error_windows_[i] = Merged(error_windows_[2 * i], error_windows_[2 * i + 1]);
      }
      error_windows_.resize(kMaxErrorWindows / 2);
      error_window_ticks_ *= 2;
    }
    error_windows_.push_back({truth.t_s, window_start_ns_, dds::MonotonicNowNs(), window_e1_.value,
                              window_e2_.value, window_e3_.value, truth.errors.e1_m,
                              window_truth_e2_.value, window_truth_e3_.value, window_safe_});
    window_ticks_ = window_safe_ = 0;
    window_e1_ = window_e2_ = window_e3_ = window_truth_e2_ = window_truth_e3_ = MaxAbs{};
  }

  void LogEvent(const char* event, const std::string& why) {
    if (std::string_view(event) == "enter") ++safe_entries_;
    const double t = o_.role == BoardRole::kRobot ? plant_.time_s() : 0.0;
    if (events_.size() < kMaxLoggedEvents)
      events_.push_back({{"event", event},
                         {"tick", ticks_},
                         {"t_s", t},
                         {"stamp_ns", dds::MonotonicNowNs()},
                         {"reason", why}});
    WMR_LOG_INFO("%s safe state at tick %llu (t = %.2f s): %s",
                 std::string_view(event) == "enter" ? "entered" : "left",
                 static_cast<unsigned long long>(ticks_), t, why.c_str());
  }

  void Send(const wmr_msg& msg) {
    std::uint8_t buf[WMR_LINK_MAX_ENCODED];
    std::size_t len = 0;
    if (wmr_link_encode(&msg, buf, sizeof buf, &len) != WMR_LINK_MSG_READY) {
      ++encode_errors_;
      return;
    }
    std::size_t off = 0;
    while (off < len) {
      const ssize_t n = write(pty_.master_fd(), buf + off, len - off);
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) {
          pollfd pfd{pty_.master_fd(), POLLOUT, 0};
          poll(&pfd, 1, 5);
          continue;
        }
        ++write_errors_;
        return;
      }
      off += static_cast<std::size_t>(n);
    }
    ++frames_out_;
  }

  nlohmann::json LatencyJson() const { return metrics::LatencyPercentilesUs(latency_); }

  static nlohmann::json RxJson(const wmr_link_counters& c) {
    nlohmann::json j = ReceiveErrorsJson(c);
    j["discarded_bytes"] = c.discarded_bytes;
    return j;
  }

  void WriteStats() {
    const wmr_link_counters& c = rx_.counters;
    const wmr_board_counters& b = board_.counters;
    nlohmann::json j = {
        {"process", "wmr-board-sim"},
        {"role", o_.role == BoardRole::kRobot ? "robot" : "controller"},
        {"ticks", ticks_},
        {"skipped_ticks", skipped_},
        {"bytes_in", bytes_in_},
        {"frames_in", c.frames_ok},
        {"frames_out", frames_out_},
        {"rx", RxJson(c)},
        {"hellos", b.hellos},
        {"setpoints_accepted", b.setpoints_accepted},
        {"setpoints_refused", b.setpoints_refused},
        {"sim_sensors", b.sim_sensors},
        {"live_params", o_.live_params},
        {"param_sets", b.param_sets},
        {"params_applied", b.params_applied},
        {"params_refused", b.params_refused},
        {"param_events", param_events_},
        {"estops", b.estops},
        {"faults_sent", b.faults},
        {"faults", faults_},
        {"safe_entries", safe_entries_},
        {"safe_cycles", safe_cycles_},
        {"safe_state_events", events_},
        {"write_errors", write_errors_},
        {"report_to_setpoint_us", LatencyJson()},
    };
    if (o_.role == BoardRole::kRobot) {
      j["t_s"] = plant_.time_s();
      j["settle_s"] = o_.settle_s;
      j["reported_max_abs_after_settle"] = {{"e1_m", reported_e1_.value},
                                            {"e2_m", reported_e2_.value},
                                            {"e3_rad", reported_e3_.value}};
      j["truth_max_abs_after_settle"] = {{"e2_m", truth_e2_.value}, {"e3_rad", truth_e3_.value}};
      j["final_truth"] = {{"e1_m", final_truth_.errors.e1_m},
                          {"e2_m", final_truth_.errors.e2_m},
                          {"e3_rad", final_truth_.errors.e3_rad},
                          {"l_m", final_truth_.state.l_m}};
      j["final_reported"] = {
          {"e1_m", final_e40_.e1_m}, {"e2_m", final_e40_.e2_m}, {"e3_rad", final_e40_.e3_rad}};
      j["reported_error_windows"] = nlohmann::json::array();
      for (const ErrorWindow& w : error_windows_) {
        j["reported_error_windows"].push_back({{"t_s", w.t_s},
                                               {"start_ns", w.start_ns},
                                               {"end_ns", w.end_ns},
                                               {"e1_m", w.e1_m},
                                               {"e2_m", w.e2_m},
                                               {"e3_rad", w.e3_rad},
                                               {"truth_e1_m", w.truth_e1_m},
                                               {"truth_e2_m", w.truth_e2_m},
                                               {"truth_e3_rad", w.truth_e3_rad},
                                               {"safe_cycles", w.safe_cycles}});
      }
      j["error_window_s"] = static_cast<double>(error_window_ticks_) * o_.scenario.control_period_s;
    } else {
      j["compared_samples"] = compared_;
      j["fixed_vs_float_max_abs"] = {{"wheel_speed_sp_rad_s", diff_wheel_.value},
                                     {"torch_rate_m_s", diff_torch_.value},
                                     {"s1_m_s", diff_s1_.value},
                                     {"s2_rad_s", diff_s2_.value},
                                     {"e1_e2_m", diff_e12_.value},
                                     {"e3_rad", diff_e3_.value}};
      j["float_wheel_speed_sp_max_abs_rad_s"] = max_wheel_sp_.value;
      j["board_errors_max_abs_after_settle"] = {
          {"e1_m", settled_e1_.value}, {"e2_m", settled_e2_.value}, {"e3_rad", settled_e3_.value}};
      WMR_LOG_INFO(
          "fixed point vs float over %llu samples: wheel set-points %.3g "
          "rad/s, torch "
          "rate %.3g m/s, s1 %.3g m/s, s2 %.3g rad/s (largest differences)",
          static_cast<unsigned long long>(compared_), diff_wheel_.value, diff_torch_.value,
          diff_s1_.value, diff_s2_.value);
    }
    if (!o_.stats_file.empty()) std::ofstream(o_.stats_file) << j.dump(2) << "\n";
  }

  const BoardSimOptions& o_;
  // The board's clock: the scenario's control period, which must be the link
  // protocol's (the board refuses other HELLO periods; CheckLinkPeriod throws
  // at construction).
  const std::int64_t period_ns_;
  std::uint64_t error_window_ticks_;  // kErrorWindowS in board cycles, doubled at each merge
  app::StopSignal& stop_;
  TruthPublisher* truth_pub_;  // null without --publish-truth
  Pty pty_;
  plant::PlantSimulator plant_;
  model::RobotModel robot_model_;
  // --answer-delay-us: BOARD_SETPOINTs waiting for their time, and when the bytes that
  // completed the current frame were read.
  struct HeldAnswer {
    std::int64_t due_ns;
    wmr_msg msg;
  };
  std::deque<HeldAnswer> held_;
  std::int64_t rx_ns_ = 0;
  control::SlidingModeController float_law_;
  nlohmann::json param_events_ = nlohmann::json::array();
  control::ControllerMemory memory_;
  wmr_board board_{};
  wmr_link_rx rx_{};
  bool started_ = false;
  bool done_ = false;
  std::int64_t start_ns_ = 0;
  std::int64_t report_sent_ns_[256]{};
  metrics::LatencyHistogram latency_;  // fixed memory, whatever the run's length
  std::uint64_t ticks_ = 0, skipped_ = 0, bytes_in_ = 0, frames_out_ = 0;
  std::uint64_t encode_errors_ = 0, write_errors_ = 0, safe_cycles_ = 0, safe_entries_ = 0;
  std::uint64_t compared_ = 0;
  nlohmann::json events_ = nlohmann::json::array();
  nlohmann::json faults_ = nlohmann::json::array();
  MaxAbs reported_e1_, reported_e2_, reported_e3_, truth_e2_, truth_e3_;
  MaxAbs diff_wheel_, diff_torch_, diff_s1_, diff_s2_, diff_e12_, diff_e3_, max_wheel_sp_;
  MaxAbs settled_e1_, settled_e2_, settled_e3_;
  MaxAbs window_e1_, window_e2_, window_e3_, window_truth_e2_, window_truth_e3_;
  std::uint64_t window_ticks_ = 0, window_safe_ = 0;
  std::int64_t window_start_ns_ = 0;
  std::vector<ErrorWindow> error_windows_;  // at most kMaxErrorWindows
  plant::GroundTruth final_truth_;
  model::TrackingErrors final_e40_;
  // The tick in progress, between ReadTick, UpdateTick and WriteTick.
  bool tick_robot_ = false;
  bool tick_was_safe_ = false;
  bool tick_send_ = false;
  wmr_msg tick_out_{};
  wmr_board_inputs tick_in_{};
  plant::GroundTruth tick_truth_;
  model::PotentiometerReading tick_raw_{};
  model::Command tick_cmd_;
  plant::StepReport tick_step_{};
};

}  // namespace

int RunBoardSim(const BoardSimOptions& options, app::StopSignal& stop) {
  std::unique_ptr<TruthPublisher> truth;
  if (options.publish_truth && options.role == BoardRole::kRobot) {
    truth = std::make_unique<TruthPublisher>(options);
    // Before the pty exists: whoever waits for the pty link (wmr-hil) then
    // knows that no ground-truth sample can be written before its reader has
    // matched.
    if (options.min_truth_readers > 0 &&
        !truth->WaitForReaders(options.min_truth_readers, options.startup_timeout_s)) {
      WMR_LOG_ERROR("wmr/ground_truth: fewer than %d reader(s) within %.1f s",
                    options.min_truth_readers, options.startup_timeout_s);
      return kBoardSimExitPeerMissing;
    }
    WMR_LOG_INFO(
        "publishing the emulated robot's true state on "
        "wmr/ground_truth (domain %u, robot %u): "
        "emulator truth, for scoring only",
        static_cast<unsigned>(options.dds.domain_id.value_or(0)),
        static_cast<unsigned>(options.robot_id));
  } else if (options.publish_truth) {
    WMR_LOG_WARN("--publish-truth is for the robot role only: ignored");
  }
  int rc = 0;
  {
    BoardSim sim(options, stop, truth.get());
    rc = sim.Run();
  }
  if (truth) {
    truth->Flush();
    WMR_LOG_INFO("published %llu ground-truth samples",
                 static_cast<unsigned long long>(truth->written()));
  }
  return rc;
}

}  // namespace wmr::serial
