#include "plant_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "wmr/app/child_process.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/process_cpu.hpp"
#include "wmr/codec/codec.hpp"
#include "wmr/dds/health_reporter.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/dds/writer_id.hpp"
#include "wmr/gate/gate_json.hpp"
#include "wmr/loop/cycle.hpp"
#include "wmr/loop/lockstep.hpp"
#include "wmr/loop/pacer.hpp"
#include "wmr/loop/periodic_executor.hpp"
#include "wmr/metrics/latency_histogram.hpp"
#include "wmr/plant/truth_codec.hpp"

namespace wmr::plant {
namespace {

using std::chrono::duration;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr std::uint64_t kNoCommand = std::numeric_limits<std::uint64_t>::max();

// Counters that end up in the stats file and on wmr/health.
struct PlantCounters {
  std::uint64_t cycles{0};
  std::uint64_t late_commands{0};
  // Real time: cycles integrated for slots this process slept through (a host stall): no sample
  // of theirs was published, so no controller could answer them; the held command is applied and
  // they count neither as late nor towards the command timeout.
  std::uint64_t slept_cycles{0};
  std::uint64_t rejected_commands{0};
  std::uint64_t safe_state_entries{0};
  std::uint64_t safe_state_cycles{0};
  std::uint64_t cycles_before_first_command{0};
  std::uint64_t write_failures{0};  // samples Fast DDS refused (lockstep: a reader stopped acking)
  std::string exit_reason;
  nlohmann::json safe_state_events = nlohmann::json::array();  // entries and resumptions
};

class PlantNode;

std::string RobotName(std::uint16_t robot_id) { return "robot-" + std::to_string(robot_id); }

// One robot of the plant: its simulator, command gate, counters, safe state, slot state, loop
// latency, health and stats file. The DDS entities are the shell's (PlantNode), shared by every
// robot of the process: each robot is an instance (its robot_id) of the same topics.
class RobotPlant {
 public:
  RobotPlant(PlantNode& shell, const PlantNodeOptions& o, const PlantRobotOptions& r,
             bool instances);

  std::uint16_t robot_id() const { return r_.robot_id; }
  std::uint64_t steps() const { return steps_; }
  bool finished() const { return finished_; }
  void set_finished() { finished_ = true; }
  bool safe() const { return safe_; }
  PlantCounters& counters() { return counters_; }
  const PlantCounters& counters() const { return counters_; }
  const model::Command& command_value() const { return command_value_; }
  std::uint64_t command_seq() const { return command_seq_; }

  void OnWriterGone(const gate::WriterId& id) {
    gate_.OnWriterGone(id);
    if (instances_ && gate_.following() && id == gate_.followed()) followed_lost_ = true;
  }
  void OnWriterRecovered(const gate::WriterId& id) {
    if (instances_ && gate_.following() && id == gate_.followed()) followed_lost_ = false;
  }
  // One command for this robot (or, with one robot, any command of the topic): the gate decides.
  bool Offer(const msg::Command& c, const eprosima::fastdds::dds::SampleInfo& info);

  bool PublishSensor();
  void StepPlant(const model::Command& cmd);
  bool PublishTruth(std::uint64_t cmd_seq);
  bool CommandAnswers(std::uint64_t k) const { return have_command_ && command_seq_ == k; }

  void ReadSlot(bool sample_published);
  void UpdateSlot(std::uint64_t pending_skipped);
  loop::CycleResult WriteSlot();

  void EnterSafeState(const std::string& why);
  void MaybePublishHealth(msg::ProcessState state) {
    if (health_.Due()) PublishHealth(state, "");
  }
  void PublishHealth(msg::ProcessState state, const std::string& message);
  nlohmann::json Stats(int rc, const loop::ExecutorStats& st, double run_wall_s) const;
  void WriteStats(int rc, const loop::ExecutorStats& st, double run_wall_s) const;

 private:
  void OnRefused(const gate::Offered& c, gate::Verdict verdict);
  void OnFollow(const gate::Offered& c);
  bool ControllerAlive() const;
  bool LivelinessStale() const {
    return on_time_run_ >= static_cast<int>(o_.command_timeout_cycles);
  }
  template <typename... Args>
  void WarnThrottled(const char* fmt, Args... args) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_warning_ < std::chrono::seconds(1)) return;
    last_warning_ = now;
    WMR_LOG_WARN(fmt, args...);
  }
  std::uint64_t StaleCommands() const {
    const gate::GateCounters& n = gate_.counters();
    return n.count(gate::Verdict::kOldSample) + n.count(gate::Verdict::kDuplicate);
  }
  std::uint64_t RejectedCommands() const {
    const gate::GateCounters& n = gate_.counters();
    return counters_.rejected_commands + n.count(gate::Verdict::kNotFinite) +
           n.count(gate::Verdict::kUnknownMode) + n.count(gate::Verdict::kOutOfRange);
  }

