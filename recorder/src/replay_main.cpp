// wmr-replay: republishes a recording on DDS with its original timing, or (--swap-controller)
// feeds its sensor samples to a live controller in lockstep and compares the commands it sends
// with the recorded ones. See recorder/README.md.

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "wmr/app/cli_checks.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/codec/parameter.hpp"
#include "wmr/config/yaml_reader.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/recorder/command_compare.hpp"
#include "wmr/recorder/recording.hpp"
#include "wmr/recorder/topic_filter.hpp"

namespace wmr::recorder {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::duration;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

// The shared table (wmr/app/exit_code.hpp). Before it, wmr-replay's errors were 3, which every
// other process uses for "a peer never appeared": they are 1 now, as a divergent replay.
constexpr int kExitOk = app::ToInt(app::ExitCode::kOk);
constexpr int kExitDivergent = app::ToInt(app::ExitCode::kError);
constexpr int kExitBadInput = app::ToInt(app::ExitCode::kBadInput);
constexpr int kExitError = app::ToInt(app::ExitCode::kError);
constexpr int kExitNoController = app::ToInt(app::ExitCode::kMissingPeer);
// --rate 0 with reliable writers: at most this many samples per writer in flight before waiting
// for the readers' acknowledgments. Below the lockstep writers' KEEP_ALL window of 512, so the
// replay waits here (5 s) rather than in a blocked write (2 s, then the sample is refused).
constexpr std::uint64_t kAckWindow = 500;

struct ReplayOptions {
  std::string file;
  std::uint32_t domain = 0;
  std::string profiles;
  std::string security_dir;  // DDS Security: the PKI (docs/SECURITY.md)
  std::string security_identity = "replay";
  std::string pacing = "lockstep";
  double rate = 1.0;
  bool loop = false;
  double start_s = 0.0;
  double duration_s = 0.0;
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  bool paused = false;
  int wait_readers = 0;
  double startup_timeout_s = 10.0;
  bool allow_incomplete = false;
  bool swap_controller = false;
  bool skip_parameter_changes = false;
  std::string report;
  double reply_timeout_s = 2.0;
  std::uint16_t robot_id = 1;
};

class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual bool Publish(std::span<const std::byte> payload) = 0;
  virtual std::int32_t matched() const = 0;
  // Waits until every matched reliable reader acknowledged everything written (true at once for
  // best effort). Deleting a writer drops what its readers have not acknowledged yet.
  virtual bool WaitForAcknowledgments(std::chrono::milliseconds timeout) = 0;
};

template <class T>
class TypedPublisher final : public Publisher {
 public:
  TypedPublisher(dds::Node& node, dds::QosVariant v) : writer_(node.CreateWriter<T>(v)) {}
  bool Publish(std::span<const std::byte> payload) override {
    return DeserializeCdr(payload, sample_) && writer_.Write(sample_);
  }
  std::int32_t matched() const override { return writer_.status().matched(); }
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) override {
    return dds::WaitForAcknowledgments(writer_.get(), timeout);
  }

 private:
  dds::Writer<T> writer_;
  T sample_;
};

std::unique_ptr<Publisher> MakePublisher(MessageType type, dds::Node& node, dds::QosVariant v) {
  switch (type) {
    case MessageType::kSensorSample:
      return std::make_unique<TypedPublisher<msg::SensorSample>>(node, v);
    case MessageType::kCommand:
      return std::make_unique<TypedPublisher<msg::Command>>(node, v);
    case MessageType::kGroundTruth:
      return std::make_unique<TypedPublisher<msg::GroundTruth>>(node, v);
    case MessageType::kControllerState:
      return std::make_unique<TypedPublisher<msg::ControllerState>>(node, v);
    case MessageType::kHealth:
      return std::make_unique<TypedPublisher<msg::Health>>(node, dds::QosVariant::kDefault);
    case MessageType::kParameterRequest:
      return std::make_unique<TypedPublisher<msg::ParameterRequest>>(node, v);
    case MessageType::kParameterAnswer:
      return std::make_unique<TypedPublisher<msg::ParameterAnswer>>(node, v);
  }
  return nullptr;
}

