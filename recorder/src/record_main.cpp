// wmr-record: joins a DDS domain, subscribes to the wmr-hil topics and writes them into one MCAP
// file (or a numbered series of files). See recorder/README.md.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "schema_idl.hpp"
#include "wmr/app/child_process.hpp"
#include "wmr/app/cli_checks.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/node_cli.hpp"
#include "wmr/app/process_cpu.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/health_reporter.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/mcap/file_io.h"
#include "wmr/mcap/writer.h"
#include "wmr/recorder/bounded_queue.hpp"
#include "wmr/recorder/messages.hpp"
#include "wmr/recorder/recorder_control.hpp"
#include "wmr/recorder/seq_tracker.hpp"
#include "wmr/recorder/snapshot_window.hpp"
#include "wmr/recorder/topic_filter.hpp"

namespace wmr::recorder {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::duration;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr int kExitOk = app::ToInt(app::ExitCode::kOk);
constexpr int kExitError = app::ToInt(app::ExitCode::kError);
constexpr int kExitBadArgs = app::ToInt(app::ExitCode::kBadInput);

struct RecordOptions {
  std::filesystem::path out;
  std::uint32_t domain = 0;
  std::string profiles;
  std::string security_dir;  // DDS Security: the PKI (docs/SECURITY.md)
  std::string security_identity = "recorder";
  std::string pacing = "lockstep";
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  std::string compression = "zstd";
  double duration_s = 0.0;
  std::uint64_t split_bytes = 0;
  double split_seconds = 0.0;
  std::size_t chunk_bytes = std::size_t{1} << 20;
  double flush_interval_s = 1.0;
  std::size_t queue_capacity = 16384;
  std::uint16_t robot_id = 1;
  std::string stats_file;
  std::string name = "wmr-record";  // the key of its requests and status (--name)
  std::string mode = "continuous";  // or "snapshot"
  double snapshot_before_s = 30.0;  // snapshot mode: seconds kept before an event
  double snapshot_after_s = 10.0;   // snapshot mode: seconds written after it
  std::size_t snapshot_max_bytes = std::size_t{256} << 20;
  bool snapshot_on_safe_state = true;  // a Health SAFE_STATE or FAULT triggers an event

  bool snapshot() const { return mode == "snapshot"; }
};

// A request for the writer thread (from DDS or SIGUSR1), in the queue's order among the samples.
struct ControlRequest {
  ControlCommand command = ControlCommand::kStatus;
  std::uint64_t request_id = 0;
  std::string reason;
};

// One sample (or request) on its way from a listener thread to the writer thread.
struct Item {
  std::size_t channel = 0;  // index into the channel table
  std::uint32_t sequence = 0;
  mcap::Timestamp log_time = 0;
  mcap::Timestamp publish_time = 0;
  std::vector<std::byte> data;
  std::string trigger;                    // snapshot mode: this sample is an event (why)
  std::optional<ControlRequest> control;  // a request, not a sample
};

template <class T>
concept HasSeq = requires(const T& t) {
  t.seq();
};

// Wakes the take thread when a reader has data. Ring() runs on Fast DDS's receive thread: an
// atomic exchange, and a notify only when the flag was clear, so a burst of samples costs the
// receive thread one wake-up, not one per sample, and it never waits for the take thread's work.
class Doorbell {
 public:
  void Ring() {
    if (pending_.exchange(true, std::memory_order_acq_rel)) return;
    std::lock_guard lock(mutex_);  // held by the waiter only around its predicate check
    cv_.notify_one();
  }
  // Waits until rung (or `timeout`, or Close()); clears the flag. False once closed.
  bool Wait(nanoseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [this] { return closed_ || pending_.load(); });
    pending_.store(false, std::memory_order_release);
    return !closed_;
  }
  void Close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_one();
  }

 private:
  std::atomic<bool> pending_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool closed_ = false;
};

// One subscribed topic: its reader, the take -> serialize -> enqueue path and its counters.
// TakeAvailable runs on the take thread only (never on a Fast DDS thread, so it never contends
// with the receive thread for anything but the reader's own history); the counters are read by
// the main thread.
class Subscription {
 public:
  virtual ~Subscription() = default;
  // Takes every sample in the reader's history; returns how many.
  virtual std::size_t TakeAvailable() = 0;
  virtual dds::EndpointCounts dds_counts() const = 0;
  SeqCounts seq_counts() const {
    std::lock_guard lock(seq_mutex_);
    return seq_.counts();
  }
  std::uint64_t queue_overflows() const { return queue_overflows_.load(); }
  std::uint64_t serialize_failures() const { return serialize_failures_.load(); }

  std::string topic, type_name, profile;

 protected:
  mutable std::mutex seq_mutex_;  // seq_: written by the take thread, read for the stats
  SeqTracker seq_;
  std::uint32_t counter_ = 0;                           // MCAP sequence for types without seq
  std::map<std::uint16_t, std::uint64_t> received_of_;  // types without seq: samples per robot
  std::atomic<std::uint64_t> queue_overflows_{0};
  std::atomic<std::uint64_t> serialize_failures_{0};
};

// The reader profile of T for the recorder: in real time wmr_<topic>_recorder_reader (the
// topic's reader QoS with a deep history, config/dds/loopback.xml), in lockstep the topic's own
// reader profile (flow control, not the history, keeps that loss-free).
template <class T>
std::string RecorderProfileName(dds::QosVariant variant) {
  if (variant == dds::QosVariant::kLockstep && dds::TopicTraits<T>::kHasLockstepVariant) {
    return dds::ProfileName<T>(dds::EndpointRole::kReader, variant);
  }
  return std::string(dds::TopicTraits<T>::kProfileStem) + "_recorder_reader";
}
template <class T>
constexpr bool kHasRecorderProfile =
    std::is_same_v<T, msg::SensorSample> || std::is_same_v<T, msg::Command> ||
    std::is_same_v<T, msg::GroundTruth> || std::is_same_v<T, msg::ControllerState> ||
    std::is_same_v<T, msg::Health>;