  PlantNode& n_;
  const PlantNodeOptions& o_;
  const PlantRobotOptions& r_;
  // Instances: the robot's controller is alive while the writer its gate follows was not
  // reported gone since it was followed (or came back); one robot: the reader's counts.
  const bool instances_;
  const std::string who_;  // "" (one robot) or "robot-<id>: " before each log line
  const double period_s_;
  const std::uint64_t steps_;
  PlantSimulator sim_;
  gate::CommandGate gate_;
  dds::HealthReporter health_;
  bool followed_lost_{false};
  bool finished_{false};
  std::uint64_t newest_sample_{0};  // the last wmr/sensor seq written
  bool have_sample_{false};
  bool have_command_{false};
  std::uint64_t command_seq_{0};
  model::Command command_value_;
  static constexpr std::uint64_t kStampRing = 64;
  std::int64_t sensor_written_rt_ns_[kStampRing]{};
  metrics::LatencyHistogram loop_latency_;  // fixed memory, no allocation in the loop
  int late_run_{0};
  int on_time_run_{0};                // fresh commands in a row (reset by a late one)
  std::uint64_t forgiven_losses_{0};  // liveliness losses answered by fresh commands since
  int slept_run_{0};  // slots in a row slept through (no sample published), up to this one
  std::optional<std::uint64_t> last_fresh_;  // the last sample whose command came on time
  std::uint64_t slept_at_last_fresh_ = 0;    // counters_.slept_cycles at that sample
  bool safe_{false};
  PlantCounters counters_;
  // The sample being stepped, between StepPlant and PublishTruth.
  GroundTruth step_truth_{};
  StepReport step_report_{};
  // The real-time slot in progress, between ReadSlot, UpdateSlot and WriteSlot.
  std::uint64_t slot_k_{0};
  bool slot_on_time_{false};
  bool slot_use_command_{false};
  std::chrono::steady_clock::time_point last_warning_{};
};

// The process: one participant and its writers and reader, shared by every robot it serves
// (one, or several as instances: PlantNodeOptions::robots), and the loops over them.
class PlantNode {
 public:
  PlantNode(const PlantNodeOptions& o, app::StopSignal& stop)
      : o_(o),
        stop_(stop),
        instances_(!o.robots.empty()),
        single_{o.scenario, o.robot_id, o.stats_file, o.gate},
        factory_(o.dds,
                 [](std::string_view line) {
                   WMR_LOG_INFO("%.*s", static_cast<int>(line.size()), line.data());
                 }),
        node_(factory_) {
    const dds::QosVariant v =
        o.pacing == Pacing::kLockstep ? dds::QosVariant::kLockstep : dds::QosVariant::kDefault;
    auto on_event = [](const dds::EndpointEvent& e) {
      if (e.kind == dds::EndpointEventKind::kIncompatibleQos) {
        WMR_LOG_WARN("%.*s: a remote endpoint has incompatible QoS (check the profiles file)",
                     static_cast<int>(e.topic.size()), e.topic.data());
      }
    };
    on_event_ = on_event;
    sensor_ = node_.CreateWriter<msg::SensorSample>(v, on_event);
    truth_ = node_.CreateWriter<msg::GroundTruth>(v, on_event);
    // One robot: its own HealthReporter creates the wmr/health writer (as it always has);
    // instances: one writer, each robot publishing its own instance on it.
    if (instances_) {
      health_writer_ = node_.CreateWriter<msg::Health>(dds::QosVariant::kDefault, on_event);
    }
    if (!instances_) {
      robots_.push_back(std::make_unique<RobotPlant>(*this, o, single_, false));
    }
    for (const PlantRobotOptions& r : o.robots) {
      robots_.push_back(std::make_unique<RobotPlant>(*this, o, r, true));
    }
    period_s_ =
        instances_ ? o.robots.front().scenario.control_period_s : o.scenario.control_period_s;
    for (const auto& r : robots_) steps_ = std::max(steps_, r->steps());
    // The command gate hears of writers that went away (liveliness lost, unmatched).
    command_ = node_.CreateReader<msg::Command>(v, [this, on_event](const dds::EndpointEvent& e) {
      on_event(e);
      gone_writers_.Watch(e);
      if (instances_) recovered_writers_.Watch(e);
    });
    gone_buffer_.reserve(dds::GoneWriters::kMax);
    if (instances_) {
      by_id_.assign(65536, nullptr);
      for (const auto& r : robots_) {
        if (by_id_[r->robot_id()] != nullptr) {
          throw std::runtime_error("robot " + std::to_string(r->robot_id()) + " named twice");
        }
        by_id_[r->robot_id()] = r.get();
      }
    }
  }

  // Shared with the robots.
  dds::Writer<msg::SensorSample>& sensor() { return sensor_; }
  dds::Writer<msg::GroundTruth>& truth() { return truth_; }
  dds::Reader<msg::Command>& command() { return command_; }
  dds::Writer<msg::Health>& health_writer() { return health_writer_; }
  dds::Node& node() { return node_; }
  const dds::EndpointCallback& on_event() const { return on_event_; }
  loop::ExecutorStats executor_stats() const {
    return executor_ != nullptr ? executor_->stats() : executor_stats_;
  }

  int Run() {
    for (auto& r : robots_) r->PublishHealth(msg::STARTING, "waiting for the controller");
    const int peers = WaitForPeers();
    if (peers != kExitOk) return Finish(peers);
    if (instances_) {
      WMR_LOG_INFO("controller matched; running %zu robots, up to %llu cycles of %.0f ms (%s)",
                   robots_.size(), static_cast<unsigned long long>(steps_), period_s_ * 1e3,
                   o_.pacing == Pacing::kLockstep ? "lockstep" : "real time");
    } else {
      WMR_LOG_INFO("controller matched; running %llu cycles of %.0f ms (%s)",
                   static_cast<unsigned long long>(steps_), period_s_ * 1e3,
                   o_.pacing == Pacing::kLockstep ? "lockstep" : "real time");
    }
    for (auto& r : robots_) r->PublishHealth(msg::RUNNING, "");
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = o_.pacing == Pacing::kLockstep ? RunLockstep() : RunRealTime();
    run_wall_s_ = duration<double>(std::chrono::steady_clock::now() - t0).count();
    return Finish(rc);
  }