// Waits for Enter on stdin or SIGUSR1 (blocked in main, taken here with sigtimedwait).
void WaitWhilePaused(app::StopSignal& stop) {
  std::fprintf(stderr, "wmr-replay: paused: press Enter or send SIGUSR1 (kill -USR1 %d)\n",
               static_cast<int>(getpid()));
  sigset_t usr1;
  sigemptyset(&usr1);
  sigaddset(&usr1, SIGUSR1);
  const timespec zero{};
  bool stdin_open = true;
  while (!stop.requested()) {
    if (sigtimedwait(&usr1, nullptr, &zero) == SIGUSR1) return;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (stdin_open && poll(&p, 1, 100) > 0) {
      char buf[256];
      const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
      if (n > 0 && std::find(buf, buf + n, '\n') != buf + n) return;
      if (n <= 0) stdin_open = false;  // EOF: only SIGUSR1 can resume now
    } else if (!stdin_open) {
      stop.WaitFor(milliseconds(100));
    }
  }
}

dds::ParticipantOptions ParticipantOptionsOf(const ReplayOptions& o) {
  dds::ParticipantOptions po;
  po.profiles_file = o.profiles;
  po.domain_id = o.domain;
  po.security_dir = o.security_dir;
  po.security_identity = o.security_identity;
  return po;
}

void LogLine(std::string_view line) {
  WMR_LOG_INFO("%.*s", static_cast<int>(line.size()), line.data());
}

dds::QosVariant VariantOf(const ReplayOptions& o) {
  return o.pacing == "lockstep" ? dds::QosVariant::kLockstep : dds::QosVariant::kDefault;
}

using Publishers = std::map<std::uint16_t, std::unique_ptr<Publisher>>;

// One writer per recorded channel of our types that passes --topics/--exclude, by channel id.
Publishers MakePublishers(const ReplayOptions& o, const LoadedRecording& rec, dds::Node& node) {
  const TopicFilter filter(o.topics, o.exclude);
  Publishers publishers;
  for (const auto& c : rec.recording.channels) {
    const auto type = rec.TypeOf(c.id);
    if (!type || !filter.Accepts(c.topic)) continue;
    publishers[c.id] = MakePublisher(*type, node, VariantOf(o));
  }
  return publishers;
}

// --wait-readers: up to --startup-timeout for that many readers on every topic.
void WaitForReaders(const ReplayOptions& o, const Publishers& publishers, app::StopSignal& stop) {
  const bool ok = dds::WaitUntil(
      [&] {
        return stop.requested() ||
               std::all_of(publishers.begin(), publishers.end(),
                           [&](const auto& p) { return p.second->matched() >= o.wait_readers; });
      },
      milliseconds(static_cast<std::int64_t>(o.startup_timeout_s * 1e3)));
  if (!ok) WMR_LOG_WARN("not every topic has %d readers; replaying anyway", o.wait_readers);
}

void SleepUntil(Clock::time_point due, app::StopSignal& stop) {
  while (!stop.requested() && Clock::now() < due) {
    std::this_thread::sleep_until(std::min(due, Clock::now() + milliseconds(100)));
  }
}

struct PublishCounts {
  std::uint64_t published = 0;
  std::uint64_t failed = 0;
};

// Publishes `selected` once (--loop: until stopped) at --rate times the recorded timing; with
// --rate 0 on reliable writers, at most kAckWindow samples per writer in flight.
PublishCounts PublishSelected(const ReplayOptions& o,
                              const std::vector<const mcap::Message*>& selected,
                              Publishers& publishers, app::StopSignal& stop) {
  const mcap::Timestamp base = selected.front()->log_time;
  const double span_s = static_cast<double>(selected.back()->log_time - base) * 1e-9;
  PublishCounts n;
  const bool pace_by_acks = o.rate == 0 && VariantOf(o) == dds::QosVariant::kLockstep;
  std::map<std::uint16_t, std::uint64_t> in_flight;
  do {
    const auto wall0 = Clock::now();
    auto next_progress = wall0;
    for (const mcap::Message* m : selected) {
      if (stop.requested()) break;
      const double rel_s = static_cast<double>(m->log_time - base) * 1e-9;
      if (o.rate > 0) {
        SleepUntil(
            wall0 + std::chrono::duration_cast<nanoseconds>(duration<double>(rel_s / o.rate)),
            stop);
      }
      Publisher& p = *publishers[m->channel_id];
      if (pace_by_acks && ++in_flight[m->channel_id] > kAckWindow) {
        if (!p.WaitForAcknowledgments(std::chrono::seconds(5))) {
          WMR_LOG_WARN("channel %u: readers did not acknowledge within 5 s",
                       static_cast<unsigned>(m->channel_id));
        }
        in_flight[m->channel_id] = 1;
      }
      if (p.Publish(m->data)) {
        ++n.published;
      } else {
        ++n.failed;
      }
      if (Clock::now() >= next_progress) {
        std::fprintf(stderr, "wmr-replay: %.1f / %.1f s, %llu messages\n", rel_s, span_s,
                     static_cast<unsigned long long>(n.published));
        next_progress += std::chrono::seconds(1);
      }
    }
  } while (o.loop && !stop.requested());
  return n;
}

