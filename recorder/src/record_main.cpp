// wmr-record: joins a DDS domain, subscribes to the wmr-hil topics and writes them into one MCAP
// file (or a numbered series of files). See recorder/README.md.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "schema_idl.hpp"
#include "wmr/app/child_process.hpp"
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
#include "wmr/recorder/seq_tracker.hpp"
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
};

// One sample on its way from a listener thread to the writer thread.
struct Item {
  std::size_t channel = 0;  // index into the channel table
  std::uint32_t sequence = 0;
  mcap::Timestamp log_time = 0;
  mcap::Timestamp publish_time = 0;
  std::vector<std::byte> data;
};

template <class T>
concept HasSeq = requires(const T& t) {
  t.seq();
};

// One subscribed topic: its reader, the take -> serialize -> enqueue path and its counters.
class Subscription {
 public:
  virtual ~Subscription() = default;
  virtual void Drain() = 0;
  virtual dds::EndpointCounts dds_counts() const = 0;
  // Stops taking samples (they are neither recorded nor counted as lost from now on).
  void Stop() {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  SeqCounts seq_counts() const {
    std::lock_guard lock(mutex_);
    return seq_.counts();
  }
  std::uint64_t queue_overflows() const { return queue_overflows_.load(); }
  std::uint64_t serialize_failures() const { return serialize_failures_.load(); }

  std::string topic, type_name, profile;

 protected:
  mutable std::mutex mutex_;  // Drain may run on several Fast DDS threads and the main thread
  bool stopped_ = false;
  std::atomic<bool> ready_{false};
  SeqTracker seq_;
  std::uint32_t counter_ = 0;  // MCAP sequence for types without seq
  std::atomic<std::uint64_t> queue_overflows_{0};
  std::atomic<std::uint64_t> serialize_failures_{0};
};

template <class T>
class TypedSubscription final : public Subscription {
 public:
  TypedSubscription(dds::Node& node, dds::QosVariant variant, std::size_t channel,
                    BoundedQueue<Item>& queue)
      : channel_(channel), queue_(queue) {
    topic = std::string(dds::TopicTraits<T>::kTopic);
    type_name = TypeName<T>();
    profile = dds::ProfileName<T>(dds::EndpointRole::kReader, variant);
    auto on_event = [](const dds::EndpointEvent& e) {
      if (e.kind == dds::EndpointEventKind::kIncompatibleQos) {
        WMR_LOG_WARN("%.*s: a writer has incompatible QoS (is --pacing the session's?)",
                     static_cast<int>(e.topic.size()), e.topic.data());
      }
    };
    // Fast DDS calls on_data_available holding the reader's own mutex, and take() needs that
    // mutex: the listener must not wait for mutex_ while the main thread holds it in take(), or
    // the two deadlock (ABBA). It tries the lock instead; when the main thread holds it, that
    // thread is taking the samples anyway, and its 100 ms drain catches any it just missed.
    dds::Reader<T> reader = node.CreateReader<T>(variant, on_event, [this] {
      if (!ready_.load(std::memory_order_acquire)) return;
      std::unique_lock lock(mutex_, std::try_to_lock);
      if (lock.owns_lock()) DrainLocked();
    });
    {
      std::lock_guard lock(mutex_);
      reader_ = reader;
    }
    ready_.store(true, std::memory_order_release);
  }

  // From the main thread: waits for a listener thread that is draining.
  void Drain() override {
    std::lock_guard lock(mutex_);
    DrainLocked();
  }

 private:
  void DrainLocked() {
    if (stopped_) return;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader_.Take(sample_, &info)) {
      Item item;
      item.channel = channel_;
      const std::int64_t rx = info.reception_timestamp.to_ns();
      // The reception time, but never before the previous message of this channel: a sample
      // repaired after a lost datagram is received after later ones yet delivered (and written)
      // before them, and wmr-replay publishes by log time, so a channel's log times must follow
      // its delivery order (seq order for the reliable topics).
      item.log_time = std::max(static_cast<mcap::Timestamp>(rx > 0 ? rx : dds::RealtimeNowNs()),
                               last_log_time_);
      last_log_time_ = item.log_time;
      const std::int64_t src = info.source_timestamp.to_ns();
      item.publish_time = static_cast<mcap::Timestamp>(src > 0 ? src : 0);
      if constexpr (HasSeq<T>) {
        seq_.Add(sample_.robot_id(), sample_.seq());
        item.sequence = static_cast<std::uint32_t>(sample_.seq());
      } else {
        seq_.Add(sample_.robot_id(), counter_);  // received count only: no gaps possible
        item.sequence = counter_++;
      }
      item.data = SerializeCdr(sample_);
      if (item.data.empty()) {
        serialize_failures_.fetch_add(1);
        continue;
      }
      if (!queue_.TryPush(std::move(item))) queue_overflows_.fetch_add(1);
    }
  }