  // Takes every command that arrived and offers each to its robot's gate (services/gate): with
  // one robot every command is offered to it (another robot's is refused as wrong_robot); with
  // instances a command goes to its robot_id's gate only, and one for a robot not served here
  // is counted (commands_for_other_robots). Writers gone (and, with instances, back) go to every
  // robot. Returns false if none was accepted.
  bool DrainCommands() {
    gone_writers_.Take(gone_buffer_);
    for (const gate::WriterId& id : gone_buffer_) {
      for (auto& r : robots_) r->OnWriterGone(id);
    }
    if (instances_) {
      recovered_writers_.Take(gone_buffer_);
      for (const gate::WriterId& id : gone_buffer_) {
        for (auto& r : robots_) r->OnWriterRecovered(id);
      }
    }
    bool got = false;
    msg::Command c;
    eprosima::fastdds::dds::SampleInfo info;
    while (command_.Take(c, &info)) {
      RobotPlant* robot = instances_ ? by_id_[c.robot_id()] : robots_.front().get();
      if (robot == nullptr) {
        ++commands_for_other_robots_;
        continue;
      }
      got = robot->Offer(c, info) || got;
    }
    return got;
  }

 private:
  int WaitForPeers() {
    const auto deadline =
        std::chrono::steady_clock::now() +
        std::chrono::duration_cast<nanoseconds>(duration<double>(o_.startup_timeout_s));
    while (!stop_.requested()) {
      const bool sensor_ok = sensor_.status().matched() >= o_.min_sensor_readers;
      const bool command_ok = command_.status().matched() >= 1;
      const bool truth_ok = truth_.status().matched() >= o_.min_truth_readers;
      if (sensor_ok && command_ok && truth_ok) return kExitOk;
      if (std::chrono::steady_clock::now() > deadline) {
        std::string missing;
        if (!sensor_ok) missing += " wmr/sensor has too few readers;";
        if (!command_ok) missing += " wmr/command has no writer;";
        if (!truth_ok) missing += " wmr/ground_truth has too few readers;";
        WMR_LOG_ERROR(
            "no controller after %.1f s:%s is a controller running on the same domain "
            "and profiles?",
            o_.startup_timeout_s, missing.c_str());
        SetExitReason("peer missing:" + missing);
        return kExitPeerMissing;
      }
      stop_.WaitFor(milliseconds(20));
    }
    SetExitReason("stopped by signal before start");
    return kExitOk;
  }

  // Every robot's exit reason that is not set yet.
  void SetExitReason(const std::string& why) {
    if (exit_reason_.empty()) exit_reason_ = why;
    for (auto& r : robots_) {
      if (r->counters().exit_reason.empty()) r->counters().exit_reason = why;
    }
  }

  bool AllAnswer(std::uint64_t k) const {
    for (const auto& r : robots_) {
      if (!r->finished() && !r->CommandAnswers(k)) return false;
    }
    return true;
  }

  // Lockstep, one cycle k in the skeleton's vocabulary (sample 0 is published before the loop):
  // Read waits for the command answering sample k of every robot still running
  // (LockstepWaiter, reply_timeout_s); Update integrates each over the period; Write publishes
  // each robot's ground truth k, the health when due, and sample k + 1 of each robot that has
  // one (a robot whose scenario is shorter is done after its last sample; the others go on).
  // With one robot the DDS calls are those of the plain loop: sensor k, wait, truth k, health.
  class LockstepCycle final : public loop::CycleComponent {
   public:
    LockstepCycle(PlantNode& n, loop::LockstepWaiter& waiter) : n_(n), waiter_(waiter) {}

    loop::CycleResult Read(const loop::CycleInfo& info) override {
      const std::uint64_t k = info.cycle;
      const loop::AnswerStatus status = waiter_.Await(k);
      if (status == loop::AnswerStatus::kAnswered) return loop::CycleResult::kContinue;
      if (status == loop::AnswerStatus::kStopped) {
        // As the plain loop reported it: at the top of the next sample, or done after the last.
        for (auto& r : n_.robots_) {
          if (r->finished()) continue;
          r->counters().exit_reason =
              k < r->steps() ? "stopped by signal at sample " + std::to_string(k + 1) : "done";
        }
        n_.exit_reason_ = n_.robots_.front()->counters().exit_reason;
        return loop::CycleResult::kStop;
      }
      const bool gone = n_.command_.status().matched() == 0;  // lockstep has no liveliness QoS
      const std::string why = gone ? "controller lost" : "controller stopped answering";
      std::string silent;
      for (auto& r : n_.robots_) {
        if (r->finished() || r->CommandAnswers(k)) continue;
        r->EnterSafeState("no command for sample " + std::to_string(k) + " within " +
                          std::to_string(n_.o_.reply_timeout_s) + " s");
        r->counters().exit_reason = why;
        silent += (silent.empty() ? "" : ", ") + RobotName(r->robot_id());
      }
      if (n_.instances_) {
        n_.SetExitReason("stopped: the controller of " + silent + " stopped answering");
        WMR_LOG_ERROR("lockstep: %s at sample %llu (%s); the run cannot go on", why.c_str(),
                      static_cast<unsigned long long>(k), silent.c_str());
      } else {
        WMR_LOG_ERROR("lockstep: %s at sample %llu; the run cannot go on", why.c_str(),
                      static_cast<unsigned long long>(k));
      }
      n_.exit_reason_ = why;
      rc = kExitPeerLost;
      return loop::CycleResult::kStop;
    }