// As the lockstep plant does: the reliable samples still in flight (all of them, with --rate 0)
// reach the readers before the writers are deleted.
void WaitForAllAcknowledgments(Publishers& publishers) {
  const auto acks_deadline = Clock::now() + std::chrono::seconds(5);
  for (auto& [id, p] : publishers) {
    const auto left = std::chrono::duration_cast<milliseconds>(acks_deadline - Clock::now());
    if (!p->WaitForAcknowledgments(std::max(left, milliseconds(1)))) {
      WMR_LOG_WARN("channel %u: not every reader acknowledged every sample within 5 s",
                   static_cast<unsigned>(id));
    }
  }
}

int Replay(const ReplayOptions& o, const LoadedRecording& rec, app::StopSignal& stop) {
  dds::ParticipantFactory factory(ParticipantOptionsOf(o), LogLine);
  dds::Node node(factory);
  Publishers publishers = MakePublishers(o, rec, node);
  if (publishers.empty()) {
    std::cerr << "wmr-replay: no recorded topic passes --topics/--exclude\n";
    return kExitBadInput;
  }
  if (rec.recording.messages.empty()) {
    std::cerr << "wmr-replay: the recording holds no message\n";
    return kExitBadInput;
  }
  const std::vector<const mcap::Message*> selected = SelectReplayWindow(
      rec.recording, [&](std::uint16_t id) { return publishers.contains(id); },
      static_cast<mcap::Timestamp>(o.start_s * 1e9),
      static_cast<mcap::Timestamp>(o.duration_s * 1e9));
  if (selected.empty()) {
    std::cerr << "wmr-replay: no message in the selected window\n";
    return kExitBadInput;
  }
  if (o.wait_readers > 0) WaitForReaders(o, publishers, stop);
  if (o.paused) WaitWhilePaused(stop);
  const PublishCounts n = PublishSelected(o, selected, publishers, stop);
  WaitForAllAcknowledgments(publishers);
  std::fprintf(stderr, "wmr-replay: done: %llu messages published, %llu failed\n",
               static_cast<unsigned long long>(n.published),
               static_cast<unsigned long long>(n.failed));
  return n.failed == 0 ? kExitOk : kExitError;
}

// --swap-controller's input: the robot's recorded sensor samples by seq and its commands.
struct SwapInput {
  std::vector<msg::SensorSample> sensors;
  std::map<std::uint64_t, msg::Command> recorded;
  // The recorded controller's applied live parameter changes (issue 15), each as a change at the
  // seq it was applied at, whatever seq (or none) its request gave.
  std::vector<control::ParameterChange> changes;
};

