#include "controller_node.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>

#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/process_cpu.hpp"
#include "wmr/codec/codec.hpp"
#include "wmr/codec/parameter.hpp"
#include "wmr/control/controller_config.hpp"
#include "wmr/dds/health_reporter.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"

namespace wmr::control {
namespace {

msg::ControllerState ToStateMsg(const ControllerOutput& out, const model::Measurement& m,
                                std::uint16_t robot_id) {
  msg::ControllerState s;
  s.robot_id(robot_id);
  s.seq(m.seq);
  s.t_s(m.t_s);
  s.stamp_ns(dds::MonotonicNowNs());
  s.s1(out.s1);
  s.s2(out.s2);
  s.u1(out.u1);
  s.u2(out.u2);
  s.e1_dot(out.rates.e1_dot_m_s);
  s.e3_dot(out.rates.e3_dot_rad_s);
  s.saturated(0);
  return s;
}

// The process name parameter requests are addressed to (and answers come from).
constexpr std::string_view kProcessName = "wmr-controller";

// One robot of the controller: its law, live parameters, memory, counters, health instance and
// stats file. Used on the controller's own thread only.
struct RobotController {
  RobotController(const scenario::Scenario& sc, std::uint16_t id, std::string stats,
                  const std::vector<control::ParameterChange>& changes)
      : scenario(sc),
        robot_id(id),
        stats_file(std::move(stats)),
        robot(scenario::ControllerSliceOf(sc).nominal_robot),
        controller(sc.controller, robot),
        schedule(sc.controller) {
    for (const control::ParameterChange& c : changes) {
      const ChangeOutcome outcome = schedule.Submit(c, std::nullopt);
      if (outcome.state == ChangeState::kRejected) {
        throw std::runtime_error("scheduled change " + FormatScheduledChange(c) + ": " +
                                 outcome.verdict.message);
      }
    }
  }
  const scenario::Scenario& scenario;
  const std::uint16_t robot_id;
  const std::string stats_file;
  model::RobotModel robot;
  SlidingModeController controller;
  control::ParameterSchedule schedule;
  ControllerMemory memory;
  std::optional<std::uint64_t> last_updated;  // seq of the last sample updated
  std::uint64_t changes_applied{0};
  std::uint64_t changes_rejected{0};
  std::uint64_t cycles{0};
  std::uint64_t invalid{0};
  dds::HealthReporter health;
};

class ControllerNode {
 public:
  ControllerNode(const ControllerNodeOptions& o, app::StopSignal& stop)
      : o_(o),
        stop_(stop),
        instances_(!o.robots.empty()),
        factory_(o.dds,
                 [](std::string_view line) {
                   WMR_LOG_INFO("%.*s", static_cast<int>(line.size()), line.data());
                 }),
        node_(factory_) {
    // The command writer comes later (Run): the plant starts a run once a command writer has
    // matched, so it must exist only when this controller is about to listen.
    state_ = node_.CreateWriter<msg::ControllerState>(o.qos);
    // One robot: its HealthReporter creates the wmr/health writer; instances: one writer, each
    // robot publishing its own instance (robot_id, process) on it.
    if (instances_) {
      health_writer_ = node_.CreateWriter<msg::Health>(dds::QosVariant::kDefault);
      by_id_.assign(65536, nullptr);
      for (const ControllerRobotOptions& r : o.robots) {
        if (by_id_[r.robot_id] != nullptr) {
          throw std::runtime_error("robot " + std::to_string(r.robot_id) + " named twice");
        }
        robots_.push_back(std::make_unique<RobotController>(r.scenario, r.robot_id, r.stats_file,
                                                            r.scheduled_changes));
        robots_.back()->health = dds::HealthReporter(health_writer_, "wmr-controller", r.robot_id);
        by_id_[r.robot_id] = robots_.back().get();
      }
    } else {
      robots_.push_back(std::make_unique<RobotController>(o.scenario, o.robot_id, o.stats_file,
                                                          o.scheduled_changes));
      robots_.back()->health = dds::HealthReporter(node_, "wmr-controller", o.robot_id);
    }
    // Live parameters (issue 15): the same QoS in both pacings (idl/README.md). The listener
    // only wakes this thread, which takes requests between updates.
    answers_ = node_.CreateWriter<msg::ParameterAnswer>();
    requests_ = node_.CreateReader<msg::ParameterRequest>(dds::QosVariant::kDefault, {},
                                                          [this] { Wake(); });
  }