    loop::CycleResult Update(const loop::CycleInfo&) override {
      for (auto& r : n_.robots_) {
        if (!r->finished()) r->StepPlant(r->command_value());
      }
      return loop::CycleResult::kContinue;
    }

    loop::CycleResult Write(const loop::CycleInfo& info) override {
      const std::uint64_t k = info.cycle;
      for (auto& r : n_.robots_) {
        if (r->finished()) continue;
        if (!r->PublishTruth(r->command_seq())) {
          rc = n_.WriteFailed(*r, "wmr/ground_truth", k);
          return loop::CycleResult::kStop;
        }
      }
      bool running = false;
      for (auto& r : n_.robots_) {
        if (r->finished()) continue;
        r->MaybePublishHealth(msg::RUNNING);
        if (k >= r->steps()) {
          r->counters().exit_reason = "done";
          r->set_finished();
          if (n_.instances_) r->PublishHealth(msg::STOPPING, "done");
        } else {
          running = true;
        }
      }
      if (!running) {
        n_.exit_reason_ = "done";
        return loop::CycleResult::kStop;
      }
      return n_.StartSample(k + 1, &rc) ? loop::CycleResult::kContinue : loop::CycleResult::kStop;
    }

    int rc = kExitOk;

   private:
    PlantNode& n_;
    loop::LockstepWaiter& waiter_;
  };

  // Lockstep: the stop check and sensor sample k of every robot still running that open cycle
  // k. False (and *rc) when the run ends here.
  bool StartSample(std::uint64_t k, int* rc) {
    if (stop_.requested()) {
      SetExitReason("stopped by signal at sample " + std::to_string(k));
      *rc = kExitOk;
      return false;
    }
    for (auto& r : robots_) {
      if (r->finished()) continue;
      if (!r->PublishSensor()) {
        *rc = WriteFailed(*r, "wmr/sensor", k);
        return false;
      }
    }
    return true;
  }

  int RunLockstep() {
    // The executor's grid is virtual time (one period per cycle, nothing skipped: the robot's
    // time is k * period however long the round trips take); the reply timeout is wall time.
    loop::WallClockPacer wall;
    loop::LockstepOptions lo;
    lo.reply_timeout =
        std::chrono::duration_cast<nanoseconds>(duration<double>(o_.reply_timeout_s));
    lo.wait_slice = milliseconds(50);  // a stop request is seen within 50 ms
    lo.stop_requested = [this] { return stop_.requested(); };
    loop::LockstepWaiter waiter(
        wall,
        [this](std::uint64_t k, nanoseconds up_to) {
          if (AllAnswer(k)) return true;
          command_.WaitForData(up_to);
          DrainCommands();
          return AllAnswer(k);
        },
        std::move(lo));
    loop::AsFastAsPossiblePacer virtual_time;
    loop::ExecutorOptions eo;
    eo.period = std::chrono::duration_cast<nanoseconds>(duration<double>(period_s_));
    eo.lateness_window = 1;  // always 0 on virtual time
    loop::PeriodicExecutor executor(virtual_time, eo);

    LockstepCycle cycle(*this, waiter);
    if (!StartSample(0, &cycle.rc)) return cycle.rc;
    loop::RunCycles(executor, cycle);
    return cycle.rc;
  }

  // A lockstep write refused by Fast DDS: some reader (the controller, the recorder, the
  // launcher) stopped acknowledging for the writer's max_blocking_time. Nothing is dropped
  // silently: the run stops here, in the safe state, and says which topic.
  int WriteFailed(RobotPlant& robot, const char* topic, std::uint64_t k) {
    robot.EnterSafeState(std::string(topic) + " write refused at sample " + std::to_string(k));
    robot.counters().exit_reason = std::string("a reader of ") + topic +
                                   " stopped acknowledging (write refused after max_blocking_time)";
    exit_reason_ = robot.counters().exit_reason;
    SetExitReason("stopped: " + RobotName(robot.robot_id()) + ": " + exit_reason_);
    WMR_LOG_ERROR("lockstep: %s at sample %llu; the run cannot go on without losing samples",
                  exit_reason_.c_str(), static_cast<unsigned long long>(k));
    return kExitPeerLost;
  }

  // Real time, one cycle in the skeleton's vocabulary: Read takes the newest commands and
  // classifies each robot's (on time, late, none yet) for the sample published last cycle;
  // Update decides each robot's safe state and integrates one period; Write publishes the ground
  // truths, then catches up the slots a host stall skipped (each read, updated and written in
  // turn: the robot's time goes on with the command held, but no sample of theirs went out, so
  // they are slept_cycles and do not count towards the command timeout; past stall_hold_cycles
  // of them the robot is in its safe state for the rest of the stall), then publishes the next
  // samples and the health. A robot whose scenario is done stops; the loop runs while one is left.
  class RealTimeCycle final : public loop::CycleComponent {
   public:
    explicit RealTimeCycle(PlantNode& n) : n_(n) {}

