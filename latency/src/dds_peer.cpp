#include "dds_peer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/dds/core/condition/StatusCondition.hpp>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <nlohmann/json.hpp>

#include "proc_stats.hpp"
#include "wmr/app/exit_code.hpp"
#include "wmr/app/log.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/dds/stamp.hpp"
#include "wmr/latency/latencyPubSubTypes.h"
#include "wmr/loop/periodic_executor.hpp"

namespace wmr::dds {

// The blob payloads are not topics of the running system: own topic names, the sensor/command
// endpoint profiles (the profiles are QoS only, not bound to a type).
template <>
struct TopicTraits<latency::BlobPing> {
  using PubSubType = latency::BlobPingPubSubType;
  static constexpr std::string_view kTopic = "wmr/latency/ping";
  static constexpr std::string_view kProfileStem = "wmr_sensor";
  static constexpr bool kHasLockstepVariant = true;
};
template <>
struct TopicTraits<latency::BlobEcho> {
  using PubSubType = latency::BlobEchoPubSubType;
  static constexpr std::string_view kTopic = "wmr/latency/echo";
  static constexpr std::string_view kProfileStem = "wmr_command";
  static constexpr bool kHasLockstepVariant = true;
};

// The fixed-size blobs of the data-sharing configurations: one topic pair per size.
#define WMR_LATENCY_PLAIN_TRAITS(SIZE)                                            \
  template <>                                                                     \
  struct TopicTraits<latency::PlainPing##SIZE> {                                  \
    using PubSubType = latency::PlainPing##SIZE##PubSubType;                      \
    static constexpr std::string_view kTopic = "wmr/latency/plain" #SIZE "/ping"; \
    static constexpr std::string_view kProfileStem = "wmr_sensor";                \
    static constexpr bool kHasLockstepVariant = true;                             \
  };                                                                              \
  template <>                                                                     \
  struct TopicTraits<latency::PlainEcho##SIZE> {                                  \
    using PubSubType = latency::PlainEcho##SIZE##PubSubType;                      \
    static constexpr std::string_view kTopic = "wmr/latency/plain" #SIZE "/echo"; \
    static constexpr std::string_view kProfileStem = "wmr_command";               \
    static constexpr bool kHasLockstepVariant = true;                             \
  };
WMR_LATENCY_PLAIN_TRAITS(1k)
WMR_LATENCY_PLAIN_TRAITS(16k)
WMR_LATENCY_PLAIN_TRAITS(64k)
#undef WMR_LATENCY_PLAIN_TRAITS

}  // namespace wmr::dds