  int Run() {
    PublishHealthAll(msg::STARTING, "");
    // The command writer and the sensor reader are created only once the state readers are
    // there: the plant starts when it sees a command writer, so it cannot start a run whose
    // controller state would go unrecorded, nor one whose controller is not listening yet
    // (a recorder's sensor reader does not count as a controller).
    if (!state_.WaitForMatched(o_.min_state_readers, std::chrono::milliseconds(static_cast<long>(
                                                         o_.startup_timeout_s * 1e3)))) {
      WMR_LOG_ERROR("wmr/controller_state has fewer than %d readers after %.1f s",
                    o_.min_state_readers, o_.startup_timeout_s);
      exit_reason_ = "state readers missing";
      return Finish(app::ToInt(app::ExitCode::kMissingPeer));
    }
    command_ = node_.CreateWriter<msg::Command>(o_.qos);
    // Deadline misses count only while a plant is matched: once the plant has finished, the
    // reader's deadline keeps firing until this process is stopped, which is not a fault.
    // The listener only wakes this thread: replies are written here, never on a Fast DDS thread
    // (in lockstep a write may block for flow control, and the thread it would block is the one
    // that processes the acknowledgments that unblock it; idl/README.md, "Lockstep").
    sensor_ = node_.CreateReader<msg::SensorSample>(
        o_.qos,
        [this](const dds::EndpointEvent& e) {
          if (e.kind == dds::EndpointEventKind::kRequestedDeadlineMissed &&
              sensor_matched_.load() > 0) {
            deadline_misses_.fetch_add(static_cast<std::uint64_t>(std::max(e.change, 1)));
          } else if (e.kind == dds::EndpointEventKind::kMatched) {
            sensor_matched_ = e.total_count;
          }
        },
        [this] { Wake(); });
    stop_.OnStop([this] { Wake(); });
    for (const auto& r : robots_) {
      WMR_LOG_INFO("%s (%s) ready for robot %u", LawName(r->scenario.controller.law),
                   SwitchingName(r->scenario.controller.switching), r->robot_id);
    }
    PublishHealthAll(msg::RUNNING, "");
    while (!stop_.requested()) {
      {
        std::unique_lock lock(wake_mutex_);
        wake_cv_.wait_until(lock, robots_.front()->health.Next(),
                            [this] { return woken_ || stop_.requested(); });
        woken_ = false;
      }
      if (!ServeSamples()) break;
      // A period after the last report: after a long blocked write, one health, no burst.
      for (auto& r : robots_) {
        if (r->health.Due()) PublishHealth(*r, msg::RUNNING, "");
      }
    }
    stop_.OnStop({});
    if (exit_reason_.empty()) exit_reason_ = "stopped by signal";
    return Finish(exit_reason_ == "stopped by signal" ? app::ToInt(app::ExitCode::kOk)
                                                      : app::ToInt(app::ExitCode::kError));
  }

 private:
  // On a Fast DDS thread: only wakes the controller's own thread.
  void Wake() {
    {
      std::lock_guard lock(wake_mutex_);
      woken_ = true;
    }
    wake_cv_.notify_one();
  }

  // The robot a sample or request of `robot_id` is for; null if this process does not serve it.
  RobotController* RobotOf(std::uint16_t robot_id) {
    if (instances_) return by_id_[robot_id];
    return robot_id == o_.robot_id ? robots_.front().get() : nullptr;
  }