    loop::CycleResult Read(const loop::CycleInfo& info) override {
      n_.pending_skipped_ = info.skipped;
      n_.ReadSlots(/*sample_published=*/true);
      return loop::CycleResult::kContinue;
    }
    loop::CycleResult Update(const loop::CycleInfo&) override {
      n_.UpdateSlots();
      return loop::CycleResult::kContinue;
    }
    loop::CycleResult Write(const loop::CycleInfo& info) override {
      if (n_.WriteSlots() == loop::CycleResult::kStop) return loop::CycleResult::kStop;
      n_.pending_skipped_ = 0;  // from here on the slept slots count themselves (slept_run_)
      for (std::uint64_t j = 0; j < info.skipped; ++j) {
        n_.ReadSlots(/*sample_published=*/false);
        n_.UpdateSlots();
        if (n_.WriteSlots() == loop::CycleResult::kStop) return loop::CycleResult::kStop;
      }
      for (auto& r : n_.robots_) {
        if (r->finished()) continue;
        r->PublishSensor();
        r->MaybePublishHealth(r->safe() ? msg::SAFE_STATE : msg::RUNNING);
      }
      return loop::CycleResult::kContinue;
    }

   private:
    PlantNode& n_;
  };

  void ReadSlots(bool sample_published) {
    DrainCommands();
    for (auto& r : robots_) {
      if (!r->finished()) r->ReadSlot(sample_published);
    }
  }
  void UpdateSlots() {
    for (auto& r : robots_) {
      if (!r->finished()) r->UpdateSlot(pending_skipped_);
    }
  }
  // kStop once every robot is done.
  loop::CycleResult WriteSlots() {
    bool running = false;
    for (auto& r : robots_) {
      if (r->finished()) continue;
      if (r->WriteSlot() == loop::CycleResult::kStop) {
        r->set_finished();
        if (instances_) r->PublishHealth(msg::STOPPING, "done");
      } else {
        running = true;
      }
    }
    if (running) return loop::CycleResult::kContinue;
    exit_reason_ = "done";
    return loop::CycleResult::kStop;
  }

  int RunRealTime() {
    loop::WallClockPacer pacer;
    loop::ExecutorOptions eo;
    eo.period = std::chrono::duration_cast<nanoseconds>(duration<double>(period_s_));
    eo.minimal_timer_slack = true;
    eo.on_warning = [](const loop::LoopWarning& w) {
      WMR_LOG_WARN("%s", loop::Describe(w).c_str());
    };
    loop::PeriodicExecutor executor(pacer, eo);
    executor_ = &executor;
    stop_.OnStop([&executor] { executor.RequestStop(); });

    for (auto& r : robots_) r->PublishSensor();  // sample 0; the first cycle expects its answer
    RealTimeCycle cycle(*this);
    loop::RunCycles(executor, cycle);
    stop_.OnStop({});
    const loop::ExecutorStats st = executor.stats();
    executor_stats_ = st;
    executor_ = nullptr;
    SetExitReason(stop_.requested() ? "stopped by signal" : "done");
    return kExitOk;
  }

  int Finish(int rc) {
    for (auto& r : robots_) {
      // With instances, a robot that finished said STOPPING already.
      if (instances_ && r->finished() && rc == kExitOk) continue;
      r->PublishHealth(rc == kExitOk ? msg::STOPPING : msg::FAULT, r->counters().exit_reason);
    }
    for (const auto& r : robots_) {
      const PlantCounters& c = r->counters();
      WMR_LOG_INFO("%s%s after %llu cycles: %llu late commands, %llu safe-state entries",
                   instances_ ? (RobotName(r->robot_id()) + ": ").c_str() : "",
                   c.exit_reason.c_str(), static_cast<unsigned long long>(c.cycles),
                   static_cast<unsigned long long>(c.late_commands),
                   static_cast<unsigned long long>(c.safe_state_entries));
    }
    for (const auto& r : robots_) r->WriteStats(rc, executor_stats_, run_wall_s_);
    if (instances_ && !o_.stats_file.empty()) WriteProcessStats(rc);
    // Let reliable samples (the last ground truth, the final health) reach their readers, within
    // a bound: a reader that died must not keep this process alive.
    const dds::QuiesceReport q = node_.Quiesce(app::StopAckWait(std::chrono::milliseconds(1000)));
    for (const dds::QuiesceReport::Wait& w : q.waits) {
      if (!w.acknowledged) {
        WMR_LOG_WARN("%s: not every reader acknowledged the last samples (waited %.0f ms)",
                     w.topic.c_str(), w.waited_ms);
      } else {
        WMR_LOG_DEBUG("%s: acknowledged by every reader after %.1f ms", w.topic.c_str(),
                      w.waited_ms);
      }
    }
    return rc;
  }

  // Instances: the process's own file (--stats-file): what the robots share and their sums; each
  // robot's counters are in its own file (PlantRobotOptions::stats_file).
  void WriteProcessStats(int rc) const {
    const loop::ExecutorStats& st = executor_stats_;
    const dds::EndpointCounts cc = command_.status().counts();
    nlohmann::json robots = nlohmann::json::array();
    std::uint64_t cycles = 0, late = 0, entries = 0, slept = 0;
    for (const auto& r : robots_) {
      robots.push_back(r->robot_id());
      cycles += r->counters().cycles;
      late += r->counters().late_commands;
      entries += r->counters().safe_state_entries;
      slept += r->counters().slept_cycles;
    }
    nlohmann::json j = {
        {"process", "wmr-plant"},
        {"pacing", o_.pacing == Pacing::kLockstep ? "lockstep" : "realtime"},
        {"fleet_mode", "instances"},
        {"robots", robots},
        {"cycles", cycles},
        {"late_commands", late},
        {"slept_cycles", slept},
        {"safe_state_entries", entries},
        {"commands_for_other_robots", commands_for_other_robots_},
        {"deadline_misses", cc.deadline_missed + sensor_.status().deadline_missed()},
        {"overruns", st.overruns},
        {"skipped_slots", st.skipped},
        {"liveliness_lost", cc.writers_lost},
        {"command_writers_matched_total", cc.matches_total},
        {"dds_participants", dds::ToJson<nlohmann::json>(node_.participants())},
        {"jitter_p50_us", static_cast<double>(st.lateness.p50.count()) / 1e3},
        {"jitter_p99_us", static_cast<double>(st.lateness.p99.count()) / 1e3},
        {"jitter_max_us", static_cast<double>(st.lateness.max_total.count()) / 1e3},
        {"run_wall_s", run_wall_s_},
        {"cpu_s", app::ProcessCpuSeconds().total()},
        {"exit_code", rc},
        {"exit_reason", exit_reason_}};
    std::ofstream(o_.stats_file) << j.dump(2) << "\n";
  }