 public:
  dds::EndpointCounts dds_counts() const override { return reader_.status().counts(); }

 private:
  std::size_t channel_;
  BoundedQueue<Item>& queue_;
  dds::Reader<T> reader_;
  T sample_;
  mcap::Timestamp last_log_time_ = 0;  // guarded by mutex_, as the take
};

// All the counters of the recording, as written into the "wmr.recorder.stats" metadata.
struct StatsSource {
  const std::vector<std::unique_ptr<Subscription>>* subscriptions = nullptr;
  const BoundedQueue<Item>* queue = nullptr;
  const std::vector<std::atomic<std::uint64_t>>* written = nullptr;

  struct Totals {
    std::uint64_t received = 0, written = 0, dds_lost = 0, dds_rejected = 0, queue_overflows = 0,
                  seq_gaps = 0, serialize_failures = 0, deadline_missed = 0, writers_lost = 0;
  };

  Totals totals() const {
    Totals t;
    for (std::size_t i = 0; i < subscriptions->size(); ++i) {
      const auto& s = *(*subscriptions)[i];
      const auto dc = s.dds_counts();
      t.received += s.seq_counts().received;
      t.written += (*written)[i].load();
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
      m[p + "written"] = std::to_string((*written)[i].load());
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
    m["total.dds_samples_lost"] = std::to_string(t.dds_lost);
    m["total.dds_samples_rejected"] = std::to_string(t.dds_rejected);
    m["total.queue_overflows"] = std::to_string(t.queue_overflows);
    m["total.seq_gaps"] = std::to_string(t.seq_gaps);
    m["total.serialize_failures"] = std::to_string(t.serialize_failures);
    m["queue.capacity"] = std::to_string(queue->capacity());
    m["queue.high_water"] = std::to_string(queue->high_water());
    return m;
  }
};

struct ChannelSpec {
  std::string topic, type_name, profile;
};

// The MCAP output: one file, or FILE_000.mcap, FILE_001.mcap, ... when splitting. Used by the
// writer thread only.
class OutputFiles {
 public:
  OutputFiles(const RecordOptions& o, std::vector<ChannelSpec> channels, mcap::KeyValueMap session,
              StatsSource stats)
      : o_(o), channels_(std::move(channels)), session_(std::move(session)), stats_(stats) {
    Open();
  }

  void Write(const Item& item) {
    if (NeedSplit()) {
      Finish(false);
      ++index_;
      Open();
    }
    writer_->Write({.channel_id = channel_ids_[item.channel],
                    .sequence = item.sequence,
                    .log_time = item.log_time,
                    .publish_time = item.publish_time,
                    .data = item.data});
  }
  void CloseChunk() { writer_->CloseChunk(); }
  // Writes the stats metadata and the summary and closes the current file.
  void Finish(bool last) {
    mcap::KeyValueMap m = stats_.Map();
    m["file_index"] = std::to_string(index_);
    m["last_file"] = last ? "true" : "false";
    writer_->WriteMetadata("wmr.recorder.stats", m);
    writer_->Close();
    writer_.reset();
    sink_.reset();
  }
  std::size_t files() const noexcept { return index_ + 1; }
  const std::vector<std::filesystem::path>& paths() const noexcept { return paths_; }

 private:
  bool NeedSplit() const {
    // Message bytes only: the file's own start (every schema holds all of wmr.idl, 7 of them
    // since issue 15: 68 KB) would otherwise split a file per message below that size.
    if (o_.split_bytes > 0 && writer_->bytes_written() - start_bytes_ >= o_.split_bytes) {
      return true;
    }
    return o_.split_seconds > 0 && Clock::now() - opened_ >= duration<double>(o_.split_seconds);
  }

  std::filesystem::path PathOf(std::size_t index) const {
    if (o_.split_bytes == 0 && o_.split_seconds <= 0) return o_.out;
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "_%03zu", index);
    std::filesystem::path p = o_.out;
    const std::string ext = p.extension().string().empty() ? ".mcap" : p.extension().string();
    return p.replace_extension().concat(suffix).concat(ext);
  }