  // Answers every sample there is. False when a reply could not be written (lockstep: a reader
  // of wmr/command or wmr/controller_state stopped acknowledging), which ends the process.
  bool ServeSamples() {
    ServeRequests();
    msg::SensorSample sample;
    while (sensor_.Take(sample)) {
      RobotController* r = RobotOf(sample.robot_id());
      if (r == nullptr) continue;
      const model::Measurement m = codec::ToMeasurement(sample);
      // The cycle boundary: changes due at this sample take effect before its update, never
      // inside one.
      outcomes_.clear();
      if (r->schedule.DueBefore(m.seq, outcomes_)) {
        r->controller = SlidingModeController(r->schedule.params(), r->robot);
      }
      for (const ChangeOutcome& outcome : outcomes_) Answer(*r, outcome, m.t_s);
      const ControllerOutput out = r->controller.Update(m, r->memory);
      r->last_updated = m.seq;
      if (out.status != Status::kOk) {
        ++r->invalid;
        const auto now = std::chrono::steady_clock::now();
        if (now - last_warning_ > std::chrono::seconds(1)) {
          last_warning_ = now;
          WMR_LOG_WARN("%ssensor sample %llu is not finite: answering with the safe command",
                       Who(*r).c_str(), static_cast<unsigned long long>(m.seq));
        }
      }
      const bool state_ok = state_.Write(ToStateMsg(out, m, r->robot_id));
      const bool command_ok = command_.Write(
          codec::ToCommandMsg(out.command, r->robot_id, m.seq, dds::MonotonicNowNs()));
      ++r->cycles;
      if (!state_ok || !command_ok) {
        write_failures_.fetch_add(1);
        if (o_.qos == dds::QosVariant::kLockstep) {
          exit_reason_ =
              Who(*r) + "a reader of " + (command_ok ? "wmr/controller_state" : "wmr/command") +
              " stopped acknowledging (write refused at sample " + std::to_string(m.seq) + ")";
          WMR_LOG_ERROR("lockstep: %s", exit_reason_.c_str());
          return false;
        }
      }
    }
    return true;
  }

  // "" (one robot) or "robot-<id>: " before a log line.
  std::string Who(const RobotController& r) const {
    return instances_ ? "robot-" + std::to_string(r.robot_id) + ": " : "";
  }

  // Takes every parameter request there is: refused ones are answered at once, valid ones are
  // answered "scheduled" and held by the schedule until their sample.
  void ServeRequests() {
    msg::ParameterRequest request;
    while (requests_.Take(request)) {
      if (request.process().to_string() != kProcessName) continue;
      RobotController* r = RobotOf(request.robot_id());
      if (r == nullptr) continue;
      Answer(*r, r->schedule.Submit(codec::ToParameterChange(request), r->last_updated), 0.0);
    }
  }

  void Answer(RobotController& r, const ChangeOutcome& outcome, double t_s) {
    const char* what = outcome.state == ChangeState::kApplied     ? "applied"
                       : outcome.state == ChangeState::kScheduled ? "scheduled"
                                                                  : "rejected";
    (outcome.state == ChangeState::kRejected ? r.changes_rejected : r.changes_applied) +=
        outcome.state == ChangeState::kScheduled ? 0 : 1;
    if (outcome.state == ChangeState::kRejected) {
      WMR_LOG_WARN("%sparameter request %llu rejected (%s): %s", Who(r).c_str(),
                   static_cast<unsigned long long>(outcome.request_id),
                   ProblemName(outcome.verdict.problem), outcome.verdict.message.c_str());
    } else {
      WMR_LOG_INFO("%sparameter request %llu %s at seq %llu", Who(r).c_str(),
                   static_cast<unsigned long long>(outcome.request_id), what,
                   static_cast<unsigned long long>(outcome.seq));
    }
    if (!answers_.Write(codec::ToParameterAnswerMsg(outcome, r.robot_id, kProcessName, t_s,
                                                    dds::MonotonicNowNs()))) {
      WMR_LOG_WARN("could not write the answer to parameter request %llu",
                   static_cast<unsigned long long>(outcome.request_id));
    }
  }

  void PublishHealthAll(msg::ProcessState state, const std::string& message) {
    for (auto& r : robots_) PublishHealth(*r, state, message);
  }
  void PublishHealth(RobotController& r, msg::ProcessState state, const std::string& message) {
    codec::HealthFigures f;
    f.cycles = r.cycles;
    f.deadline_misses = deadline_misses_.load();
    f.liveliness_lost = sensor_.get() != nullptr ? sensor_.status().counts().writers_lost : 0;
    r.health.Publish(state, f, message);
  }