namespace wmr::latency {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

template <class T>
std::uint64_t Seq(const T& sample) {
  return sample.seq();
}

struct SensorPayload {
  using Ping = msg::SensorSample;
  using Reply = msg::Command;
  // Plausible, finite readings (a robot 1 mm / 2 mm / 0.01 rad off its seam, wheels at 2 rad/s),
  // so that a real wmr-controller answering (--echo controller) runs its law, not the
  // invalid-measurement path. The size is fixed; the values cost nothing.
  static void Init(Ping& p, std::size_t /*bytes*/) {
    p.robot_id(1);
    p.e1_m(0.001);
    p.e2_m(0.002);
    p.e3_rad(0.01);
    p.pot_linear_raw(512);
    p.pot_angle_raw(512);
    p.w_rw_rad_s(2.0);
    p.w_lw_rad_s(2.0);
    p.l_m(0.05);
    p.omega_r_rad_s(0.0);
  }
  static void Stamp(Ping& p, std::uint64_t seq, std::int64_t now_ns) {
    p.seq(seq);
    p.stamp_ns(now_ns);
    p.t_s(static_cast<double>(seq % kHandshakeSeqBase) * 0.01);  // one 10 ms period per seq
  }
  static void Answer(const Ping& p, Reply& r, std::int64_t now_ns) {
    r.robot_id(p.robot_id());
    r.seq(p.seq());
    r.stamp_ns(now_ns);
  }
};

struct BlobPayload {
  using Ping = BlobPing;
  using Reply = BlobEcho;
  static void Init(Ping& p, std::size_t bytes) { p.data().assign(bytes, 0x5a); }
  static void Stamp(Ping& p, std::uint64_t seq, std::int64_t now_ns) {
    p.seq(seq);
    p.stamp_ns(now_ns);
  }
  static void Answer(const Ping& p, Reply& r, std::int64_t now_ns) {
    r.seq(p.seq());
    r.stamp_ns(now_ns);
    r.data() = p.data();  // reuses r's capacity after the first answer
  }
};

// A fixed-size blob (PlainPing1k/PlainEcho1k, ...): the whole array is the payload.
template <class PingT, class EchoT>
struct PlainPayload {
  using Ping = PingT;
  using Reply = EchoT;
  static void Init(Ping& p, std::size_t /*bytes: the type's own*/) { p.data().fill(0x5a); }
  static void Stamp(Ping& p, std::uint64_t seq, std::int64_t now_ns) {
    p.seq(seq);
    p.stamp_ns(now_ns);
  }
  static void Answer(const Ping& p, Reply& r, std::int64_t now_ns) {
    r.seq(p.seq());
    r.stamp_ns(now_ns);
    r.data() = p.data();
  }
};

// Calls f(Payload{}) with the payload type of o.payload on o.transport (CheckPayloadForTransport
// has accepted it).
template <class F>
int WithPayload(const PeerOptions& o, F&& f) {
  CheckPayloadForTransport(o.transport, o.payload);
  if (o.payload == "sensor") return f(SensorPayload{});
  if (!UsesPlainBlobs(o.transport)) return f(BlobPayload{});
  switch (ParsePayloadBytes(o.payload)) {
    case 1024:
      return f(PlainPayload<PlainPing1k, PlainEcho1k>{});
    case 16384:
      return f(PlainPayload<PlainPing16k, PlainEcho16k>{});
    default:
      return f(PlainPayload<PlainPing64k, PlainEcho64k>{});
  }
}

const char* KindName(fdds::DataSharingKind k) {
  switch (k) {
    case fdds::DataSharingKind::ON:
      return "ON";
    case fdds::DataSharingKind::OFF:
      return "OFF";
    default:
      return "AUTOMATIC";
  }
}

// The name Fast DDS 2.9 gives an endpoint's data-sharing segment in /dev/shm (its pool for a
// writer, its notification segment for a reader): fast_datasharing_<GUID prefix>_<entity id>.
std::string SegmentName(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream ss;
  ss << "fast_datasharing_" << guid.guidPrefix << "_" << guid.entityId;
  return ss.str();
}

// What this side knows of data sharing: the QoS its endpoints were created with, their segment
// names and the segments mapped in this process. Whether a direction was delivered by data
// sharing is decided from both sides' reports (orchestrator.cpp): the reader's process has
// mapped the writer's pool.
nlohmann::json DataSharingJson(const fdds::DataWriter* writer, const fdds::DataReader* reader) {
  return {{"writer_qos", KindName(writer->get_qos().data_sharing().kind())},
          {"reader_qos", KindName(reader->get_qos().data_sharing().kind())},
          {"writer_segment", SegmentName(writer->guid())},
          {"reader_segment", SegmentName(reader->guid())},
          {"mapped_segments", MappedDataSharingSegments()}};
}

template <class T>
std::uint32_t SerializedBytes(T& sample) {
  typename dds::TopicTraits<T>::PubSubType type;
  return type.getSerializedSizeProvider(&sample)();
}

dds::ParticipantFactory MakeFactory(const PeerOptions& o, std::uint32_t domain) {
  dds::ParticipantOptions po;
  po.profiles_file = o.profiles.empty()
                         ? dds::FindShippedProfilesFile(ProfilesFileName(o.transport))
                         : std::filesystem::path(o.profiles);
  po.domain_id = domain;
  po.security_dir = o.security_dir;
  po.security_identity = o.security_identity;
  return dds::ParticipantFactory(po, [](std::string_view line) {
    WMR_LOG_INFO("%.*s", static_cast<int>(line.size()), line.data());
  });
}

// A WaitSet on a reader's DATA_AVAILABLE status.
class DataWaitSet {
 public:
  explicit DataWaitSet(fdds::DataReader* reader) : condition_(reader->get_statuscondition()) {
    condition_.set_enabled_statuses(fdds::StatusMask::data_available());
    if (waitset_.attach_condition(condition_) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("cannot attach the reader's status condition to a WaitSet");
    }
  }
  ~DataWaitSet() { waitset_.detach_condition(condition_); }
  DataWaitSet(const DataWaitSet&) = delete;
  DataWaitSet& operator=(const DataWaitSet&) = delete;
  // True if data is available (false on timeout).
  bool Wait(std::chrono::nanoseconds timeout) {
    const auto ns = std::max<std::int64_t>(timeout.count(), 0);
    active_.clear();
    return waitset_.wait(active_, eprosima::fastrtps::Duration_t(
                                      static_cast<std::int32_t>(ns / 1'000'000'000),
                                      static_cast<std::uint32_t>(ns % 1'000'000'000))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

 private:
  fdds::StatusCondition& condition_;
  fdds::WaitSet waitset_;
  fdds::ConditionSeq active_;
};

std::chrono::nanoseconds Seconds(double s) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(s * 1e9));
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  if (path.empty()) return;
  std::ofstream out(path);
  out << j.dump(1) << '\n';
  if (!out) throw std::runtime_error("cannot write " + path);
}

// ---------------------------------------------------------------------------------------------
// ping

template <class Payload>
class PingRun {
 public:
  using P = typename Payload::Ping;
  using R = typename Payload::Reply;

  explicit PingRun(const PeerOptions& o)
      : o_(o),
        total_(o.warmup + o.count),
        send_ns_(total_, 0),
        rtt_ns_(total_, -1),
        chain_(o.mode == "afap" && o.dispatch == "listener") {
    Payload::Init(ping_, ParsePayloadBytes(o.payload));
  }

  int Run() {
    dds::Node node(MakeFactory(o_, o_.domain));
    writer_ = node.CreateWriterWithProfile<P>(ProfileFor("wmr_sensor", o_.reliability, "writer"));
    const bool listener = o_.dispatch == "listener";
    reader_ = node.CreateReaderWithProfile<R>(ProfileFor("wmr_command", o_.reliability, "reader"),
                                              {}, [this, listener] {
                                                if (listener && ready_.load()) OnReplies();
                                              });
    std::unique_ptr<DataWaitSet> waitset;
    if (!listener) waitset = std::make_unique<DataWaitSet>(reader_.get());
    ready_ = true;

    const auto startup = std::chrono::milliseconds(static_cast<int>(o_.startup_timeout_s * 1e3));
    if (!writer_.WaitForMatched(1, startup) || !reader_.WaitForMatched(1, startup)) {
      WMR_LOG_ERROR("no echo matched within %.1f s", o_.startup_timeout_s);
      return wmr::app::ToInt(wmr::app::ExitCode::kMissingPeer);
    }
    if (!Handshake(waitset.get())) {
      WMR_LOG_ERROR("the echo did not answer within %.1f s", o_.startup_timeout_s);
      return wmr::app::ToInt(wmr::app::ExitCode::kMissingPeer);
    }
    // Matched and answered: every data-sharing segment this side will use is mapped by now.
    const nlohmann::json datasharing = DataSharingJson(writer_.get(), reader_.get());
    const std::uint64_t dl0 = DeadlineMisses();
    const NetCounters net0 = ReadNetCounters();
    const CpuTimes cpu0 = ProcessCpu();
    const std::int64_t t0 = dds::MonotonicNowNs();
    loop::ExecutorStats loop_stats;
    if (o_.mode == "afap") {
      if (chain_) {
        RunChained();
      } else {
        RunWaitSet(*waitset);
      }
    } else {
      loop_stats = RunRate(waitset.get());
    }
    // rate: the window ends with the last ping's slot, before the drain for late answers (a
    // drain of up to reply_timeout without traffic would count deadline misses of its own).
    const std::int64_t t1 = o_.mode == "afap" ? dds::MonotonicNowNs() : rate_end_ns_;
    const CpuTimes cpu1 = o_.mode == "afap" ? ProcessCpu() : rate_end_cpu_;
    const std::uint64_t dl1 = o_.mode == "afap" ? DeadlineMisses() : rate_end_dl_;
    const NetCounters net1 = ReadNetCounters();
    ready_ = false;

    std::vector<std::int64_t> measured;
    {
      std::lock_guard lock(mutex_);
      for (std::uint64_t k = o_.warmup; k < total_; ++k) {
        if (rtt_ns_[k] >= 0) measured.push_back(rtt_ns_[k]);
      }
    }
    const double wall_s = static_cast<double>(t1 - t0) / 1e9;
    nlohmann::json j{{"payload_bytes", SerializedBytes(ping_)},
                     {"sent", o_.count},
                     {"received", measured.size()},
                     {"lost", o_.count - measured.size()},
                     {"warmup", o_.warmup},
                     {"reply_timeouts", timeouts_},
                     {"wall_s", wall_s},
                     {"cpu", CpuJson(cpu0, cpu1, wall_s)},
                     {"deadline_misses", dl1 - dl0},
                     {"loop", {{"overruns", loop_stats.overruns}, {"skipped", loop_stats.skipped}}},
                     {"datasharing", datasharing},
                     {"net", NetJson(net0, net1)},
                     {"rtt_ns", measured}};
    WriteJson(o_.out, j);
    WMR_LOG_INFO("%zu of %llu round trips in %.2f s", measured.size(),
                 static_cast<unsigned long long>(o_.count), wall_s);
    return 0;
  }

 private:
  static constexpr std::uint64_t kDone = ~0ULL;

  std::uint64_t DeadlineMisses() const {
    return writer_.status().deadline_missed() + reader_.status().deadline_missed();
  }

  // Caller holds mutex_.
  void SendLocked(std::uint64_t seq) {
    const std::int64_t now = dds::MonotonicNowNs();
    Payload::Stamp(ping_, seq, now);
    if (seq < total_) send_ns_[seq] = now;
    writer_.Write(ping_);
  }

  // Takes every available answer: on the listener thread, the WaitSet thread or the main thread.
  void OnReplies() {
    while (reader_.Take(reply_)) {
      const std::int64_t now = dds::MonotonicNowNs();
      const std::uint64_t seq = Seq(reply_);
      std::lock_guard lock(mutex_);
      if (seq >= kHandshakeSeqBase) {
        handshake_ok_ = true;
      } else if (seq < total_) {
        if (rtt_ns_[seq] < 0) rtt_ns_[seq] = now - send_ns_[seq];
        ++received_;
        if (chain_ && seq == outstanding_) {
          outstanding_ = seq + 1 < total_ ? seq + 1 : kDone;
          if (outstanding_ != kDone) SendLocked(outstanding_);
        }
      }
      cv_.notify_all();
    }
  }

  // Pings from the handshake range every 50 ms until one answer comes back: both directions are
  // matched on both sides (discovery is not symmetric in time).
  bool Handshake(DataWaitSet* waitset) {
    const auto end = Clock::now() + Seconds(o_.startup_timeout_s);
    for (std::uint64_t i = 0; Clock::now() < end; ++i) {
      std::unique_lock lock(mutex_);
      SendLocked(kHandshakeSeqBase + i);
      if (waitset != nullptr) {
        lock.unlock();
        if (waitset->Wait(std::chrono::milliseconds(50))) OnReplies();
        lock.lock();
      } else {
        cv_.wait_for(lock, std::chrono::milliseconds(50), [&] { return handshake_ok_; });
      }
      if (handshake_ok_) {
        lock.unlock();
        // Let the answers to the other handshake pings go by; they are ignored.
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (waitset != nullptr) OnReplies();
        return true;
      }
    }
    return false;
  }

  // afap + listener: the reply listener writes the next ping; this thread only steps past a
  // ping whose answer did not come within reply_timeout (lost).
  void RunChained() {
    const auto deadline = Clock::now() + Seconds(o_.max_seconds);
    std::unique_lock lock(mutex_);
    outstanding_ = 0;
    SendLocked(0);
    while (outstanding_ != kDone && Clock::now() < deadline) {
      const std::uint64_t before = outstanding_;
      if (!cv_.wait_for(lock, Seconds(o_.reply_timeout_s),
                        [&] { return outstanding_ != before; })) {
        ++timeouts_;
        outstanding_ = before + 1 < total_ ? before + 1 : kDone;
        if (outstanding_ != kDone) SendLocked(outstanding_);
      }
    }
  }

  // afap + waitset: write, then wait on the WaitSet on this thread until the answer is taken.
  void RunWaitSet(DataWaitSet& waitset) {
    const auto deadline = Clock::now() + Seconds(o_.max_seconds);
    for (std::uint64_t k = 0; k < total_ && Clock::now() < deadline; ++k) {
      {
        std::lock_guard lock(mutex_);
        SendLocked(k);
      }
      const auto give_up = Clock::now() + Seconds(o_.reply_timeout_s);
      while (rtt_ns_[k] < 0) {  // only this thread writes rtt_ns_ here
        const auto left = give_up - Clock::now();
        if (left <= std::chrono::nanoseconds::zero()) {
          ++timeouts_;
          break;
        }
        if (waitset.Wait(left)) OnReplies();
      }
    }
  }

  // rate: a PeriodicExecutor on absolute deadlines writes; the listener or a WaitSet thread takes.
  loop::ExecutorStats RunRate(DataWaitSet* waitset) {
    std::atomic<bool> stop{false};
    std::thread receiver;
    if (waitset != nullptr) {
      receiver = std::thread([&] {
        while (!stop.load()) {
          if (waitset->Wait(std::chrono::milliseconds(100))) OnReplies();
        }
      });
    }
    loop::WallClockPacer pacer;
    loop::ExecutorOptions eo;
    eo.period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / o_.rate_hz));
    eo.minimal_timer_slack = true;
    loop::PeriodicExecutor executor(pacer, eo);
    std::uint64_t next = 0;
    const auto deadline = Clock::now() + Seconds(o_.max_seconds);
    executor.Run([&](const loop::CycleInfo&) {
      {
        std::lock_guard lock(mutex_);
        SendLocked(next++);
      }
      return next >= total_ || Clock::now() >= deadline ? loop::CycleResult::kStop
                                                        : loop::CycleResult::kContinue;
    });
    {
      std::unique_lock lock(mutex_);
      // The last answer is due one round trip after the last slot; give it a period at least.
      cv_.wait_for(lock, eo.period + std::chrono::milliseconds(5),
                   [&] { return received_ >= next; });
    }
    rate_end_ns_ = dds::MonotonicNowNs();
    rate_end_cpu_ = ProcessCpu();
    rate_end_dl_ = DeadlineMisses();
    {
      std::unique_lock lock(mutex_);
      cv_.wait_for(lock, Seconds(o_.reply_timeout_s), [&] { return received_ >= next; });
    }
    stop = true;
    if (receiver.joinable()) receiver.join();
    return executor.stats();
  }

  const PeerOptions& o_;
  const std::uint64_t total_;
  dds::Writer<P> writer_;
  dds::Reader<R> reader_;
  std::atomic<bool> ready_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  P ping_{};                           // guarded by mutex_
  R reply_{};                          // used by the one thread that takes at a time
  std::vector<std::int64_t> send_ns_;  // guarded by mutex_
  std::vector<std::int64_t> rtt_ns_;   // guarded by mutex_
  std::uint64_t received_ = 0;         // guarded by mutex_
  std::uint64_t outstanding_ = kDone;  // guarded by mutex_
  std::uint64_t timeouts_ = 0;
  bool handshake_ok_ = false;  // guarded by mutex_
  const bool chain_;
  std::int64_t rate_end_ns_ = 0;
  CpuTimes rate_end_cpu_{};
  std::uint64_t rate_end_dl_ = 0;
};

// ---------------------------------------------------------------------------------------------
// echo

template <class Payload>
class EchoRun {
 public:
  using P = typename Payload::Ping;
  using R = typename Payload::Reply;