  const PlantNodeOptions& o_;
  app::StopSignal& stop_;
  const bool instances_;
  const PlantRobotOptions single_;  // the one robot when not instances
  double period_s_{0.0};
  std::uint64_t steps_{0};  // the longest robot's
  // Before the node: its reader's listener fills them from Fast DDS's thread.
  dds::GoneWriters gone_writers_;
  dds::RecoveredWriters recovered_writers_;
  std::vector<gate::WriterId> gone_buffer_;
  dds::ParticipantFactory factory_;
  dds::Node node_;
  dds::EndpointCallback on_event_;
  dds::Writer<msg::SensorSample> sensor_;
  dds::Writer<msg::GroundTruth> truth_;
  dds::Writer<msg::Health> health_writer_;  // instances only
  std::vector<std::unique_ptr<RobotPlant>> robots_;
  std::vector<RobotPlant*> by_id_;  // instances: robot_id -> its plant (or null)
  dds::Reader<msg::Command> command_;
  std::uint64_t commands_for_other_robots_{0};
  std::uint64_t pending_skipped_{0};  // real time: slots the current cycle's wake-up skipped
  double run_wall_s_{0.0};            // wall time of the cycles, start-up and discovery excluded
  std::string exit_reason_;
  loop::PeriodicExecutor* executor_{nullptr};
  loop::ExecutorStats executor_stats_{};
};

RobotPlant::RobotPlant(PlantNode& shell, const PlantNodeOptions& o, const PlantRobotOptions& r,
                       bool instances)
    : n_(shell),
      o_(o),
      r_(r),
      instances_(instances),
      who_(instances ? RobotName(r.robot_id) + ": " : ""),
      period_s_(r.scenario.control_period_s),
      steps_(r.scenario.Steps()),
      sim_(r.scenario.plant),
      gate_(r.gate),
      health_(instances ? dds::HealthReporter(shell.health_writer(), "wmr-plant", r.robot_id,
                                              std::chrono::seconds(1))
                        : dds::HealthReporter(shell.node(), "wmr-plant", r.robot_id,
                                              std::chrono::seconds(1), dds::QosVariant::kDefault,
                                              shell.on_event())) {}

bool RobotPlant::Offer(const msg::Command& c, const eprosima::fastdds::dds::SampleInfo& info) {
  const gate::Offered offered = dds::OfferedOf(c, info);
  const gate::Verdict verdict = gate_.Offer(offered, newest_sample_, have_sample_);
  if (verdict != gate::Verdict::kAccepted) {
    OnRefused(offered, verdict);
    return false;
  }
  if (gate_.switched() || gate_.followed_first()) OnFollow(offered);
  if (c.seq() + kStampRing > newest_sample_) {
    loop_latency_.Add(info.reception_timestamp.to_ns() -
                      sensor_written_rt_ns_[c.seq() % kStampRing]);
  }
  command_seq_ = c.seq();
  command_value_ = offered.command;
  have_command_ = true;
  return true;
}

void RobotPlant::OnRefused(const gate::Offered& c, gate::Verdict verdict) {
  // Another robot's command is a fleet's ordinary traffic on the shared topic: counted only.
  if (verdict == gate::Verdict::kWrongRobot) return;
  WarnThrottled("%srefused a command (%s): seq %llu from writer %s (newest sample %llu)",
                who_.c_str(), gate::Name(verdict), static_cast<unsigned long long>(c.seq),
                gate::ToString(c.writer).c_str(), static_cast<unsigned long long>(newest_sample_));
  if (gate_.wants_safe_state() && o_.pacing == Pacing::kRealTime) {
    EnterSafeState(std::string("invalid command from the controller (") + gate::Name(verdict) +
                   ")");
  }
}

// The first writer followed, or a switch to another (the followed one went silent).
void RobotPlant::OnFollow(const gate::Offered& c) {
  followed_lost_ = false;  // a writer followed now is alive: its command just arrived
  WMR_LOG_INFO("%s%s wmr/command writer %s at sample %llu", who_.c_str(),
               gate_.followed_first() ? "following" : "switched to",
               gate::ToString(c.writer).c_str(), static_cast<unsigned long long>(c.seq));
}

// False when Fast DDS refused the sample: in lockstep (KEEP_ALL, flow-controlled) that means a
// reader left max_blocking_time of samples unacknowledged, and the run cannot go on losslessly.
bool RobotPlant::PublishSensor() {
  // Fast DDS stamps the command's reception on CLOCK_REALTIME: the loop latency is taken on it.
  sensor_written_rt_ns_[sim_.seq() % kStampRing] = dds::RealtimeNowNs();
  if (n_.sensor().Write(
          codec::ToSensorSample(sim_.Measure(), r_.robot_id, dds::MonotonicNowNs()))) {
    newest_sample_ = sim_.seq();
    have_sample_ = true;
    return true;
  }
  ++counters_.write_failures;
  return false;
}