template <class T>
class TypedSubscription final : public Subscription {
 public:
  TypedSubscription(dds::Node& node, dds::QosVariant variant, std::size_t channel,
                    BoundedQueue<Item>& queue, Doorbell& doorbell, std::string own_name)
      : own_name_(std::move(own_name)), channel_(channel), queue_(queue) {
    topic = std::string(dds::TopicTraits<T>::kTopic);
    type_name = TypeName<T>();
    auto on_event = [](const dds::EndpointEvent& e) {
      if (e.kind == dds::EndpointEventKind::kIncompatibleQos) {
        WMR_LOG_WARN("%.*s: a writer has incompatible QoS (is --pacing the session's?)",
                     static_cast<int>(e.topic.size()), e.topic.data());
      }
    };
    // The listener only rings: the take thread takes (no lock shared with Fast DDS's threads).
    auto on_data = [&doorbell] { doorbell.Ring(); };
    const std::string topic_profile = dds::ProfileName<T>(dds::EndpointRole::kReader, variant);
    profile = kHasRecorderProfile<T> ? RecorderProfileName<T>(variant) : topic_profile;
    try {
      reader_ = node.CreateReaderWithProfile<T>(profile, on_event, on_data);
    } catch (const std::runtime_error& e) {
      if (profile == topic_profile) throw;
      // A profiles file of its own (an older copy of loopback.xml) may lack the recorder's
      // profile: the topic's reader profile matches the same writers, with its shallow history.
      WMR_LOG_WARN("%s; recording %s with '%s' (a shallow history: expect loss at high rates)",
                   e.what(), topic.c_str(), topic_profile.c_str());
      profile = topic_profile;
      reader_ = node.CreateReaderWithProfile<T>(profile, on_event, on_data);
    }
  }

  std::size_t TakeAvailable() override {
    using eprosima::fastrtps::types::ReturnCode_t;
    std::size_t taken = 0;
    // Loaned batches (max_samples_per_read, 32 by default): one lock of the reader's history per
    // batch, not per sample.
    eprosima::fastdds::dds::LoanableSequence<T> data;
    eprosima::fastdds::dds::SampleInfoSeq infos;
    while (reader_.get()->take(data, infos) == ReturnCode_t::RETCODE_OK) {
      for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (!infos[i].valid_data) continue;  // dispose/unregister notifications
        Handle(data[i], infos[i]);
        ++taken;
      }
      reader_.get()->return_loan(data, infos);
    }
    return taken;
  }

  dds::EndpointCounts dds_counts() const override { return reader_.status().counts(); }

 private:
  void Handle(const T& sample, const eprosima::fastdds::dds::SampleInfo& info) {
    Item item;
    item.channel = channel_;
    const std::int64_t rx = info.reception_timestamp.to_ns();
    // The reception time, but never before the previous message of this channel: a sample
    // repaired after a lost datagram is received after later ones yet delivered (and written)
    // before them, and wmr-replay publishes by log time, so a channel's log times must follow
    // its delivery order (seq order for the reliable topics).
    item.log_time =
        std::max(static_cast<mcap::Timestamp>(rx > 0 ? rx : dds::RealtimeNowNs()), last_log_time_);
    last_log_time_ = item.log_time;
    const std::int64_t src = info.source_timestamp.to_ns();
    item.publish_time = static_cast<mcap::Timestamp>(src > 0 ? src : 0);
    {
      std::lock_guard lock(seq_mutex_);
      if constexpr (HasSeq<T>) {
        seq_.Add(sample.robot_id(), sample.seq());
        item.sequence = static_cast<std::uint32_t>(sample.seq());
      } else {
        // The robot's received count only: no gaps possible (counted per robot, as a fleet's
        // robots share the topic).
        seq_.Add(sample.robot_id(), received_of_[sample.robot_id()]++);
        item.sequence = counter_++;
      }
    }
    if constexpr (std::is_same_v<T, msg::Health>) item.trigger = HealthTrigger(sample);
    item.data = SerializeCdr(sample);
    if (item.data.empty()) {
      serialize_failures_.fetch_add(1);
      return;
    }
    if (!queue_.TryPush(std::move(item))) queue_overflows_.fetch_add(1);
  }

  // Health from other processes: why a sample is an event (a process entered SAFE_STATE or
  // FAULT), empty if it is not one.
  std::string HealthTrigger(const msg::Health& h) {
    const std::string process = h.process().to_string();
    if (process == own_name_) return {};
    const auto key = std::make_pair(h.robot_id(), process);
    const auto it = last_state_.find(key);
    const bool changed = it == last_state_.end() || it->second != h.state();
    last_state_[key] = h.state();
    if (!changed || (h.state() != msg::SAFE_STATE && h.state() != msg::FAULT)) return {};
    return process + " (robot " + std::to_string(h.robot_id()) + ") entered " +
           (h.state() == msg::FAULT ? "FAULT" : "SAFE_STATE") +
           (h.message().size() == 0 ? std::string() : ": " + h.message().to_string());
  }

  const std::string own_name_;
  std::map<std::pair<std::uint16_t, std::string>, msg::ProcessState> last_state_;
  std::size_t channel_;
  BoundedQueue<Item>& queue_;
  dds::Reader<T> reader_;
  mcap::Timestamp last_log_time_ = 0;  // the take thread's
};

// The take thread: takes every reader's samples when a listener rings (and every 100 ms, in
// case a ring came before the thread waited), then waits kCoalesce before it looks again, so at
// thousands of samples a second it wakes about once per kCoalesce, not once per sample. The
// recorder profiles' histories (4096 samples per robot) hold far more than kCoalesce of any rate
// the receive thread can take.
class TakeThread {
 public:
  static constexpr milliseconds kCoalesce{1};
  static constexpr milliseconds kIdleWait{100};