// kExitOk, or kExitBadInput with the reason on stderr.
int LoadSwapInput(const ReplayOptions& o, const LoadedRecording& rec, SwapInput& in) {
  if (rec.FindChannel(msg::kSensorTopic) == nullptr ||
      rec.FindChannel(msg::kCommandTopic) == nullptr) {
    std::cerr << "wmr-replay: --swap-controller needs wmr/sensor and wmr/command in " << o.file
              << "\n";
    return kExitBadInput;
  }
  for (auto& s : DecodeTopic<msg::SensorSample>(rec, msg::kSensorTopic)) {
    if (s.robot_id() == o.robot_id) in.sensors.push_back(std::move(s));
  }
  for (auto& c : DecodeTopic<msg::Command>(rec, msg::kCommandTopic)) {
    if (c.robot_id() == o.robot_id) in.recorded.try_emplace(c.seq(), std::move(c));
  }
  std::stable_sort(in.sensors.begin(), in.sensors.end(),
                   [](const auto& a, const auto& b) { return a.seq() < b.seq(); });
  if (!o.skip_parameter_changes) {
    for (const msg::ParameterAnswer& a : AppliedParameterChanges(rec, o.robot_id)) {
      try {
        in.changes.push_back(control::ParseScheduledChange(std::to_string(a.applied_seq()) + ":" +
                                                           a.message().to_string()));
      } catch (const config::ConfigError& e) {
        std::cerr << "wmr-replay: an applied parameter change in " << o.file
                  << " cannot be re-sent: " << e.what() << "\n";
        return kExitBadInput;
      }
    }
  }
  if (in.sensors.empty()) {
    std::cerr << "wmr-replay: no wmr/sensor sample of robot " << o.robot_id << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

struct SwapRun {
  std::map<std::uint64_t, msg::Command> live;  // the controller's answers by seq
  std::uint64_t timeouts = 0;
  double wall_time_s = 0.0;
};

// Feeds each sample and waits (up to --reply-timeout) for the command of its seq.
SwapRun FeedSensors(const ReplayOptions& o, const std::vector<msg::SensorSample>& sensors,
                    dds::Writer<msg::SensorSample>& sensor, dds::Reader<msg::Command>& command,
                    app::StopSignal& stop) {
  SwapRun run;
  const auto reply_timeout =
      std::chrono::duration_cast<nanoseconds>(duration<double>(o.reply_timeout_s));
  const auto t0 = Clock::now();
  auto next_progress = t0 + std::chrono::seconds(1);
  msg::Command c;
  for (const msg::SensorSample& s : sensors) {
    if (stop.requested()) break;
    sensor.Write(s);
    const auto deadline = Clock::now() + reply_timeout;
    while (!run.live.contains(s.seq())) {
      const auto now = Clock::now();
      if (now > deadline || stop.requested()) break;
      command.WaitForData(std::min<nanoseconds>(deadline - now, milliseconds(50)));
      while (command.Take(c)) {
        if (c.robot_id() == o.robot_id) run.live.try_emplace(c.seq(), c);
      }
    }
    if (!run.live.contains(s.seq())) ++run.timeouts;
    if (Clock::now() >= next_progress) {
      std::fprintf(stderr, "wmr-replay: swap: sample %llu of %zu\n",
                   static_cast<unsigned long long>(s.seq()), sensors.size());
      next_progress += std::chrono::seconds(1);
    }
  }
  run.wall_time_s = duration<double>(Clock::now() - t0).count();
  return run;
}

void PrintComparison(const CommandComparison& cmp) {
  std::printf(
      "swap-controller: %s: %llu commands compared, %llu unanswered, %llu live without "
      "a recorded one\n",
      cmp.identical() ? "IDENTICAL" : "DIVERGENT", static_cast<unsigned long long>(cmp.compared),
      static_cast<unsigned long long>(cmp.missing_live),
      static_cast<unsigned long long>(cmp.missing_recorded));
  if (cmp.first_divergent_seq) {
    std::printf("  first divergent seq: %llu\n",
                static_cast<unsigned long long>(*cmp.first_divergent_seq));
  }
  std::printf("  %-16s %14s %14s %10s %12s\n", "field", "max |diff|", "rms diff", "differing",
              "first seq");
  for (const auto& f : cmp.fields) {
    std::printf("  %-16s %14.6g %14.6g %10llu %12s\n", f.field.c_str(), f.max_abs, f.rms,
                static_cast<unsigned long long>(f.differing),
                f.first_divergent_seq ? std::to_string(*f.first_divergent_seq).c_str() : "-");
  }
}

// Compares what the controller answered with the recorded commands of the seqs fed (an
// interrupted run compares what it got through), prints the table, writes --report.
int ReportSwap(const ReplayOptions& o, const SwapInput& in, const SwapRun& run,
               app::StopSignal& stop) {
  std::map<std::uint64_t, msg::Command> expected;
  for (const msg::SensorSample& s : in.sensors) {
    if (const auto it = in.recorded.find(s.seq()); it != in.recorded.end()) expected.insert(*it);
  }
  const CommandComparison cmp = CompareCommands(expected, run.live);
  nlohmann::json j = ToJson(cmp);
  j["recording"] = o.file;
  j["sensor_samples_fed"] = in.sensors.size();
  j["reply_timeouts"] = run.timeouts;
  j["parameter_changes_resent"] = in.changes.size();
  j["wall_time_s"] = run.wall_time_s;
  j["interrupted"] = stop.requested();
  PrintComparison(cmp);
  if (!o.report.empty()) {
    std::ofstream out(o.report);
    out << j.dump(2) << "\n";
    if (!out) {
      std::cerr << "wmr-replay: cannot write " << o.report << "\n";
      return kExitError;
    }
  }
  return cmp.identical() && !stop.requested() ? kExitOk : kExitDivergent;
}

// Sends the recorded changes to the live controller, each for the seq it was applied at, and
// waits until every one is answered "scheduled" (false, the reason on stderr, if not in time).
bool SendParameterChanges(const ReplayOptions& o, std::vector<control::ParameterChange> changes,
                          dds::Node& node, app::StopSignal& stop) {
  dds::Writer<msg::ParameterRequest> requests = node.CreateWriter<msg::ParameterRequest>();
  dds::Reader<msg::ParameterAnswer> answers = node.CreateReader<msg::ParameterAnswer>();
  const auto timeout = milliseconds(static_cast<std::int64_t>(o.startup_timeout_s * 1e3));
  if (!answers.WaitForMatched(1, timeout)) {
    std::cerr << "wmr-replay: the controller writes no wmr/parameter_answer (needed to re-send "
              << changes.size() << " parameter changes)\n";
    return false;
  }
  std::map<std::uint64_t, bool> waiting;  // request id -> scheduled
  std::uint64_t id = static_cast<std::uint64_t>(dds::MonotonicNowNs()) << 8;
  for (control::ParameterChange& c : changes) {
    c.request_id = ++id;
    waiting[c.request_id] = false;
    requests.Write(
        codec::ToParameterRequestMsg(c, o.robot_id, "wmr-controller", dds::MonotonicNowNs()));
  }
  std::size_t scheduled = 0;
  const auto deadline = Clock::now() + timeout;
  msg::ParameterAnswer a;
  while (scheduled < changes.size() && Clock::now() < deadline && !stop.requested()) {
    answers.WaitForData(milliseconds(50));
    while (answers.Take(a)) {
      const auto it = waiting.find(a.request_id());
      if (it == waiting.end() || it->second) continue;
      if (a.outcome() != msg::PARAMETER_SCHEDULED) {
        std::cerr << "wmr-replay: the controller refused a recorded parameter change: "
                  << codec::ReasonName(a.reason()) << ": " << a.message().to_string() << "\n";
        return false;
      }
      it->second = true;
      ++scheduled;
    }
  }
  if (scheduled < changes.size()) {
    std::cerr << "wmr-replay: " << scheduled << " of " << changes.size()
              << " parameter changes scheduled by the controller in time\n";
    return false;
  }
  std::fprintf(stderr, "wmr-replay: swap: %zu recorded parameter changes re-sent at their seq\n",
               changes.size());
  return true;
}

int SwapController(const ReplayOptions& o, const LoadedRecording& rec, app::StopSignal& stop) {
  SwapInput in;
  if (const int rc = LoadSwapInput(o, rec, in); rc != kExitOk) return rc;
  dds::ParticipantFactory factory(ParticipantOptionsOf(o), LogLine);
  dds::Node node(factory);
  dds::Writer<msg::SensorSample> sensor = node.CreateWriter<msg::SensorSample>(VariantOf(o));
  dds::Reader<msg::Command> command = node.CreateReader<msg::Command>(VariantOf(o));
  const bool matched = dds::WaitUntil(
      [&] {
        return stop.requested() ||
               (sensor.status().matched() >= 1 && command.status().matched() >= 1);
      },
      milliseconds(static_cast<std::int64_t>(o.startup_timeout_s * 1e3)));
  if (!matched || stop.requested()) {
    std::cerr << "wmr-replay: no controller on domain " << o.domain << " after "
              << o.startup_timeout_s << " s (wmr/sensor readers " << sensor.status().matched()
              << ", wmr/command writers " << command.status().matched() << ")\n";
    return kExitNoController;
  }
  if (!in.changes.empty() && !SendParameterChanges(o, in.changes, node, stop)) {
    return kExitNoController;
  }
  if (o.paused) WaitWhilePaused(stop);
  const SwapRun run = FeedSensors(o, in.sensors, sensor, command, stop);
  return ReportSwap(o, in, run, stop);
}

void AddOptions(CLI::App& cli, ReplayOptions& o, std::string& log_level) {
  cli.add_option("FILE", o.file, "the MCAP recording")->required();
  cli.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  cli.add_option("--profiles", o.profiles, "Fast DDS XML profiles file (default: loopback)");
  app::AddSecurityOptions(cli, o.security_dir, o.security_identity);
  cli.add_option("--pacing", o.pacing, "QoS profiles to publish with")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  cli.add_option("--rate", o.rate, "speed factor; 0 = as fast as possible")
      ->check(wmr::app::NonNegativeUpTo(1e6));
  cli.add_flag("--loop", o.loop, "start over at the end until stopped");
  cli.add_option("--start", o.start_s, "skip the first S seconds of the recording")
      ->check(wmr::app::NonNegativeUpTo(1e9));
  cli.add_option("--duration", o.duration_s, "replay only S seconds")
      ->check(wmr::app::PositiveUpTo(1e9));
  cli.add_option("--topics", o.topics, "topics to replay (patterns with *)")->delimiter(',');
  cli.add_option("--exclude", o.exclude, "topics not to replay")->delimiter(',');
  cli.add_flag("--paused", o.paused, "wait for Enter or SIGUSR1 before starting");
  cli.add_option("--wait-readers", o.wait_readers,
                 "wait (up to --startup-timeout) for this many readers on every topic");
  cli.add_option("--startup-timeout", o.startup_timeout_s, "seconds to wait for peers")
      ->check(wmr::app::PositiveUpTo(3600));
  cli.add_flag("--allow-incomplete", o.allow_incomplete, "accept a recording without footer");
  cli.add_flag("--swap-controller", o.swap_controller,
               "lockstep comparison against a live controller (see --report)");
  cli.add_option("--report", o.report, "swap mode: write the comparison here as JSON");
  cli.add_flag("--skip-parameter-changes", o.skip_parameter_changes,
               "swap mode: do not re-send the recording's applied live parameter changes");
  cli.add_option("--reply-timeout", o.reply_timeout_s,
                 "swap mode: seconds to wait for the command answering one sample")
      ->check(wmr::app::PositiveUpTo(3600));
  cli.add_option("--robot-id", o.robot_id, "swap mode: the robot whose samples to feed");
  cli.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
}

}  // namespace
}  // namespace wmr::recorder