  explicit EchoRun(const PeerOptions& o) : o_(o) {}

  int Run(app::StopSignal& stop) {
    {
      dds::Node node(MakeFactory(o_, o_.domain));
      writer_ =
          node.CreateWriterWithProfile<R>(ProfileFor("wmr_command", o_.reliability, "writer"));
      const bool listener = o_.dispatch == "listener";
      reader_ = node.CreateReaderWithProfile<P>(ProfileFor("wmr_sensor", o_.reliability, "reader"),
                                                {}, [this, listener] {
                                                  if (listener && ready_.load()) OnPings();
                                                });
      ready_ = true;
      WMR_LOG_INFO("echo ready (%s, %s, %s, payload %s, domain %u)", o_.transport.c_str(),
                   o_.reliability.c_str(), o_.dispatch.c_str(), o_.payload.c_str(), o_.domain);
      if (listener) {
        stop.WaitFor(Seconds(o_.max_seconds));
      } else {
        DataWaitSet waitset(reader_.get());
        const auto deadline = Clock::now() + Seconds(o_.max_seconds);
        while (!stop.requested() && Clock::now() < deadline) {
          if (waitset.Wait(std::chrono::milliseconds(100))) OnPings();
        }
      }
      ready_ = false;
    }  // the Node (and its listener thread) is gone: the counters below are ours alone
    const double wall_s = static_cast<double>(last_ns_ - first_ns_) / 1e9;
    WriteJson(o_.out, {{"echoed", echoed_},
                       {"wall_s", wall_s},
                       {"cpu", CpuJson(first_cpu_, last_cpu_, wall_s)},
                       {"deadline_misses", last_dl_ - first_dl_},
                       {"datasharing", datasharing_}});
    return 0;
  }