  TakeThread(std::vector<std::unique_ptr<Subscription>>& subs, Doorbell& doorbell)
      : subs_(subs), doorbell_(doorbell), thread_([this] { Run(); }) {}
  TakeThread(const TakeThread&) = delete;
  TakeThread& operator=(const TakeThread&) = delete;
  // Stops after one last take of everything in the histories (what arrived before the call).
  ~TakeThread() { Stop(); }
  void Stop() {
    doorbell_.Close();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Run() {
    while (doorbell_.Wait(kIdleWait)) {
      TakeAll();
      std::this_thread::sleep_for(kCoalesce);
    }
    TakeAll();
  }
  void TakeAll() {
    for (auto& s : subs_) s->TakeAvailable();
  }

  std::vector<std::unique_ptr<Subscription>>& subs_;
  Doorbell& doorbell_;
  std::thread thread_;
};

// What the writer thread counts besides the subscriptions' own counters (read by the main thread
// for health and the stats).
struct WriterCounters {
  explicit WriterCounters(std::size_t channels) : written(channels), paused_skipped(channels) {}
  std::vector<std::atomic<std::uint64_t>> written;         // into a file
  std::vector<std::atomic<std::uint64_t>> paused_skipped;  // not written: the recorder was paused
  std::atomic<std::uint64_t> snapshot_events{0}, snapshot_triggers{0}, snapshot_aged_out{0},
      snapshot_evicted_bytes{0}, snapshot_buffered{0}, requests{0}, requests_refused{0};
};

// All the counters of the recording, as written into the "wmr.recorder.stats" metadata.
struct StatsSource {
  const std::vector<std::unique_ptr<Subscription>>* subscriptions = nullptr;
  const BoundedQueue<Item>* queue = nullptr;
  const WriterCounters* counters = nullptr;

  struct Totals {
    std::uint64_t received = 0, written = 0, paused_skipped = 0, dds_lost = 0, dds_rejected = 0,
                  queue_overflows = 0, seq_gaps = 0, serialize_failures = 0, deadline_missed = 0,
                  writers_lost = 0;
  };

  Totals totals() const {
    Totals t;
    for (std::size_t i = 0; i < subscriptions->size(); ++i) {
      const auto& s = *(*subscriptions)[i];
      const auto dc = s.dds_counts();
      t.received += s.seq_counts().received;
      t.written += counters->written[i].load();
      t.paused_skipped += counters->paused_skipped[i].load();
      t.dds_lost += dc.samples_lost;
      t.dds_rejected += dc.samples_rejected;
      t.queue_overflows += s.queue_overflows();
      t.seq_gaps += s.seq_counts().gaps;
      t.serialize_failures += s.serialize_failures();
      t.deadline_missed += dc.deadline_missed;
      t.writers_lost += dc.writers_lost;
    }
    return t;
  }

  mcap::KeyValueMap Map() const {
    mcap::KeyValueMap m;
    for (std::size_t i = 0; i < subscriptions->size(); ++i) {
      const auto& s = *(*subscriptions)[i];
      const auto dc = s.dds_counts();
      const SeqCounts sc = s.seq_counts();
      const std::string p = s.topic + ".";
      m[p + "received"] = std::to_string(sc.received);
      m[p + "written"] = std::to_string(counters->written[i].load());
      m[p + "paused_skipped"] = std::to_string(counters->paused_skipped[i].load());
      m[p + "dds_samples_lost"] = std::to_string(dc.samples_lost);
      m[p + "dds_samples_rejected"] = std::to_string(dc.samples_rejected);
      m[p + "queue_overflows"] = std::to_string(s.queue_overflows());
      m[p + "seq_gaps"] = std::to_string(sc.gaps);
      m[p + "seq_backwards"] = std::to_string(sc.backwards);
      m[p + "serialize_failures"] = std::to_string(s.serialize_failures());
      m[p + "writers_matched"] = std::to_string(dc.matched);
      m[p + "incompatible_qos"] = std::to_string(dc.incompatible_qos);
    }
    const Totals t = totals();
    m["total.received"] = std::to_string(t.received);
    m["total.written"] = std::to_string(t.written);
    m["total.paused_skipped"] = std::to_string(t.paused_skipped);
    m["total.dds_samples_lost"] = std::to_string(t.dds_lost);
    m["total.dds_samples_rejected"] = std::to_string(t.dds_rejected);
    m["total.queue_overflows"] = std::to_string(t.queue_overflows);
    m["total.seq_gaps"] = std::to_string(t.seq_gaps);
    m["total.serialize_failures"] = std::to_string(t.serialize_failures);
    m["queue.capacity"] = std::to_string(queue->capacity());
    m["queue.high_water"] = std::to_string(queue->high_water());
    m["requests"] = std::to_string(counters->requests.load());
    m["requests_refused"] = std::to_string(counters->requests_refused.load());
    m["snapshot.events"] = std::to_string(counters->snapshot_events.load());
    m["snapshot.triggers"] = std::to_string(counters->snapshot_triggers.load());
    m["snapshot.aged_out"] = std::to_string(counters->snapshot_aged_out.load());
    m["snapshot.evicted_bytes"] = std::to_string(counters->snapshot_evicted_bytes.load());
    m["snapshot.buffered"] = std::to_string(counters->snapshot_buffered.load());
    return m;
  }
};

struct ChannelSpec {
  std::string topic, type_name, profile;
};

// One MCAP file of the recording: header, schemas, channels and the session metadata at open
// (flushed before any sample), the stats metadata and the summary at Finish.
class McapFile {
 public:
  McapFile(const std::filesystem::path& path, const RecordOptions& o,
           const std::vector<ChannelSpec>& channels, const mcap::KeyValueMap& session)
      : path_(path), sink_(std::make_unique<mcap::FileSink>(path)) {
    mcap::WriterOptions wo;
    wo.profile = "";
    wo.compression = o.compression == "none"  ? mcap::Compression::kNone
                     : o.compression == "lz4" ? mcap::Compression::kLz4
                                              : mcap::Compression::kZstd;
    wo.chunk_size_bytes = o.chunk_bytes;
    wo.chunk_log_time_threshold = milliseconds(static_cast<std::int64_t>(o.flush_interval_s * 1e3));
    writer_ = std::make_unique<mcap::McapWriter>(*sink_, wo);
    std::vector<std::pair<std::string, std::uint16_t>> schemas;
    for (const ChannelSpec& c : channels) {
      std::uint16_t schema_id = 0;
      for (const auto& [name, id] : schemas) {
        if (name == c.type_name) schema_id = id;
      }
      if (schema_id == 0) {
        schema_id = writer_->AddSchema(c.type_name, "omgidl", std::string_view(kWmrIdlText));
        schemas.emplace_back(c.type_name, schema_id);
      }
      channel_ids_.push_back(writer_->AddChannel(
          c.topic, "cdr", schema_id,
          {{"type", c.type_name},
           {"qos_profile", c.profile},
           {"qos_variant", o.pacing},
           {"payload", "SerializedPayload_t: 4-byte encapsulation header + CDR"}}));
    }
    writer_->WriteMetadata("wmr.recorder.session", session);
    writer_->CloseChunk();  // flushes: the header, schemas and channels are durable now
    start_bytes_ = writer_->bytes_written();
  }

