// The recorder benchmark's two sides (bench/recorder_bench.sh, recorder/BENCHMARK.md):
//   wmr_recorder_flood flood --domain N --pacing P --rate R --count N
//       publishes N SensorSamples at R per second (0: as fast as Write returns) on loopback DDS,
//       after the recorder's reader matched; prints what it published and how fast, as JSON.
//   wmr_recorder_flood bare --domain N --pacing P [--duration S] [--profile NAME]
//       the DDS baseline: a plain subscriber of wmr/sensor with the recorder's reader profile
//       (wmr_sensor_recorder_reader in real time, wmr_sensor_lockstep_reader in lockstep; another
//       with --profile) that only takes and counts (no serialization, queue or file), until
//       SIGTERM; counts as JSON.
//   wmr_recorder_flood pipeline --out FILE --count N [--compression zstd|lz4|none] [--no-queue]
//       the recorder without DDS: N SensorSamples serialized (SerializeCdr) and pushed onto the
//       recorder's BoundedQueue by one thread, popped in batches and written by another into an
//       MCAP file with the recorder's chunking, compression and flushes; --no-queue: the
//       serialized payloads written by one thread through the MCAP writer alone. JSON.
//   wmr_recorder_flood disk --out FILE --count N
//       the limit: the same N payloads (serialized before the clock starts) written to FILE with
//       no DDS and no encoding, 1 MiB writes, fdatasync every second and at the end; JSON.
// Publishes through wmr::dds::ParticipantFactory (the loopback-only profile) like every process.

#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "wmr/mcap/file_io.h"
#include "wmr/mcap/writer.h"
#include "wmr/recorder/bounded_queue.hpp"

#include "wmr/app/cli_checks.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/node.hpp"
#include "wmr/recorder/messages.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::duration;

wmr::msg::SensorSample SampleOf(std::uint64_t k, std::uint16_t robot_id) {
  wmr::msg::SensorSample s;
  s.robot_id(robot_id);
  s.seq(k);
  s.t_s(0.01 * static_cast<double>(k));
  s.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
                 .count());
  s.e1_m(1e-3 * static_cast<double>(k % 97));
  s.e2_m(-2e-3);
  s.e3_rad(0.01);
  s.pot_linear_raw(static_cast<std::uint16_t>(k % 1024));
  s.pot_angle_raw(512);
  s.w_rw_rad_s(3.0);
  s.w_lw_rad_s(2.9);
  s.l_m(0.1);
  s.omega_r_rad_s(0.05);
  return s;
}

int Flood(std::uint32_t domain, const std::string& pacing, double rate, std::uint64_t count,
          int wait_readers, double settle_s) {
  wmr::dds::ParticipantOptions po;
  po.domain_id = domain;
  wmr::dds::ParticipantFactory factory(po);
  wmr::dds::Node node(factory);
  const auto variant =
      pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault;
  auto writer = node.CreateWriter<wmr::msg::SensorSample>(variant);
  if (!writer.WaitForMatched(wait_readers, std::chrono::seconds(10))) {
    std::fprintf(stderr, "wmr_recorder_flood: %d reader(s) not matched after 10 s\n", wait_readers);
    return 3;
  }
  // The writer sees the match before the reader has matched the writer; a best-effort sample
  // sent in between would be dropped before the recorder could count it.
  std::this_thread::sleep_for(duration<double>(settle_s));

  std::uint64_t published = 0;
  std::uint64_t failed = 0;
  const auto t0 = Clock::now();
  for (std::uint64_t k = 0; k < count; ++k) {
    if (rate > 0) {
      // Absolute deadlines: after an oversleep the overdue samples go out back to back, so the
      // mean rate is `rate` and the bursts are what a stalled host produces.
      const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                                duration<double>(static_cast<double>(k) / rate));
      if (Clock::now() < due) std::this_thread::sleep_until(due);
    }
    if (writer.Write(SampleOf(k, 1))) {
      ++published;
    } else {
      ++failed;
    }
  }
  const double elapsed_s = duration<double>(Clock::now() - t0).count();
  bool acked = true;
  if (variant == wmr::dds::QosVariant::kLockstep) {
    acked = writer.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0)) ==
            eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  const std::size_t payload = wmr::recorder::SerializeCdr(SampleOf(0, 1)).size();
  nlohmann::json j = {
      {"pacing", pacing},         {"target_rate_msg_s", rate},
      {"published", published},   {"failed", failed},
      {"elapsed_s", elapsed_s},   {"rate_msg_s", static_cast<double>(published) / elapsed_s},
      {"payload_bytes", payload}, {"acknowledged", acked}};
  std::printf("%s\n", j.dump().c_str());
  return failed == 0 ? 0 : 1;
}