int main(int argc, char** argv) {
  using namespace wmr;
  // SIGUSR1 (resume from --paused) is taken with sigtimedwait: block it before any thread starts.
  sigset_t usr1;
  sigemptyset(&usr1);
  sigaddset(&usr1, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &usr1, nullptr);
  app::StopSignal stop;  // blocks SIGINT/SIGTERM before any DDS thread exists
  CLI::App cli{
      "wmr-replay: republish a wmr-record MCAP file on DDS with its original timing, or\n"
      "(--swap-controller) feed its wmr/sensor samples to a live wmr-controller in lockstep and\n"
      "compare the commands it answers with the recorded wmr/command.\n"
      "Exit codes: 0 done / identical, 1 divergent (or another error: the message says which), 2 "
      "bad input, 3 no controller within the startup timeout."};
  recorder::ReplayOptions o;
  std::string log_level = "info";
  recorder::AddOptions(cli, o, log_level);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : recorder::kExitBadInput;
  }
  app::InitLog("wmr-replay", app::ParseLogLevel(log_level));
  try {
    const recorder::LoadedRecording rec = recorder::LoadRecording(o.file, o.allow_incomplete);
    return o.swap_controller ? recorder::SwapController(o, rec, stop)
                             : recorder::Replay(o, rec, stop);
  } catch (const recorder::RecordingError& e) {
    std::cerr << "wmr-replay: " << e.what() << "\n";
    return recorder::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "wmr-replay: " << e.what() << "\n";
    return recorder::kExitError;
  }
}