  void Write(const Item& item) {
    writer_->Write({.channel_id = channel_ids_[item.channel],
                    .sequence = item.sequence,
                    .log_time = item.log_time,
                    .publish_time = item.publish_time,
                    .data = item.data});
  }
  void Metadata(const std::string& name, const mcap::KeyValueMap& m) {
    writer_->WriteMetadata(name, m);
  }
  void CloseChunk() { writer_->CloseChunk(); }
  void Finish(const mcap::KeyValueMap& stats) {
    writer_->WriteMetadata("wmr.recorder.stats", stats);
    writer_->Close();
    writer_.reset();
    sink_.reset();
  }
  // Bytes written after the file's start (header, schemas, channels, session metadata): every
  // schema holds all of wmr.idl, 7 of them since issue 15 (68 KB), which --split-bytes must not
  // count or a small limit splits a file per message.
  std::uint64_t bytes_after_start() const { return writer_->bytes_written() - start_bytes_; }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
  std::unique_ptr<mcap::FileSink> sink_;
  std::unique_ptr<mcap::McapWriter> writer_;
  std::vector<std::uint16_t> channel_ids_;
  std::uint64_t start_bytes_ = 0;
};

// "run.mcap" -> "run<suffix>.mcap".
std::filesystem::path WithSuffix(const std::filesystem::path& out, const std::string& suffix) {
  std::filesystem::path p = out;
  const std::string ext = p.extension().string().empty() ? ".mcap" : p.extension().string();
  return p.replace_extension().concat(suffix).concat(ext);
}

std::string Numbered(const char* prefix, std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s%03zu", prefix, index);
  return buf;
}

// The writer thread: the only user of the MCAP files. Continuous mode writes one file, or a
// numbered series (--split-*, or a split request: FILE.mcap, FILE_001.mcap, ...; with --split-*
// the first is FILE_000.mcap); snapshot mode keeps the last seconds in a SnapshotWindow and
// writes FILE_event_000.mcap, ... Requests are applied in the queue's order among the samples,
// so a split or a pause falls between two samples: nothing is written twice, and nothing is
// left out but what a pause skips (counted per topic, and the paused span is in the file).
class Writer final : public SnapshotSink<Item> {
 public:
  // The state the main thread publishes on wmr/recorder/status.
  struct Status {
    bool paused = false;
    std::string file;
    std::uint32_t files_closed = 0;
    std::uint64_t last_request_id = 0;
    bool last_request_ok = true;
    std::string message;
    std::uint64_t version = 0;  // bumped on every change
  };

  Writer(const RecordOptions& o, std::vector<ChannelSpec> channels, mcap::KeyValueMap session,
         StatsSource stats, WriterCounters& counters)
      : o_(o),
        channels_(std::move(channels)),
        session_(std::move(session)),
        stats_(stats),
        counters_(counters) {
    if (o_.snapshot()) {
      window_.emplace(SnapshotOptions{.before_ns = SecondsToNs(o_.snapshot_before_s),
                                      .after_ns = SecondsToNs(o_.snapshot_after_s),
                                      .max_bytes = o_.snapshot_max_bytes},
                      *this);
      SetStatus([](Status&) {});
    } else {
      OpenNext();
    }
  }

  // The writer thread's loop: until the queue is closed and empty. Throws on a write error.
  void Run(BoundedQueue<Item>& queue) {
    const auto interval =
        std::chrono::duration_cast<nanoseconds>(duration<double>(o_.flush_interval_s));
    auto next_flush = Clock::now() + interval;
    std::vector<Item> batch;
    while (true) {
      const auto now = Clock::now();
      if (now >= next_flush) {
        if (file_) file_->CloseChunk();  // the wall-clock bound on what a SIGKILL loses
        next_flush += interval;
        if (next_flush < now) next_flush = now + interval;  // stalled: do not burst
        continue;
      }
      // Wakes every 5 ms at most (or when a quarter of the queue is full): one batch a wake.
      if (queue.PopBatch(batch, std::min<nanoseconds>(next_flush - now, milliseconds(5))) > 0) {
        for (Item& item : batch) Handle(std::move(item));
      } else if (queue.closed_and_empty()) {
        break;
      }
      // Every sample with a log time this old is in the queue by now (taken within 100 ms of its
      // reception, queued at once): an event that ends before it is complete.
      if (window_) window_->Tick(static_cast<std::uint64_t>(dds::RealtimeNowNs()) - kEventGraceNs);
      MirrorWindowCounts();
    }
    if (window_) window_->Finish();
    if (file_) FinishFile(true);
    MirrorWindowCounts();
  }

  Status status() const {
    std::lock_guard lock(status_mutex_);
    return status_;
  }
  const std::vector<std::filesystem::path>& paths() const noexcept { return paths_; }

  // SnapshotSink: an event file.
  void OpenEvent(std::uint64_t time, const std::string& reason) override {
    OpenFile(WithSuffix(o_.out, Numbered("_event_", events_++)));
    file_->Metadata("wmr.recorder.event", {{"trigger_log_time_ns", std::to_string(time)},
                                           {"reason", reason},
                                           {"before_s", std::to_string(o_.snapshot_before_s)},
                                           {"after_s", std::to_string(o_.snapshot_after_s)}});
    WMR_LOG_WARN("snapshot: %s: writing %s", reason.c_str(), file_->path().c_str());
  }
  void Extend(std::uint64_t time, const std::string& reason) override {
    file_->Metadata(
        "wmr.recorder.event",
        {{"trigger_log_time_ns", std::to_string(time)}, {"reason", reason}, {"extends", "true"}});
  }
  void Write(const Item& item) override { WriteToFile(item); }
  void CloseEvent(bool cut_short) override {
    if (cut_short) file_->Metadata("wmr.recorder.event_end", {{"cut_short", "true"}});
    FinishFile(true);
  }

