// The bare Fast DDS baseline of wmr-latency: a ping-pong with no wmr-hil code in it (only the
// types fastddsgen generates from idl/wmr.idl and latency/latency.idl), following
// bench/dds_pingpong.cpp. It loads the same XML file, creates its participant with
// create_participant_with_profile("wmr_participant") and its endpoints with the same endpoint
// profiles as wmr-latency; both sides answer / chain from on_data_available, like wmr-latency's
// listener dispatch. Started by `wmr-latency --baselines`:
//   wmr-latency-bare-dds pong --profiles F --domain D --reliability R --payload P --out F ...
//   wmr-latency-bare-dds ping --profiles F --domain D --reliability R --payload P --count N ...
// With --plain-blobs 1 (the data-sharing configurations) a blob payload of 1k, 16k or 64k is the
// fixed-size PlainPing/PlainEcho type of that size.
// pong runs until SIGTERM/SIGINT (taken with sigtimedwait, no handler) or --max-seconds.

#include <signal.h>
#include <sys/resource.h>
#include <time.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "wmr/latency/latencyPubSubTypes.h"
#include "wmr/msg/wmrPubSubTypes.h"

using namespace eprosima::fastdds::dds;

namespace {

constexpr std::uint64_t kHandshake = 1ULL << 62;
constexpr std::uint64_t kDone = ~0ULL;

std::int64_t NowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

nlohmann::json Cpu(const rusage& a, const rusage& b, double wall_s) {
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec / 1e6; };
  const double user = s(b.ru_utime) - s(a.ru_utime);
  const double sys = s(b.ru_stime) - s(a.ru_stime);
  return {{"user_s", user},
          {"sys_s", sys},
          {"total_s", user + sys},
          {"wall_s", wall_s},
          {"percent_of_one_core", wall_s > 0 ? 100 * (user + sys) / wall_s : 0.0}};
}

struct Args {
  std::map<std::string, std::string> kv;
  std::string Get(const std::string& k, const std::string& dflt) const {
    const auto it = kv.find(k);
    return it == kv.end() ? dflt : it->second;
  }
};

// Sensor: SensorSample pinged, Command answered. Blob: BlobPing / BlobEcho of N bytes.
struct Sensor {
  using Ping = wmr::msg::SensorSample;
  using Reply = wmr::msg::Command;
  using PingType = wmr::msg::SensorSamplePubSubType;
  using ReplyType = wmr::msg::CommandPubSubType;
  static constexpr const char* kPingTopic = "wmr/sensor";
  static constexpr const char* kReplyTopic = "wmr/command";
  static void Init(Ping& p, std::size_t) { p.robot_id(1); }
  static void Answer(const Ping& p, Reply& r) {
    r.robot_id(p.robot_id());
    r.seq(p.seq());
    r.stamp_ns(NowNs());
  }
};
struct Blob {
  using Ping = wmr::latency::BlobPing;
  using Reply = wmr::latency::BlobEcho;
  using PingType = wmr::latency::BlobPingPubSubType;
  using ReplyType = wmr::latency::BlobEchoPubSubType;
  static constexpr const char* kPingTopic = "wmr/latency/ping";
  static constexpr const char* kReplyTopic = "wmr/latency/echo";
  static void Init(Ping& p, std::size_t bytes) { p.data().assign(bytes, 0x5a); }
  static void Answer(const Ping& p, Reply& r) {
    r.seq(p.seq());
    r.stamp_ns(NowNs());
    r.data() = p.data();
  }
};

// The fixed-size blobs of the data-sharing configurations (--plain-blobs 1): Fast DDS shares only
// plain types, and BlobPing has a sequence.
template <class PingT, class EchoT, class PingTypeT, class EchoTypeT, const char* kPing,
          const char* kEcho>
struct Plain {
  using Ping = PingT;
  using Reply = EchoT;
  using PingType = PingTypeT;
  using ReplyType = EchoTypeT;
  static constexpr const char* kPingTopic = kPing;
  static constexpr const char* kReplyTopic = kEcho;
  static void Init(Ping& p, std::size_t) { p.data().fill(0x5a); }
  static void Answer(const Ping& p, Reply& r) {
    r.seq(p.seq());
    r.stamp_ns(NowNs());
    r.data() = p.data();
  }
};
constexpr char kPing1k[] = "wmr/latency/plain1k/ping";
constexpr char kEcho1k[] = "wmr/latency/plain1k/echo";
constexpr char kPing16k[] = "wmr/latency/plain16k/ping";
constexpr char kEcho16k[] = "wmr/latency/plain16k/echo";
constexpr char kPing64k[] = "wmr/latency/plain64k/ping";
constexpr char kEcho64k[] = "wmr/latency/plain64k/echo";
namespace wl = wmr::latency;
using Plain1k = Plain<wl::PlainPing1k, wl::PlainEcho1k, wl::PlainPing1kPubSubType,
                      wl::PlainEcho1kPubSubType, kPing1k, kEcho1k>;