  void Open() {
    const std::filesystem::path path = PathOf(index_);
    paths_.push_back(path);
    sink_ = std::make_unique<mcap::FileSink>(path);
    mcap::WriterOptions wo;
    wo.profile = "";
    wo.compression = o_.compression == "none"  ? mcap::Compression::kNone
                     : o_.compression == "lz4" ? mcap::Compression::kLz4
                                               : mcap::Compression::kZstd;
    wo.chunk_size_bytes = o_.chunk_bytes;
    wo.chunk_log_time_threshold =
        milliseconds(static_cast<std::int64_t>(o_.flush_interval_s * 1e3));
    writer_ = std::make_unique<mcap::McapWriter>(*sink_, wo);
    std::vector<std::pair<std::string, std::uint16_t>> schemas;
    channel_ids_.clear();
    for (const ChannelSpec& c : channels_) {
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
           {"qos_variant", o_.pacing},
           {"payload", "SerializedPayload_t: 4-byte encapsulation header + CDR"}}));
    }
    mcap::KeyValueMap session = session_;
    session["file_index"] = std::to_string(index_);
    writer_->WriteMetadata("wmr.recorder.session", session);
    writer_->CloseChunk();  // flushes: the header, schemas and channels are durable now
    start_bytes_ = writer_->bytes_written();
    opened_ = Clock::now();
  }

  const RecordOptions& o_;
  std::vector<ChannelSpec> channels_;
  mcap::KeyValueMap session_;
  StatsSource stats_;
  std::size_t index_ = 0;
  std::vector<std::filesystem::path> paths_;
  std::unique_ptr<mcap::FileSink> sink_;
  std::unique_ptr<mcap::McapWriter> writer_;
  std::vector<std::uint16_t> channel_ids_;
  Clock::time_point opened_;
  std::uint64_t start_bytes_ = 0;  // bytes_written() once the file's start was written
};

template <class T>
void MaybeSubscribe(const TopicFilter& filter, dds::Node& node, dds::QosVariant v,
                    BoundedQueue<Item>& queue, std::vector<std::unique_ptr<Subscription>>& subs) {
  if (!filter.Accepts(dds::TopicTraits<T>::kTopic)) return;
  subs.push_back(std::make_unique<TypedSubscription<T>>(node, v, subs.size(), queue));
}

std::vector<std::unique_ptr<Subscription>> Subscribe(const RecordOptions& o, dds::Node& node,
                                                     BoundedQueue<Item>& queue) {
  const TopicFilter filter(o.topics, o.exclude);
  const dds::QosVariant variant =
      o.pacing == "lockstep" ? dds::QosVariant::kLockstep : dds::QosVariant::kDefault;
  std::vector<std::unique_ptr<Subscription>> subs;
  MaybeSubscribe<msg::SensorSample>(filter, node, variant, queue, subs);
  MaybeSubscribe<msg::Command>(filter, node, variant, queue, subs);
  MaybeSubscribe<msg::GroundTruth>(filter, node, variant, queue, subs);
  MaybeSubscribe<msg::ControllerState>(filter, node, variant, queue, subs);
  MaybeSubscribe<msg::Health>(filter, node, variant, queue, subs);
  MaybeSubscribe<msg::ParameterRequest>(filter, node, variant, queue, subs);  // issue 15
  MaybeSubscribe<msg::ParameterAnswer>(filter, node, variant, queue, subs);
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
          {"start_realtime_ns", std::to_string(dds::RealtimeNowNs())},
          {"log_time", "reception time, CLOCK_REALTIME ns"},
          {"publish_time", "writer's source timestamp, ns"}};
}