 private:
  static constexpr std::uint64_t kEventGraceNs = 500'000'000;

  static std::uint64_t SecondsToNs(double s) { return static_cast<std::uint64_t>(s * 1e9); }

  void Handle(Item item) {
    if (item.control) {
      Apply(*item.control, item.log_time);
      return;
    }
    if (paused_) {
      counters_.paused_skipped[item.channel].fetch_add(1, std::memory_order_relaxed);
      ++paused_by_channel_[item.channel];
      return;
    }
    if (!window_) {
      if (NeedSplit()) Split("size or age (--split-*)");
      WriteToFile(item);
      return;
    }
    const mcap::Timestamp time = item.log_time;
    std::string trigger = std::move(item.trigger);
    window_->Add(std::move(item));
    if (!trigger.empty() && o_.snapshot_on_safe_state) window_->Trigger(time, trigger);
  }

  void Apply(const ControlRequest& r, mcap::Timestamp time) {
    counters_.requests.fetch_add(1);
    const ControlDecision d = Decide({o_.snapshot(), paused_}, r.command);
    if (!d.ok) counters_.requests_refused.fetch_add(1);
    const mcap::KeyValueMap record{{"request_id", std::to_string(r.request_id)},
                                   {"command", std::string(ControlCommandName(r.command))},
                                   {"reason", r.reason},
                                   {"log_time_ns", std::to_string(time)},
                                   {"ok", d.ok ? "true" : "false"},
                                   {"message", d.message}};
    WMR_LOG_INFO("request %llu: %s (%s): %s", static_cast<unsigned long long>(r.request_id),
                 std::string(ControlCommandName(r.command)).c_str(), r.reason.c_str(),
                 d.message.c_str());
    // The request goes into the file it applies to: before a split, the old one.
    if (file_) file_->Metadata("wmr.recorder.request", record);
    if (d.act) {
      switch (r.command) {
        case ControlCommand::kPause:
          if (window_) window_->Finish();  // an open event ends here
          paused_ = true;
          paused_at_ = time;
          paused_by_channel_.assign(channels_.size(), 0);
          break;
        case ControlCommand::kResume:
          paused_ = false;
          WritePauseRecord(time);
          break;
        case ControlCommand::kSplit:
          Split("request " + std::to_string(r.request_id));
          break;
        case ControlCommand::kSnapshot:
          window_->Trigger(time, "request " + std::to_string(r.request_id) +
                                     (r.reason.empty() ? "" : ": " + r.reason));
          break;
        case ControlCommand::kStatus:
          break;
      }
    }
    SetStatus([&](Status& s) {
      s.last_request_id = r.request_id;
      s.last_request_ok = d.ok;
      s.message = d.message;
    });
  }

  // At resume: the span skipped and what each topic lost to it, in the file being written (in
  // snapshot mode, only when an event file is open).
  void WritePauseRecord(mcap::Timestamp resumed) {
    if (!file_) return;
    mcap::KeyValueMap m{{"paused_log_time_ns", std::to_string(paused_at_)},
                        {"resumed_log_time_ns", std::to_string(resumed)}};
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      m[channels_[i].topic + ".skipped"] = std::to_string(paused_by_channel_[i]);
    }
    file_->Metadata("wmr.recorder.pause", m);
  }

  bool NeedSplit() const {
    if (o_.split_bytes > 0 && file_->bytes_after_start() >= o_.split_bytes) return true;
    return o_.split_seconds > 0 && Clock::now() - opened_ >= duration<double>(o_.split_seconds);
  }

  void Split(const std::string& why) {
    const std::string from = file_->path().filename().string();
    FinishFile(false);
    OpenNext();
    file_->Metadata("wmr.recorder.split", {{"continues", from}, {"why", why}});
  }

  void OpenNext() {
    const bool numbered_from_start = o_.split_bytes > 0 || o_.split_seconds > 0;
    const std::filesystem::path path =
        part_ == 0 && !numbered_from_start ? o_.out : WithSuffix(o_.out, Numbered("_", part_));
    ++part_;
    OpenFile(path);
  }

  void OpenFile(const std::filesystem::path& path) {
    mcap::KeyValueMap session = session_;
    session["file_index"] = std::to_string(paths_.size());
    session["mode"] = o_.mode;
    file_ = std::make_unique<McapFile>(path, o_, channels_, session);
    paths_.push_back(path);
    opened_ = Clock::now();
    SetStatus([&](Status& s) { s.file = path.string(); });
  }

  void FinishFile(bool last) {
    mcap::KeyValueMap m = stats_.Map();
    m["file_index"] = std::to_string(paths_.size() - 1);
    m["last_file"] = last ? "true" : "false";
    if (paused_) {  // the pause goes on in the next file (if any): each file has its own part
      const auto now = static_cast<mcap::Timestamp>(dds::RealtimeNowNs());
      WritePauseRecord(now);
      paused_at_ = now;
      paused_by_channel_.assign(channels_.size(), 0);
    }
    file_->Finish(m);
    file_.reset();
    SetStatus([](Status& s) { ++s.files_closed; });
  }

  void WriteToFile(const Item& item) {
    file_->Write(item);
    counters_.written[item.channel].fetch_add(1, std::memory_order_relaxed);
  }

  void MirrorWindowCounts() {
    if (!window_) return;
    const SnapshotCounts& c = window_->counts();
    counters_.snapshot_events.store(c.events);
    counters_.snapshot_triggers.store(c.triggers);
    counters_.snapshot_aged_out.store(c.aged_out);
    counters_.snapshot_evicted_bytes.store(c.evicted_bytes);
    counters_.snapshot_buffered.store(window_->buffered());
  }

  template <class F>
  void SetStatus(F&& change) {
    std::lock_guard lock(status_mutex_);
    change(status_);
    status_.paused = paused_;
    ++status_.version;
  }