using Plain16k = Plain<wl::PlainPing16k, wl::PlainEcho16k, wl::PlainPing16kPubSubType,
                       wl::PlainEcho16kPubSubType, kPing16k, kEcho16k>;
using Plain64k = Plain<wl::PlainPing64k, wl::PlainEcho64k, wl::PlainPing64kPubSubType,
                       wl::PlainEcho64kPubSubType, kPing64k, kEcho64k>;

std::size_t Bytes(const std::string& payload) {
  if (payload == "sensor") return 0;
  std::size_t used = 0;
  std::size_t n = std::stoul(payload, &used);
  if (payload.substr(used) == "k" || payload.substr(used) == "K") n *= 1024;
  return n;
}

struct Entities {
  DomainParticipant* participant = nullptr;
  Publisher* pub = nullptr;
  Subscriber* sub = nullptr;
  Topic* ping = nullptr;
  Topic* reply = nullptr;
  ~Entities() {
    if (participant != nullptr) {
      // Empty histories first: Fast DDS 2.9.1 can spin for ever deleting a writer whose history
      // is not empty (services/dds/README.md, "Teardown"); wmr::dds::Node does the same.
      std::vector<DataWriter*> writers;
      if (pub != nullptr && pub->get_datawriters(writers)) {
        for (DataWriter* w : writers) {
          std::size_t removed = 0;
          w->clear_history(&removed);
        }
      }
      participant->delete_contained_entities();
      DomainParticipantFactory::get_instance()->delete_participant(participant);
    }
  }
};

template <class P>
void Make(Entities& e, const Args& a) {
  const std::string xml = a.Get("--profiles", "");
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(xml) !=
      ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "cannot load %s\n", xml.c_str());
    std::exit(2);
  }
  // The project's participant profile, never the built-in defaults.
  e.participant = DomainParticipantFactory::get_instance()->create_participant_with_profile(
      std::stoi(a.Get("--domain", "0")), "wmr_participant");
  if (e.participant == nullptr) std::exit(2);
  TypeSupport pt(new typename P::PingType());
  TypeSupport rt(new typename P::ReplyType());
  pt.register_type(e.participant);
  rt.register_type(e.participant);
  e.ping = e.participant->create_topic(P::kPingTopic, pt.get_type_name(), TOPIC_QOS_DEFAULT);
  e.reply = e.participant->create_topic(P::kReplyTopic, rt.get_type_name(), TOPIC_QOS_DEFAULT);
  e.pub = e.participant->create_publisher(PUBLISHER_QOS_DEFAULT);
  e.sub = e.participant->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
}

std::string Profile(const std::string& stem, const std::string& reliability, const char* role) {
  return stem + (reliability == "reliable" ? "_lockstep_" : "_") + role;
}

template <class P>
class Pong : public DataReaderListener {
 public:
  DataWriter* writer = nullptr;
  std::uint64_t echoed = 0;
  rusage first{}, last{};
  std::int64_t first_ns = 0, last_ns = 0;
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&ping_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      P::Answer(ping_, reply_);
      writer->write(&reply_);
      if (ping_.seq() >= kHandshake) continue;
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);
      const std::int64_t now = NowNs();
      if (echoed++ == 0) {
        first = ru;
        first_ns = now;
      }
      last = ru;
      last_ns = now;
    }
  }

 private:
  typename P::Ping ping_;
  typename P::Reply reply_;
};

template <class P>
class Ping : public DataReaderListener {
 public:
  Ping(std::uint64_t total) : send_ns(total), rtt_ns(total, -1), total_(total) {}
  DataWriter* writer = nullptr;
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::int64_t> send_ns;
  std::vector<std::int64_t> rtt_ns;
  std::uint64_t outstanding = kDone;
  bool handshake_ok = false;
  typename P::Ping ping;

  void SendLocked(std::uint64_t seq) {
    const std::int64_t now = NowNs();
    ping.seq(seq);
    ping.stamp_ns(now);
    if (seq < total_) send_ns[seq] = now;
    writer->write(&ping);
  }
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&reply_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::int64_t now = NowNs();
      const std::uint64_t seq = reply_.seq();
      std::lock_guard lock(m);
      if (seq >= kHandshake) {
        handshake_ok = true;
      } else if (seq < total_) {
        if (rtt_ns[seq] < 0) rtt_ns[seq] = now - send_ns[seq];
        if (seq == outstanding) {
          outstanding = seq + 1 < total_ ? seq + 1 : kDone;
          if (outstanding != kDone) SendLocked(outstanding);
        }
      }
      cv.notify_all();
    }
  }

 private:
  typename P::Reply reply_;
  std::uint64_t total_;
};

void WriteJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream(path) << j.dump(1) << '\n';
}