 private:
  // Answers every available ping. The CPU time and deadline counters are read after the answer
  // is written, so they delay the next ping's answer, not this one.
  void OnPings() {
    while (reader_.Take(ping_)) {
      Payload::Answer(ping_, reply_, dds::MonotonicNowNs());
      writer_.Write(reply_);
      if (Seq(ping_) >= kHandshakeSeqBase) {
        // Handshake pings are not measured: the place to look at /proc/self/maps (the ping is
        // matched and sending, so this reader has mapped the ping's pool if it data-shares).
        datasharing_ = DataSharingJson(writer_.get(), reader_.get());
        continue;
      }
      const std::int64_t now = dds::MonotonicNowNs();
      const CpuTimes cpu = ProcessCpu();
      const std::uint64_t dl =
          writer_.status().deadline_missed() + reader_.status().deadline_missed();
      if (echoed_++ == 0) {
        first_ns_ = now;
        first_cpu_ = cpu;
        first_dl_ = dl;
      }
      last_ns_ = now;
      last_cpu_ = cpu;
      last_dl_ = dl;
    }
  }

  const PeerOptions& o_;
  dds::Writer<R> writer_;
  dds::Reader<P> reader_;
  std::atomic<bool> ready_{false};
  P ping_{};
  R reply_{};
  std::uint64_t echoed_ = 0;
  std::int64_t first_ns_ = 0;
  std::int64_t last_ns_ = 0;
  CpuTimes first_cpu_{};
  CpuTimes last_cpu_{};
  std::uint64_t first_dl_ = 0;
  std::uint64_t last_dl_ = 0;
  nlohmann::json datasharing_;  // null until the first handshake ping
};

// ---------------------------------------------------------------------------------------------
// relay

// One link of a chain: takes the pings on domain o.domain (the ping's side) and writes them on
// o.to_domain (the echo's side), and the answers the other way, each from the listener of the
// reader that took it (no thread hand-off), with the same endpoint profiles as ping and echo.
template <class Payload>
class RelayRun {
 public:
  using P = typename Payload::Ping;
  using R = typename Payload::Reply;