  const RecordOptions& o_;
  std::vector<ChannelSpec> channels_;
  mcap::KeyValueMap session_;
  StatsSource stats_;
  WriterCounters& counters_;
  std::unique_ptr<McapFile> file_;
  std::optional<SnapshotWindow<Item>> window_;
  std::vector<std::filesystem::path> paths_;
  std::size_t part_ = 0, events_ = 0;
  Clock::time_point opened_;
  bool paused_ = false;
  mcap::Timestamp paused_at_ = 0;
  std::vector<std::uint64_t> paused_by_channel_;
  mutable std::mutex status_mutex_;
  Status status_;
};

template <class T>
void MaybeSubscribe(const TopicFilter& filter, dds::Node& node, dds::QosVariant v,
                    BoundedQueue<Item>& queue, Doorbell& doorbell,
                    std::vector<std::unique_ptr<Subscription>>& subs, const std::string& own_name) {
  if (!filter.Accepts(dds::TopicTraits<T>::kTopic)) return;
  subs.push_back(
      std::make_unique<TypedSubscription<T>>(node, v, subs.size(), queue, doorbell, own_name));
}

std::vector<std::unique_ptr<Subscription>> Subscribe(const RecordOptions& o, dds::Node& node,
                                                     BoundedQueue<Item>& queue,
                                                     Doorbell& doorbell) {
  const TopicFilter filter(o.topics, o.exclude);
  const dds::QosVariant variant =
      o.pacing == "lockstep" ? dds::QosVariant::kLockstep : dds::QosVariant::kDefault;
  std::vector<std::unique_ptr<Subscription>> subs;
  MaybeSubscribe<msg::SensorSample>(filter, node, variant, queue, doorbell, subs, o.name);
  MaybeSubscribe<msg::Command>(filter, node, variant, queue, doorbell, subs, o.name);
  MaybeSubscribe<msg::GroundTruth>(filter, node, variant, queue, doorbell, subs, o.name);
  MaybeSubscribe<msg::ControllerState>(filter, node, variant, queue, doorbell, subs, o.name);
  MaybeSubscribe<msg::Health>(filter, node, variant, queue, doorbell, subs, o.name);
  MaybeSubscribe<msg::ParameterRequest>(filter, node, variant, queue, doorbell, subs,
                                        o.name);  // issue 15
  MaybeSubscribe<msg::ParameterAnswer>(filter, node, variant, queue, doorbell, subs, o.name);
  return subs;
}

// The "wmr.recorder.session" metadata of every file.
mcap::KeyValueMap SessionMetadata(const RecordOptions& o, const std::string& profiles_file,
                                  const std::string& topic_list) {
  return {{"domain", std::to_string(o.domain)},
          {"pacing", o.pacing},
          {"profiles", profiles_file},
          {"topics", topic_list},
          {"compression", o.compression},
          {"recorder", o.name},
          {"start_realtime_ns", std::to_string(dds::RealtimeNowNs())},
          {"log_time", "reception time, CLOCK_REALTIME ns"},
          {"publish_time", "writer's source timestamp, ns"}};
}

void PublishHealth(dds::HealthReporter& health, const StatsSource& stats, msg::ProcessState state) {
  const StatsSource::Totals t = stats.totals();
  codec::HealthFigures f;
  f.cycles = t.written;
  f.deadline_misses = t.deadline_missed;
  f.late_samples = t.dds_lost + t.dds_rejected + t.queue_overflows + t.seq_gaps;
  f.liveliness_lost = t.writers_lost;
  const std::string m =
      "written " + std::to_string(t.written) + "; lost: dds " + std::to_string(t.dds_lost) +
      ", rejected " + std::to_string(t.dds_rejected) + ", queue " +
      std::to_string(t.queue_overflows) + ", seq gaps " + std::to_string(t.seq_gaps);
  health.Publish(state, f, m);
}

// wmr/recorder/status from the writer's state and the counters.
msg::RecorderStatus StatusSample(const RecordOptions& o, const Writer::Status& w,
                                 const WriterCounters& c, const StatsSource::Totals& t) {
  msg::RecorderStatus s;
  s.recorder(o.name);
  s.stamp_ns(dds::MonotonicNowNs());
  s.snapshot_mode(o.snapshot());
  s.paused(w.paused);
  s.file(w.file.substr(0, 256));
  s.files_closed(w.files_closed);
  s.written(t.written);
  s.buffered(c.snapshot_buffered.load());
  s.last_request_id(w.last_request_id);
  s.last_request_ok(w.last_request_ok);
  s.message(w.message.substr(0, 256));
  return s;
}

// Requests for this recorder (its name or "*") from wmr/recorder/request, queued for the writer
// thread in their order among the samples. Requests of an unknown command value are refused by
// the writer (Decide cannot refuse what it never sees: they are turned into kStatus with a note).
void TakeRequests(const RecordOptions& o, dds::Reader<msg::RecorderRequest>& reader,
                  BoundedQueue<Item>& queue) {
  msg::RecorderRequest r;
  while (reader.Take(r)) {
    const std::string target = r.recorder().to_string();
    if (target != o.name && target != "*") continue;
    ControlRequest c;
    c.request_id = r.request_id();
    c.reason = r.reason().to_string();
    switch (r.action()) {
      case msg::RECORDER_PAUSE:
        c.command = ControlCommand::kPause;
        break;
      case msg::RECORDER_RESUME:
        c.command = ControlCommand::kResume;
        break;
      case msg::RECORDER_SPLIT:
        c.command = ControlCommand::kSplit;
        break;
      case msg::RECORDER_SNAPSHOT:
        c.command = ControlCommand::kSnapshot;
        break;
      default:
        c.command = ControlCommand::kStatus;
        break;
    }
    Item item;
    item.log_time = static_cast<mcap::Timestamp>(dds::RealtimeNowNs());
    item.control = std::move(c);
    queue.ForcePush(std::move(item));
  }
}