// Applies `cmd` over one period (or previews it on the last sample); PublishTruth then
// publishes the truth of the sample just stepped.
void RobotPlant::StepPlant(const model::Command& cmd) {
  step_truth_ = sim_.Truth();
  const bool last = step_truth_.seq >= steps_;
  step_report_ = last ? sim_.Preview(cmd, period_s_) : sim_.Advance(cmd, period_s_);
  if (step_report_.command_rejected) ++counters_.rejected_commands;
  if (safe_) ++counters_.safe_state_cycles;
}

bool RobotPlant::PublishTruth(std::uint64_t cmd_seq) {
  const bool written = n_.truth().Write(ToGroundTruthMsg(step_truth_, step_report_, r_.robot_id,
                                                         dds::MonotonicNowNs(), safe_, cmd_seq));
  if (!written) ++counters_.write_failures;
  ++counters_.cycles;
  return written;
}

// One slot of the real-time loop. Read (the commands were drained by the shell): whether the
// newest command answers the sample of this slot (k = sim_.seq()).
void RobotPlant::ReadSlot(bool sample_published) {
  slot_k_ = sim_.seq();
  const std::uint64_t k = slot_k_;
  slot_on_time_ = have_command_ && command_seq_ == k;
  const bool on_time = slot_on_time_;
  if (!sample_published) {
    ++counters_.slept_cycles;
    ++slept_run_;
    return;
  }
  slept_run_ = 0;
  if (on_time) {
    late_run_ = 0;
    ++on_time_run_;
    last_fresh_ = k;
    slept_at_last_fresh_ = counters_.slept_cycles;
  } else if (!have_command_) {
    // Start-up: the controller matched but its first answer is not here yet (discovery is
    // not symmetric, so the first samples may not reach it). The wheels are held stopped;
    // this is not a lost controller, so it is counted apart and never enters the safe state.
    if (++counters_.cycles_before_first_command ==
        static_cast<std::uint64_t>(o_.command_timeout_cycles) * 20) {
      WMR_LOG_WARN("%sno command after %llu cycles: wheels held stopped until one arrives",
                   who_.c_str(),
                   static_cast<unsigned long long>(counters_.cycles_before_first_command));
    }
  } else {
    ++counters_.late_commands;
    ++late_run_;
    on_time_run_ = 0;
  }
}

// Update: the safe state (entered after command_timeout_cycles late cycles in a row or on lost
// liveliness, left on the first command on time from a live controller, or after
// command_timeout_cycles of them in a row when Fast DDS never reports its liveliness back) and
// one period of the plant.
void RobotPlant::UpdateSlot(std::uint64_t pending_skipped) {
  const std::uint64_t k = slot_k_;
  const bool on_time = slot_on_time_;
  const bool alive = ControllerAlive();
  const bool was_safe = safe_;  // a slot that enters the safe state does not leave it too
  // This process was stopped (host stall, SIGSTOP): Fast DDS's lease timers, stopped with it,
  // report the controller's liveliness lost on resume. The stall rule judges that stall (its
  // slots are being caught up), not the liveliness: it_fault_plant_stop saw the loss win the
  // race in 1 of 3 runs and enter the safe state for the wrong reason, 25 slots early.
  const bool own_stall = pending_skipped > 0 || slept_run_ > 0;
  if (!safe_ && have_command_ && slept_run_ > o_.stall_hold_cycles) {
    EnterSafeState("the plant slept through " + std::to_string(slept_run_) +
                   " slots (a stall of this process): the held command is integrated for " +
                   std::to_string(o_.stall_hold_cycles) + " of them at most");
  } else if (!safe_ &&
             (late_run_ >= o_.command_timeout_cycles || (have_command_ && !alive && !own_stall))) {
    EnterSafeState(late_run_ >= o_.command_timeout_cycles
                       ? "no fresh command for " + std::to_string(late_run_) + " cycles"
                       : "the controller's liveliness was lost");
  } else if (was_safe && on_time && !alive && LivelinessStale()) {
    // Fresh commands, answering this plant's samples cycle after cycle, are the controller's
    // life: a liveliness loss that Fast DDS never reports back (seen through a Discovery
    // Server, docs/TWO-HOSTS.md) must not hold the robot stopped for good.
    forgiven_losses_ = n_.command().status().counts().writers_lost;
    followed_lost_ = false;
    WMR_LOG_WARN(
        "%sthe controller's liveliness was not reported back, but it answered %d samples "
        "in a row: taken as alive",
        who_.c_str(), on_time_run_);
  }
  if (was_safe && on_time && ControllerAlive()) {
    safe_ = false;
    WMR_LOG_INFO("%scontroller answers again at sample %llu: tracking resumes", who_.c_str(),
                 static_cast<unsigned long long>(k));
    counters_.safe_state_events.push_back({{"event", "resume"},
                                           {"sample", k},
                                           {"t_s", sim_.time_s()},
                                           {"stamp_ns", dds::MonotonicNowNs()}});
    PublishHealth(msg::RUNNING, "tracking resumed");
  }
  // Before the first command, and in the safe state: wheels stopped, torch held.
  slot_use_command_ = have_command_ && !safe_;
  StepPlant(slot_use_command_ ? command_value_ : model::SafeCommand());
}