// The writer thread's body, the only user of the MCAP writer: writes the queue's batches and
// closes a chunk every flush interval until the queue is closed and empty, then finishes the last
// file. Throws on a write error.
void WriteQueue(OutputFiles& files, BoundedQueue<Item>& queue,
                std::vector<std::atomic<std::uint64_t>>& written, double flush_interval_s) {
  const auto interval = std::chrono::duration_cast<nanoseconds>(duration<double>(flush_interval_s));
  auto next_flush = Clock::now() + interval;
  std::vector<Item> batch;
  while (true) {
    const auto now = Clock::now();
    if (now >= next_flush) {
      files.CloseChunk();  // the wall-clock bound on what a SIGKILL loses
      next_flush += interval;
      if (next_flush < now) next_flush = now + interval;  // stalled: do not burst
      continue;
    }
    // Wakes every 5 ms at most (or when a quarter of the queue is full): one batch a wake.
    if (queue.PopBatch(batch, std::min<nanoseconds>(next_flush - now, milliseconds(5))) > 0) {
      for (const Item& item : batch) {
        files.Write(item);
        written[item.channel].fetch_add(1, std::memory_order_relaxed);
      }
    } else if (queue.closed_and_empty()) {
      break;
    }
  }
  files.Finish(true);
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

// The main thread while recording: drains the readers every 100 ms and publishes health, until
// the stop signal or --duration.
void RecordUntilStopped(const RecordOptions& o, std::vector<std::unique_ptr<Subscription>>& subs,
                        dds::HealthReporter& health, const StatsSource& stats,
                        app::StopSignal& stop) {
  const auto start = Clock::now();
  while (!stop.WaitFor(milliseconds(100))) {
    for (auto& s : subs) s->Drain();  // catches a notification missed during set-up
    const auto now = Clock::now();
    if (o.duration_s > 0 && now - start >= duration<double>(o.duration_s)) break;
    if (health.Due(now)) PublishHealth(health, stats, msg::RUNNING);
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
  dds::Node node(factory);
  BoundedQueue<Item> queue(o.queue_capacity);
  std::vector<std::unique_ptr<Subscription>> subs = Subscribe(o, node, queue);
  if (subs.empty()) {
    WMR_LOG_ERROR("--topics/--exclude leave no topic to record");
    return kExitBadArgs;
  }
  dds::HealthReporter health(node, "wmr-record", o.robot_id);

  std::vector<std::atomic<std::uint64_t>> written(subs.size());
  const StatsSource stats{&subs, &queue, &written};
  const std::vector<ChannelSpec> channels = ChannelsOf(subs);
  const std::string topic_list = TopicList(channels);
  auto files = std::make_unique<OutputFiles>(
      o, channels, SessionMetadata(o, factory.profiles().file.string(), topic_list), stats);
  WMR_LOG_INFO("recording %s on domain %u (%s QoS) into %s", topic_list.c_str(), o.domain,
               o.pacing.c_str(), files->paths().front().c_str());

  std::atomic<bool> writer_failed{false};
  std::string writer_error;
  std::thread writer_thread([&] {
    try {
      WriteQueue(*files, queue, written, o.flush_interval_s);
    } catch (const std::exception& e) {
      writer_error = e.what();
      writer_failed.store(true);
      stop.Request();
    }
  });
  PublishHealth(health, stats, msg::RUNNING);
  RecordUntilStopped(o, subs, health, stats, stop);
  for (auto& s : subs) {
    s->Drain();
    s->Stop();
  }
  queue.Close();
  writer_thread.join();
  if (writer_failed.load()) {
    WMR_LOG_ERROR("writing %s failed: %s", o.out.c_str(), writer_error.c_str());
    return kExitError;
  }
  LogTotals(stats.totals(), files->files());
  PublishHealth(health, stats, msg::STOPPING);
  if (!o.stats_file.empty()) WriteStatsFile(o.stats_file, stats, files->paths());
  dds::WaitForAcknowledgments(health.writer().get(), app::StopAckWait(std::chrono::seconds(1)));
  return kExitOk;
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
      ->check(CLI::PositiveNumber);
  cli.add_option("--split-bytes", o.split_bytes, "start a new file after this many bytes");
  cli.add_option("--split-seconds", o.split_seconds, "start a new file after this many seconds")
      ->check(CLI::PositiveNumber);
  cli.add_option("--chunk-bytes", o.chunk_bytes, "close a chunk at this many uncompressed bytes")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30));
  cli.add_option("--flush-interval", o.flush_interval_s,
                 "close the open chunk (and fdatasync) this often [s]: what a SIGKILL can lose")
      ->check(CLI::Range(0.01, 60.0));
  cli.add_option("--queue-capacity", o.queue_capacity,
                 "samples the listener -> writer queue holds; beyond it samples are counted lost")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 24));
  cli.add_option("--robot-id", o.robot_id, "robot id of the recorder's own wmr/health samples");
  cli.add_option("--stats-file", o.stats_file, "write the counters here as JSON at exit");
  cli.add_option("--log-level", log_level, "debug, info, warn or error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));
}

}  // namespace
}  // namespace wmr::recorder

int main(int argc, char** argv) {
  using namespace wmr;
  app::StopSignal stop;  // first: blocks SIGINT/SIGTERM before any DDS thread exists
  CLI::App cli{
      "wmr-record: record the wmr-hil DDS topics of one domain into an MCAP file.\n"
      "SIGINT/SIGTERM (or --duration) closes the file cleanly; a SIGKILL loses at most the last\n"
      "--flush-interval of messages. Exit codes: 0 done, 1 error, 2 bad arguments."};
  recorder::RecordOptions o;
  std::string log_level = "info";
  recorder::AddOptions(cli, o, log_level);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : recorder::kExitBadArgs;
  }
  app::InitLog("wmr-record", app::ParseLogLevel(log_level));
  wmr::dds::ExitProcess(
      app::RunNode([&] { return recorder::Record(o, stop); }, recorder::kExitError));
}