// The main thread while recording (the take thread takes the samples): serves requests every
// 100 ms, publishes health and status, until the stop signal or --duration.
void RecordUntilStopped(const RecordOptions& o, dds::HealthReporter& health,
                        const StatsSource& stats, app::StopSignal& stop, BoundedQueue<Item>& queue,
                        const Writer& writer, dds::Reader<msg::RecorderRequest>& requests,
                        dds::Writer<msg::RecorderStatus>& status) {
  const auto start = Clock::now();
  std::uint64_t published_version = 0;
  auto next_status = Clock::now();
  while (!stop.WaitFor(milliseconds(100))) {
    TakeRequests(o, requests, queue);
    const auto now = Clock::now();
    if (o.duration_s > 0 && now - start >= duration<double>(o.duration_s)) break;
    if (health.Due(now)) PublishHealth(health, stats, msg::RUNNING);
    const Writer::Status w = writer.status();
    if (w.version != published_version || now >= next_status) {
      status.Write(StatusSample(o, w, *stats.counters, stats.totals()));
      published_version = w.version;
      next_status = now + std::chrono::seconds(1);
    }
  }
}

void LogTotals(const StatsSource::Totals& t, std::size_t files) {
  WMR_LOG_INFO(
      "closed %zu file(s), %llu messages; not kept: %llu DDS lost, %llu DDS rejected, %llu queue "
      "overflows, %llu seq gaps",
      files, static_cast<unsigned long long>(t.written),
      static_cast<unsigned long long>(t.dds_lost), static_cast<unsigned long long>(t.dds_rejected),
      static_cast<unsigned long long>(t.queue_overflows),
      static_cast<unsigned long long>(t.seq_gaps));
}

void WriteStatsFile(const std::string& file, const StatsSource& stats,
                    const std::vector<std::filesystem::path>& files) {
  nlohmann::json j;
  for (const auto& [k, v] : stats.Map()) j[k] = v;
  nlohmann::json paths = nlohmann::json::array();
  for (const auto& p : files) paths.push_back(p.string());
  j["files"] = paths;
  j["cpu_s"] = app::ProcessCpuSeconds().total();
  std::ofstream(file) << j.dump(2) << "\n";
}

std::vector<ChannelSpec> ChannelsOf(const std::vector<std::unique_ptr<Subscription>>& subs) {
  std::vector<ChannelSpec> channels;
  for (const auto& s : subs) channels.push_back({s->topic, s->type_name, s->profile});
  return channels;
}

// "wmr/sensor,wmr/command,...": the topics recorded, in channel order.
std::string TopicList(const std::vector<ChannelSpec>& channels) {
  std::string topic_list;
  for (const ChannelSpec& c : channels) topic_list += (topic_list.empty() ? "" : ",") + c.topic;
  return topic_list;
}

dds::ParticipantOptions ParticipantOptionsOf(const RecordOptions& o) {
  dds::ParticipantOptions po;
  po.profiles_file = o.profiles;
  po.domain_id = o.domain;
  po.security_dir = o.security_dir;
  po.security_identity = o.security_identity;
  return po;
}

int Record(const RecordOptions& o, app::StopSignal& stop) {
  dds::ParticipantFactory factory(ParticipantOptionsOf(o), [](std::string_view line) {
    WMR_LOG_INFO("%.*s", static_cast<int>(line.size()), line.data());
  });
  Doorbell doorbell;  // before the node: its readers' listeners ring it until they are deleted
  dds::Node node(factory);
  BoundedQueue<Item> queue(o.queue_capacity);
  std::vector<std::unique_ptr<Subscription>> subs = Subscribe(o, node, queue, doorbell);
  if (subs.empty()) {
    WMR_LOG_ERROR("--topics/--exclude leave no topic to record");
    return kExitBadArgs;
  }
  TakeThread take_thread(subs, doorbell);  // the queue holds what it takes until the writer runs
  dds::HealthReporter health(node, o.name, o.robot_id);

  WriterCounters counters(subs.size());
  const StatsSource stats{&subs, &queue, &counters};
  const std::vector<ChannelSpec> channels = ChannelsOf(subs);
  const std::string topic_list = TopicList(channels);
  auto requests = node.CreateReader<msg::RecorderRequest>();
  auto status = node.CreateWriter<msg::RecorderStatus>();
  auto writer = std::make_unique<Writer>(
      o, channels, SessionMetadata(o, factory.profiles().file.string(), topic_list), stats,
      counters);
  if (o.snapshot()) {
    WMR_LOG_INFO(
        "snapshot mode: keeping the last %.1f s of %s on domain %u (%s QoS) in memory; events "
        "(SIGUSR1, a request%s) write %s",
        o.snapshot_before_s, topic_list.c_str(), o.domain, o.pacing.c_str(),
        o.snapshot_on_safe_state ? ", a process entering SAFE_STATE or FAULT" : "",
        WithSuffix(o.out, "_event_NNN").c_str());
  } else {
    WMR_LOG_INFO("recording %s on domain %u (%s QoS) into %s", topic_list.c_str(), o.domain,
                 o.pacing.c_str(), writer->paths().front().c_str());
  }
  // SIGUSR1: a snapshot in snapshot mode, a split otherwise.
  stop.OnUser1([&queue, snapshot = o.snapshot()] {
    Item item;
    item.log_time = static_cast<mcap::Timestamp>(dds::RealtimeNowNs());
    item.control =
        ControlRequest{snapshot ? ControlCommand::kSnapshot : ControlCommand::kSplit, 0, "SIGUSR1"};
    queue.ForcePush(std::move(item));
  });

  std::atomic<bool> writer_failed{false};
  std::string writer_error;
  std::thread writer_thread([&] {
    try {
      writer->Run(queue);
    } catch (const std::exception& e) {
      writer_error = e.what();
      writer_failed.store(true);
      stop.Request();
    }
  });
  PublishHealth(health, stats, msg::RUNNING);
  RecordUntilStopped(o, health, stats, stop, queue, *writer, requests, status);
  stop.OnUser1({});
  take_thread.Stop();  // after one last take: nothing received from here on is recorded
  TakeRequests(o, requests, queue);
  queue.Close();
  writer_thread.join();
  if (writer_failed.load()) {
    WMR_LOG_ERROR("writing %s failed: %s", o.out.c_str(), writer_error.c_str());
    return kExitError;
  }
  LogTotals(stats.totals(), writer->paths().size());
  PublishHealth(health, stats, msg::STOPPING);
  status.Write(StatusSample(o, writer->status(), counters, stats.totals()));
  if (!o.stats_file.empty()) WriteStatsFile(o.stats_file, stats, writer->paths());
  dds::WaitForAcknowledgments(health.writer().get(), app::StopAckWait(std::chrono::seconds(1)));
  return kExitOk;
}