  nlohmann::json Stats(const RobotController& r, int rc) const {
    const bool have_sensor = sensor_.get() != nullptr;
    nlohmann::json j = {
        {"process", "wmr-controller"},
        {"law", LawName(r.scenario.controller.law)},
        {"cycles", r.cycles},
        {"invalid_measurements", r.invalid},
        {"write_failures", write_failures_.load()},
        {"parameter_changes_applied", r.changes_applied},
        {"parameter_changes_rejected", r.changes_rejected},
        {"cpu_s", app::ProcessCpuSeconds().total()},
        {"deadline_misses", deadline_misses_.load()},
        {"liveliness_lost", have_sensor ? sensor_.status().counts().writers_lost : 0},
        {"exit_code", rc},
        {"exit_reason", exit_reason_}};
    if (instances_) {
      // The process is shared: cpu_s, write failures and the DDS counts are its own.
      j["fleet_mode"] = "instances";
      j["robot_id"] = r.robot_id;
    }
    return j;
  }

  int Finish(int rc) {
    PublishHealthAll(rc == 0 ? msg::STOPPING : msg::FAULT, exit_reason_);
    std::uint64_t cycles = 0, invalid = 0;
    for (const auto& r : robots_) {
      cycles += r->cycles;
      invalid += r->invalid;
    }
    WMR_LOG_INFO("%s after %llu updates (%llu invalid samples)", exit_reason_.c_str(),
                 static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(invalid));
    for (const auto& r : robots_) {
      if (!r->stats_file.empty()) std::ofstream(r->stats_file) << Stats(*r, rc).dump(2) << "\n";
    }
    if (instances_ && !o_.stats_file.empty()) {
      nlohmann::json robots = nlohmann::json::array();
      for (const auto& r : robots_) robots.push_back(r->robot_id);
      const bool have_sensor = sensor_.get() != nullptr;
      nlohmann::json j = {
          {"process", "wmr-controller"},
          {"fleet_mode", "instances"},
          {"robots", robots},
          {"cycles", cycles},
          {"invalid_measurements", invalid},
          {"write_failures", write_failures_.load()},
          {"cpu_s", app::ProcessCpuSeconds().total()},
          {"deadline_misses", deadline_misses_.load()},
          {"liveliness_lost", have_sensor ? sensor_.status().counts().writers_lost : 0},
          {"exit_code", rc},
          {"exit_reason", exit_reason_}};
      std::ofstream(o_.stats_file) << j.dump(2) << "\n";
    }
    return rc;
  }

  const ControllerNodeOptions& o_;
  app::StopSignal& stop_;
  const bool instances_;
  dds::ParticipantFactory factory_;
  dds::Node node_;
  dds::Writer<msg::Command> command_;
  dds::Writer<msg::ControllerState> state_;
  dds::Writer<msg::Health> health_writer_;  // instances only
  std::vector<std::unique_ptr<RobotController>> robots_;
  std::vector<RobotController*> by_id_;  // instances: robot_id -> its controller (or null)
  dds::Reader<msg::SensorSample> sensor_;
  dds::Writer<msg::ParameterAnswer> answers_;
  dds::Reader<msg::ParameterRequest> requests_;

  std::mutex wake_mutex_;  // guards woken_; the listener may run on several Fast DDS threads
  std::condition_variable wake_cv_;
  bool woken_{false};
  std::vector<ChangeOutcome> outcomes_;
  std::atomic<std::uint64_t> write_failures_{0};
  std::atomic<std::uint64_t> deadline_misses_{0};  // requested, on wmr/sensor, while matched
  std::atomic<std::int32_t> sensor_matched_{0};
  std::chrono::steady_clock::time_point last_warning_{};
  std::string exit_reason_;
};

}  // namespace

int RunControllerNode(const ControllerNodeOptions& options, app::StopSignal& stop) {
  ControllerNode node(options, stop);
  return node.Run();
}

}  // namespace wmr::control