// Write: the ground truth of the slot; kStop after the last sample.
loop::CycleResult RobotPlant::WriteSlot() {
  PublishTruth(slot_use_command_ ? command_seq_ : kNoCommand);
  if (slot_k_ >= steps_) {
    counters_.exit_reason = "done";
    return loop::CycleResult::kStop;
  }
  return loop::CycleResult::kContinue;
}

// One robot: a matched command writer whose liveliness is not lost: every loss Fast DDS
// reported was followed by a recovery, or by command_timeout_cycles fresh commands in a row
// since (LivelinessStale). Instances: the reader's counts are every robot's controller's (in a
// process-per-robot fleet beside this one, or the one controller of all), so a robot's
// controller is alive while the writer its gate follows was not reported gone since it was
// followed, or came back alive, or answered command_timeout_cycles samples in a row since.
bool RobotPlant::ControllerAlive() const {
  const dds::EndpointCounts c = n_.command().status().counts();
  if (instances_) return c.matched > 0 && !followed_lost_;
  return c.matched > 0 &&
         (c.writers_recovered > c.writers_lost || c.writers_lost <= forgiven_losses_);
}

void RobotPlant::EnterSafeState(const std::string& why) {
  if (safe_) return;
  safe_ = true;
  ++counters_.safe_state_entries;
  counters_.safe_state_events.push_back(
      {{"event", "enter"},
       {"sample", sim_.seq()},
       {"t_s", sim_.time_s()},
       {"stamp_ns", dds::MonotonicNowNs()},
       {"last_fresh_command_sample", last_fresh_ ? nlohmann::json(*last_fresh_) : nullptr},
       // Samples since then that were never published (slots slept through): the lag in the
       // plant's own cycles is sample - last_fresh_command_sample - this.
       {"slept_cycles_since_fresh_command", counters_.slept_cycles - slept_at_last_fresh_},
       {"reason", why}});
  WMR_LOG_WARN("%ssafe state at sample %llu (t = %.2f s): %s; wheels stopped, torch held",
               who_.c_str(), static_cast<unsigned long long>(sim_.seq()), sim_.time_s(),
               why.c_str());
  PublishHealth(msg::SAFE_STATE, "safe state: " + why);
}

void RobotPlant::PublishHealth(msg::ProcessState state, const std::string& message) {
  const loop::ExecutorStats st = n_.executor_stats();
  codec::HealthFigures f;
  f.cycles = counters_.cycles;
  f.deadline_misses =
      n_.command().status().deadline_missed() + n_.sensor().status().deadline_missed();
  f.late_samples = counters_.late_commands;
  f.overruns = st.overruns;
  f.liveliness_lost = n_.command().status().counts().writers_lost;
  f.jitter_p50_us = static_cast<double>(st.lateness.p50.count()) / 1e3;
  f.jitter_max_us = static_cast<double>(st.lateness.max_total.count()) / 1e3;
  health_.Publish(state, f, message);
}

nlohmann::json RobotPlant::Stats(int rc, const loop::ExecutorStats& st, double run_wall_s) const {
  const dds::EndpointCounts cc = n_.command().status().counts();
  nlohmann::json j = {
      {"process", "wmr-plant"},
      {"pacing", o_.pacing == Pacing::kLockstep ? "lockstep" : "realtime"},
      {"cycles", counters_.cycles},
      {"deadline_misses", cc.deadline_missed + n_.sensor().status().deadline_missed()},
      {"late_commands", counters_.late_commands},
      {"slept_cycles", counters_.slept_cycles},
      {"stale_commands", StaleCommands()},
      {"rejected_commands", RejectedCommands()},
      {"command_gate", gate::ToJson(gate_)},
      {"write_failures", counters_.write_failures},
      {"safe_state_entries", counters_.safe_state_entries},
      {"safe_state_cycles", counters_.safe_state_cycles},
      {"cycles_before_first_command", counters_.cycles_before_first_command},
      {"overruns", st.overruns},
      {"skipped_slots", st.skipped},
      {"liveliness_lost", cc.writers_lost},
      {"command_writers_matched_total", cc.matches_total},
      {"dds_participants", dds::ToJson<nlohmann::json>(n_.node().participants())},
      {"jitter_p50_us", static_cast<double>(st.lateness.p50.count()) / 1e3},
      {"jitter_p99_us", static_cast<double>(st.lateness.p99.count()) / 1e3},
      {"jitter_max_us", static_cast<double>(st.lateness.max_total.count()) / 1e3},
      {"loop_latency_us", metrics::LatencyPercentilesUs(loop_latency_)},
      {"run_wall_s", run_wall_s},
      {"cpu_s", app::ProcessCpuSeconds().total()},
      {"safe_state_events", counters_.safe_state_events},
      {"exit_code", rc},
      {"exit_reason", counters_.exit_reason}};
  if (instances_) {
    // The process is shared: cpu_s, overruns, jitter and the DDS counts above are its own.
    j["fleet_mode"] = "instances";
    j["robot_id"] = r_.robot_id;
  }
  return j;
}

void RobotPlant::WriteStats(int rc, const loop::ExecutorStats& st, double run_wall_s) const {
  if (r_.stats_file.empty()) return;
  std::ofstream(r_.stats_file) << Stats(rc, st, run_wall_s).dump(2) << "\n";
}

}  // namespace

int RunPlantNode(const PlantNodeOptions& options, app::StopSignal& stop) {
  PlantNode node(options, stop);
  return node.Run();
}

}  // namespace wmr::plant