  explicit RelayRun(const PeerOptions& o) : o_(o) {}

  int Run(app::StopSignal& stop) {
    {
      dds::Node up(MakeFactory(o_, o_.domain));
      dds::Node down(MakeFactory(o_, o_.to_domain));
      down_writer_ =
          down.CreateWriterWithProfile<P>(ProfileFor("wmr_sensor", o_.reliability, "writer"));
      up_writer_ =
          up.CreateWriterWithProfile<R>(ProfileFor("wmr_command", o_.reliability, "writer"));
      up_reader_ = up.CreateReaderWithProfile<P>(ProfileFor("wmr_sensor", o_.reliability, "reader"),
                                                 {}, [this] {
                                                   if (ready_.load()) ForwardPings();
                                                 });
      down_reader_ = down.CreateReaderWithProfile<R>(
          ProfileFor("wmr_command", o_.reliability, "reader"), {}, [this] {
            if (ready_.load()) ForwardReplies();
          });
      ready_ = true;
      WMR_LOG_INFO("relay ready: domain %u <-> %u", o_.domain, o_.to_domain);
      stop.WaitFor(Seconds(o_.max_seconds));
      ready_ = false;
    }
    WriteJson(o_.out, {{"pings", pings_.load()}, {"replies", replies_.load()}});
    return 0;
  }