// What a subscriber that does nothing but take can receive: the ceiling for any recorder.
int Bare(std::uint32_t domain, const std::string& pacing, double duration_s, std::string profile) {
  wmr::app::StopSignal stop;
  wmr::dds::ParticipantOptions po;
  po.domain_id = domain;
  wmr::dds::ParticipantFactory factory(po);
  wmr::dds::Node node(factory);
  const auto variant =
      pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault;
  std::mutex mutex;
  std::uint64_t received = 0, gaps = 0, backwards = 0;
  std::optional<std::uint64_t> first, last;
  wmr::dds::Reader<wmr::msg::SensorSample> reader;
  wmr::msg::SensorSample sample;
  // Takes on the listener thread, as wmr-record does (try_lock: see record_main.cpp).
  auto drain = [&] {
    std::unique_lock lock(mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    while (reader.Take(sample)) {
      ++received;
      if (!first) first = sample.seq();
      if (last && sample.seq() > *last + 1) gaps += sample.seq() - *last - 1;
      if (last && sample.seq() <= *last) ++backwards;
      last = sample.seq();
    }
  };
  std::atomic<bool> ready{false};
  if (profile.empty()) {
    profile = variant == wmr::dds::QosVariant::kLockstep
                  ? wmr::dds::ProfileName<wmr::msg::SensorSample>(wmr::dds::EndpointRole::kReader,
                                                                  variant)
                  : "wmr_sensor_recorder_reader";  // wmr-record's (record_main.cpp)
  }
  reader = node.CreateReaderWithProfile<wmr::msg::SensorSample>(profile, {}, [&] {
    if (ready.load()) drain();
  });
  ready = true;
  std::fprintf(stderr, "wmr_recorder_flood bare: subscribed with %s\n", profile.c_str());
  const auto t0 = Clock::now();
  while (!stop.WaitFor(std::chrono::milliseconds(100))) {
    drain();
    if (duration_s > 0 && Clock::now() - t0 >= duration<double>(duration_s)) break;
  }
  {
    std::lock_guard lock(mutex);
    while (reader.Take(sample)) ++received;
  }
  const auto c = reader.status().counts();
  nlohmann::json j = {{"profile", profile},
                      {"received", received},
                      {"first_seq", first ? static_cast<std::int64_t>(*first) : -1},
                      {"seq_gaps", gaps},
                      {"seq_backwards", backwards},
                      {"dds_samples_lost", c.samples_lost},
                      {"dds_samples_rejected", c.samples_rejected}};
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
  return 0;
}

int Disk(const std::string& out, std::uint64_t count) {
  std::vector<std::byte> bytes;
  std::size_t payload = 0;
  for (std::uint64_t k = 0; k < count; ++k) {
    const auto p = wmr::recorder::SerializeCdr(SampleOf(k, 1));
    payload = p.size();
    bytes.insert(bytes.end(), p.begin(), p.end());
  }
  const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    std::perror(out.c_str());
    return 1;
  }
  constexpr std::size_t kBlock = std::size_t{1} << 20;  // the recorder's default chunk size
  const auto t0 = Clock::now();
  auto next_sync = t0 + std::chrono::seconds(1);
  for (std::size_t off = 0; off < bytes.size();) {
    const std::size_t n = std::min(kBlock, bytes.size() - off);
    const ssize_t w = ::write(fd, bytes.data() + off, n);
    if (w <= 0) {
      std::perror("write");
      ::close(fd);
      return 1;
    }
    off += static_cast<std::size_t>(w);
    if (Clock::now() >= next_sync) {
      ::fdatasync(fd);
      next_sync += std::chrono::seconds(1);
    }
  }
  ::fdatasync(fd);
  const double elapsed_s = duration<double>(Clock::now() - t0).count();
  ::close(fd);
  nlohmann::json j = {{"messages", count},
                      {"bytes", bytes.size()},
                      {"payload_bytes", payload},
                      {"elapsed_s", elapsed_s},
                      {"rate_msg_s", static_cast<double>(count) / elapsed_s},
                      {"mb_s", static_cast<double>(bytes.size()) / elapsed_s / 1e6}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// The recorder's path after DDS: serialize -> queue -> writer thread -> MCAP (compression,
// chunks, fdatasync per closed chunk and every second) -> disk, as fast as it goes.
int Pipeline(const std::string& out, std::uint64_t count, const std::string& compression,
             bool use_queue) {
  wmr::mcap::FileSink sink(out);
  wmr::mcap::WriterOptions wo;
  wo.profile = "";
  wo.compression = compression == "none"  ? wmr::mcap::Compression::kNone
                   : compression == "lz4" ? wmr::mcap::Compression::kLz4
                                          : wmr::mcap::Compression::kZstd;
  wmr::mcap::McapWriter writer(sink, wo);  // the recorder's defaults: 1 MiB chunks, 1 s
  const std::uint16_t channel = writer.AddChannel(
      "wmr/sensor", "cdr",
      writer.AddSchema("wmr::msg::SensorSample", "omgidl", std::string_view("struct S {};")));
  struct Message {
    std::uint64_t k = 0;
    std::vector<std::byte> data;
  };
  std::uint64_t written = 0, refused = 0;
  std::size_t high_water = 0;
  auto next_flush = Clock::now() + std::chrono::seconds(1);
  auto write = [&](const Message& m) {
    const auto t = static_cast<wmr::mcap::Timestamp>(1'000'000'000 + m.k * 50'000);
    writer.Write({.channel_id = channel,
                  .sequence = static_cast<std::uint32_t>(m.k),
                  .log_time = t,
                  .publish_time = t,
                  .data = m.data});
    ++written;
    if (Clock::now() >= next_flush) {
      writer.CloseChunk();
      next_flush += std::chrono::seconds(1);
    }
  };
  std::vector<Message> pre;
  if (!use_queue) {  // payloads serialized before the clock starts: the MCAP writer alone
    pre.reserve(count);
    for (std::uint64_t k = 0; k < count; ++k) {
      pre.push_back({k, wmr::recorder::SerializeCdr(SampleOf(k, 1))});
    }
  }
  const auto t0 = Clock::now();
  if (use_queue) {
    wmr::recorder::BoundedQueue<Message> queue(16384);  // wmr-record's --queue-capacity default
    std::thread producer([&] {
      for (std::uint64_t k = 0; k < count; ++k) {
        Message m{k, wmr::recorder::SerializeCdr(SampleOf(k, 1))};
        // Full: the writer is the bottleneck; wait for it (counted), so the figure is the
        // writer's sustained rate rather than a loss.
        while (!queue.TryPush(m)) {
          ++refused;
          std::this_thread::yield();
        }
      }
      queue.Close();
    });
    std::vector<Message> batch;
    while (true) {
      if (queue.PopBatch(batch, std::chrono::milliseconds(5)) > 0) {
        for (const Message& m : batch) write(m);
      } else if (queue.closed_and_empty()) {
        break;
      }
    }
    producer.join();
    high_water = queue.high_water();
  } else {
    for (const Message& m : pre) write(m);
  }
  writer.Close();
  const double elapsed_s = duration<double>(Clock::now() - t0).count();
  const std::uint64_t file_bytes = std::filesystem::file_size(out);
  nlohmann::json j = {{"messages", written},
                      {"compression", compression},
                      {"queue", use_queue},
                      {"elapsed_s", elapsed_s},
                      {"rate_msg_s", static_cast<double>(written) / elapsed_s},
                      {"file_bytes", file_bytes},
                      {"queue_full_retries", refused},
                      {"queue_high_water", high_water}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wmr_recorder_flood: the recorder benchmark's publisher and disk baseline"};
  app.require_subcommand(1);
  std::uint32_t domain = 0;
  std::string pacing = "lockstep";
  double rate = 0.0;
  std::uint64_t count = 10000;
  int wait_readers = 1;
  double settle_s = 0.3;
  std::string out;
  auto* flood = app.add_subcommand("flood", "publish SensorSamples at a rate");
  flood->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  flood->add_option("--pacing", pacing, "QoS profiles")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  flood->add_option("--rate", rate, "messages per second; 0 = as fast as possible")
      ->check(wmr::app::NonNegativeUpTo(1e7));
  flood->add_option("--count", count, "messages to publish");
  flood->add_option("--wait-readers", wait_readers, "readers to wait for (10 s)");
  flood->add_option("--settle", settle_s, "seconds between the match and the first sample")
      ->check(wmr::app::NonNegativeUpTo(3600));
  double bare_duration_s = 0;
  auto* bare = app.add_subcommand("bare", "a plain subscriber that takes and counts");
  bare->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  bare->add_option("--pacing", pacing, "QoS profiles")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  bare->add_option("--duration", bare_duration_s, "stop after this many seconds (0: SIGTERM)")
      ->check(wmr::app::NonNegativeUpTo(1e6));
  std::string bare_profile;
  bare->add_option("--profile", bare_profile,
                   "reader profile (default: wmr-record's for --pacing)");
  std::string compression = "zstd";
  bool no_queue = false;
  auto* pipeline = app.add_subcommand("pipeline", "the recorder's path without DDS, to a file");
  pipeline->add_option("--out", out, "the MCAP file")->required();
  pipeline->add_option("--count", count, "messages to write");
  pipeline->add_option("--compression", compression, "chunk compression")
      ->check(CLI::IsMember({"none", "zstd", "lz4"}));
  pipeline->add_flag("--no-queue", no_queue, "the MCAP writer alone, payloads serialized first");
  auto* disk = app.add_subcommand("disk", "write the same payloads to a file, no DDS");
  disk->add_option("--out", out, "the file")->required();
  disk->add_option("--count", count, "messages to write");
  CLI11_PARSE(app, argc, argv);
  try {
    if (flood->parsed()) return Flood(domain, pacing, rate, count, wait_readers, settle_s);
    if (bare->parsed()) return Bare(domain, pacing, bare_duration_s, bare_profile);
    if (pipeline->parsed()) return Pipeline(out, count, compression, !no_queue);
    return Disk(out, count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmr_recorder_flood: %s\n", e.what());
    return 2;
  }
}