// What the options cannot say alone: empty if they fit together.
std::string CheckOptions(const RecordOptions& o, const CLI::App& cli) {
  const bool snapshot_options = cli.count("--snapshot-before") + cli.count("--snapshot-after") +
                                    cli.count("--snapshot-max-bytes") +
                                    cli.count("--no-trigger-on-safe-state") >
                                0;
  if (!o.snapshot() && snapshot_options) {
    return "--snapshot-before/--snapshot-after/--snapshot-max-bytes/--no-trigger-on-safe-state "
           "need --mode snapshot";
  }
  if (o.snapshot() && (o.split_bytes > 0 || o.split_seconds > 0)) {
    return "--split-bytes/--split-seconds do not apply to --mode snapshot (one file per event)";
  }
  if (o.snapshot() && o.snapshot_before_s <= 0 && o.snapshot_after_s <= 0) {
    return "--mode snapshot with --snapshot-before 0 and --snapshot-after 0 would write empty "
           "events";
  }
  if (o.name.empty() || o.name.size() > 64 || o.name == "*") {
    return "--name must be 1 to 64 characters and not \"*\" (got \"" + o.name + "\")";
  }
  return {};
}

void AddOptions(CLI::App& cli, RecordOptions& o, std::string& log_level) {
  cli.add_option("--out", o.out, "the MCAP file to write (FILE_000.mcap, ... when splitting)")
      ->required();
  cli.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232));
  cli.add_option("--profiles", o.profiles,
                 "Fast DDS XML profiles file (default: FASTRTPS_DEFAULT_PROFILES_FILE, else the "
                 "shipped loopback-only config/dds/loopback.xml)");
  app::AddSecurityOptions(cli, o.security_dir, o.security_identity);
  cli.add_option("--pacing", o.pacing, "the session's pacing: picks the QoS profiles")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  cli.add_option("--topics", o.topics, "topics to record (patterns with *; default: all)")
      ->delimiter(',');
  cli.add_option("--exclude", o.exclude, "topics not to record (patterns with *)")->delimiter(',');
  cli.add_option("--compression", o.compression, "chunk compression")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}));
  cli.add_option("--duration", o.duration_s, "stop after this many seconds")
      ->check(wmr::app::PositiveUpTo(1e6));
  cli.add_option("--split-bytes", o.split_bytes, "start a new file after this many bytes");
  cli.add_option("--split-seconds", o.split_seconds, "start a new file after this many seconds")
      ->check(wmr::app::PositiveUpTo(1e6));
  cli.add_option("--chunk-bytes", o.chunk_bytes, "close a chunk at this many uncompressed bytes")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  cli.add_option("--flush-interval", o.flush_interval_s,
                 "close the open chunk (and fdatasync) this often [s]: what a SIGKILL can lose")
      ->check(wmr::app::NumberIn(0.01, 60));
  cli.add_option("--queue-capacity", o.queue_capacity,
                 "samples the listener -> writer queue holds; beyond it samples are counted lost")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 24));
  cli.add_option("--robot-id", o.robot_id, "robot id of the recorder's own wmr/health samples");
  cli.add_option("--stats-file", o.stats_file, "write the counters here as JSON at exit");
  cli.add_option("--name", o.name,
                 "this recorder's name: the process of its wmr/health and the key of its requests "
                 "and status (wmr-hil recorder --name)");
  cli.add_option("--mode", o.mode,
                 "continuous: every sample into --out; snapshot: keep the last --snapshot-before "
                 "seconds in memory and write OUT_event_NNN.mcap on an event")
      ->check(CLI::IsMember({"continuous", "snapshot"}));
  cli.add_option("--snapshot-before", o.snapshot_before_s,
                 "snapshot mode: seconds kept in memory and written before an event")
      ->check(CLI::Range(0.0, 3600.0));
  cli.add_option("--snapshot-after", o.snapshot_after_s,
                 "snapshot mode: seconds written after an event")
      ->check(CLI::Range(0.0, 3600.0));
  cli.add_option("--snapshot-max-bytes", o.snapshot_max_bytes,
                 "snapshot mode: payload bytes the buffer holds at most (oldest dropped first)")
      ->check(CLI::Range(std::size_t{1} << 16, std::size_t{1} << 34));
  cli.add_flag("!--no-trigger-on-safe-state", o.snapshot_on_safe_state,
               "snapshot mode: a process entering SAFE_STATE or FAULT is not an event (only "
               "SIGUSR1 and requests are)");
  cli.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
}

}  // namespace
}  // namespace wmr::recorder

int main(int argc, char** argv) {
  using namespace wmr;
  app::StopSignal stop(/*take_user1=*/true);  // first: blocks the signals before any DDS thread
  CLI::App cli{
      "wmr-record: record the wmr-hil DDS topics of one domain into an MCAP file.\n"
      "SIGINT/SIGTERM (or --duration) closes the file cleanly; a SIGKILL loses at most the last\n"
      "--flush-interval of messages. SIGUSR1: a split (snapshot mode: an event file). Requests\n"
      "on wmr/recorder/request (wmr-hil recorder): pause, resume, split, snapshot, status.\n"
      "Exit codes: 0 done, 1 error, 2 bad arguments."};
  recorder::RecordOptions o;
  std::string log_level = "info";
  recorder::AddOptions(cli, o, log_level);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : recorder::kExitBadArgs;
  }
  app::InitLog("wmr-record", app::ParseLogLevel(log_level));
  if (const std::string problem = recorder::CheckOptions(o, cli); !problem.empty()) {
    WMR_LOG_ERROR("%s", problem.c_str());
    return recorder::kExitBadArgs;
  }
  wmr::dds::ExitProcess(
      app::RunNode([&] { return recorder::Record(o, stop); }, recorder::kExitError));
}