 private:
  void ForwardPings() {
    std::lock_guard lock(ping_mutex_);
    while (up_reader_.Take(ping_)) {
      down_writer_.Write(ping_);
      pings_.fetch_add(1);
    }
  }
  void ForwardReplies() {
    std::lock_guard lock(reply_mutex_);
    while (down_reader_.Take(reply_)) {
      up_writer_.Write(reply_);
      replies_.fetch_add(1);
    }
  }

  const PeerOptions& o_;
  dds::Writer<P> down_writer_;
  dds::Writer<R> up_writer_;
  dds::Reader<P> up_reader_;
  dds::Reader<R> down_reader_;
  std::atomic<bool> ready_{false};
  std::mutex ping_mutex_;  // a listener may run on more than one Fast DDS thread
  std::mutex reply_mutex_;
  P ping_{};   // guarded by ping_mutex_
  R reply_{};  // guarded by reply_mutex_
  std::atomic<std::uint64_t> pings_{0};
  std::atomic<std::uint64_t> replies_{0};
};

}  // namespace

std::size_t PingSerializedBytes(const std::string& payload) {
  if (payload == "sensor") {
    SensorPayload::Ping p;
    SensorPayload::Init(p, 0);
    return SerializedBytes(p);
  }
  BlobPayload::Ping p;
  BlobPayload::Init(p, ParsePayloadBytes(payload));
  return SerializedBytes(p);
}

int RunDdsPing(const PeerOptions& o) {
  return WithPayload(o, [&](auto payload) { return PingRun<decltype(payload)>(o).Run(); });
}

int RunDdsRelay(const PeerOptions& o, app::StopSignal& stop) {
  return WithPayload(o, [&](auto payload) { return RelayRun<decltype(payload)>(o).Run(stop); });
}

int RunDdsEcho(const PeerOptions& o, app::StopSignal& stop) {
  return WithPayload(o, [&](auto payload) { return EchoRun<decltype(payload)>(o).Run(stop); });
}

}  // namespace wmr::latency