template <class P>
int RunPong(const Args& a) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // before Fast DDS starts its threads
  Pong<P> pong;
  {
    Entities e;
    Make<P>(e, a);
    const std::string rel = a.Get("--reliability", "best_effort");
    pong.writer =
        e.pub->create_datawriter_with_profile(e.reply, Profile("wmr_command", rel, "writer"));
    if (pong.writer == nullptr ||
        e.sub->create_datareader_with_profile(e.ping, Profile("wmr_sensor", rel, "reader"),
                                              &pong) == nullptr) {
      return 2;
    }
    const double max_s = std::stod(a.Get("--max-seconds", "120"));
    timespec ts{static_cast<time_t>(max_s), 0};
    sigtimedwait(&set, nullptr, &ts);
  }
  const double wall_s = static_cast<double>(pong.last_ns - pong.first_ns) / 1e9;
  WriteJson(a.Get("--out", "/dev/null"), {{"echoed", pong.echoed},
                                          {"wall_s", wall_s},
                                          {"cpu", Cpu(pong.first, pong.last, wall_s)},
                                          {"deadline_misses", nullptr}});  // not counted
  return 0;
}

template <class P>
int RunPing(const Args& a) {
  const std::uint64_t count = std::stoull(a.Get("--count", "2000"));
  const std::uint64_t warmup = std::stoull(a.Get("--warmup", "100"));
  const std::uint64_t total = count + warmup;
  const auto reply_timeout =
      std::chrono::duration<double>(std::stod(a.Get("--reply-timeout", "1")));
  const auto startup = std::chrono::duration<double>(std::stod(a.Get("--startup-timeout", "20")));
  Ping<P> ping(total);
  P::Init(ping.ping, Bytes(a.Get("--payload", "sensor")));
  Entities e;
  Make<P>(e, a);
  const std::string rel = a.Get("--reliability", "best_effort");
  ping.writer = e.pub->create_datawriter_with_profile(e.ping, Profile("wmr_sensor", rel, "writer"));
  DataReader* r =
      e.sub->create_datareader_with_profile(e.reply, Profile("wmr_command", rel, "reader"), &ping);
  if (ping.writer == nullptr || r == nullptr) return 2;
  // Handshake: ping every 50 ms until one answer comes back.
  const auto end = std::chrono::steady_clock::now() + startup;
  {
    std::unique_lock lock(ping.m);
    for (std::uint64_t i = 0; !ping.handshake_ok; ++i) {
      if (std::chrono::steady_clock::now() > end) return 3;
      ping.SendLocked(kHandshake + i);
      ping.cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return ping.handshake_ok; });
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  rusage ru0{}, ru1{};
  getrusage(RUSAGE_SELF, &ru0);
  const std::int64_t t0 = NowNs();
  std::uint64_t timeouts = 0;
  {
    std::unique_lock lock(ping.m);
    ping.outstanding = 0;
    ping.SendLocked(0);
    while (ping.outstanding != kDone) {
      const std::uint64_t before = ping.outstanding;
      if (!ping.cv.wait_for(lock, reply_timeout, [&] { return ping.outstanding != before; })) {
        ++timeouts;
        ping.outstanding = before + 1 < total ? before + 1 : kDone;
        if (ping.outstanding != kDone) ping.SendLocked(ping.outstanding);
      }
    }
  }
  const std::int64_t t1 = NowNs();
  getrusage(RUSAGE_SELF, &ru1);
  r->set_listener(nullptr);
  std::vector<std::int64_t> measured;
  {
    std::lock_guard lock(ping.m);
    for (std::uint64_t k = warmup; k < total; ++k) {
      if (ping.rtt_ns[k] >= 0) measured.push_back(ping.rtt_ns[k]);
    }
  }
  typename P::PingType type;
  const double wall_s = static_cast<double>(t1 - t0) / 1e9;
  WriteJson(a.Get("--out", "/dev/null"),
            {{"payload_bytes", type.getSerializedSizeProvider(&ping.ping)()},
             {"sent", count},
             {"received", measured.size()},
             {"lost", count - measured.size()},
             {"warmup", warmup},
             {"reply_timeouts", timeouts},
             {"wall_s", wall_s},
             {"cpu", Cpu(ru0, ru1, wall_s)},
             {"deadline_misses", nullptr},  // no status listener here: not counted
             {"loop", {{"overruns", 0}, {"skipped", 0}}},
             {"rtt_ns", measured}});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || (std::string(argv[1]) != "ping" && std::string(argv[1]) != "pong")) {
    std::fprintf(stderr, "usage: %s ping|pong --profiles FILE --domain D [--key value]...\n",
                 argv[0]);
    return 2;
  }
  Args a;
  for (int i = 2; i + 1 < argc; i += 2) a.kv[argv[i]] = argv[i + 1];
  const bool pong = std::string(argv[1]) == "pong";
  auto run = [&](auto payload) {
    using P = decltype(payload);
    return pong ? RunPong<P>(a) : RunPing<P>(a);
  };
  const std::string payload = a.Get("--payload", "sensor");
  if (payload == "sensor") return run(Sensor{});
  if (a.Get("--plain-blobs", "0") != "1") return run(Blob{});
  switch (Bytes(payload)) {
    case 1024:
      return run(Plain1k{});
    case 16384:
      return run(Plain16k{});
    case 65536:
      return run(Plain64k{});
    default:
      std::fprintf(stderr, "--plain-blobs: payload %s is not 1k, 16k or 64k\n", payload.c_str());
      return 2;
  }
}
