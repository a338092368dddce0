// The recorder benchmark's two sides (bench/recorder_bench.sh, recorder/BENCHMARK.md):
//   wmr_recorder_flood flood --domain N --pacing P --rate R --count N
//       publishes N SensorSamples at R per second (0: as fast as Write returns) on loopback DDS,
//       after the recorder's reader matched; prints what it published and how fast, as JSON.
//   wmr_recorder_flood bare --domain N --pacing P [--duration S]
//       the DDS baseline: a plain subscriber of wmr/sensor with the recorder's reader profile that
//       only takes and counts (no serialization, queue or file), until SIGTERM; counts as JSON.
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
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/publisher/DataWriter.hpp>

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
int Bare(std::uint32_t domain, const std::string& pacing, double duration_s) {
  wmr::app::StopSignal stop;
  wmr::dds::ParticipantOptions po;
  po.domain_id = domain;
  wmr::dds::ParticipantFactory factory(po);
  wmr::dds::Node node(factory);
  const auto variant =
      pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault;
  std::mutex mutex;
  std::uint64_t received = 0, gaps = 0, backwards = 0;
  std::optional<std::uint64_t> last;
  wmr::dds::Reader<wmr::msg::SensorSample> reader;
  wmr::msg::SensorSample sample;
  // Takes on the listener thread, as wmr-record does (try_lock: see record_main.cpp).
  auto drain = [&] {
    std::unique_lock lock(mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    while (reader.Take(sample)) {
      ++received;
      if (last && sample.seq() > *last + 1) gaps += sample.seq() - *last - 1;
      if (last && sample.seq() <= *last) ++backwards;
      last = sample.seq();
    }
  };
  std::atomic<bool> ready{false};
  reader = node.CreateReader<wmr::msg::SensorSample>(variant, {}, [&] {
    if (ready.load()) drain();
  });
  ready = true;
  std::fprintf(stderr, "wmr_recorder_flood bare: subscribed\n");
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
  nlohmann::json j = {{"received", received},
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
      ->check(CLI::NonNegativeNumber);
  flood->add_option("--count", count, "messages to publish");
  flood->add_option("--wait-readers", wait_readers, "readers to wait for (10 s)");
  flood->add_option("--settle", settle_s, "seconds between the match and the first sample");
  double bare_duration_s = 0;
  auto* bare = app.add_subcommand("bare", "a plain subscriber that takes and counts");
  bare->add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  bare->add_option("--pacing", pacing, "QoS profiles")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  bare->add_option("--duration", bare_duration_s, "stop after this many seconds (0: SIGTERM)");
  auto* disk = app.add_subcommand("disk", "write the same payloads to a file, no DDS");
  disk->add_option("--out", out, "the file")->required();
  disk->add_option("--count", count, "messages to write");
  CLI11_PARSE(app, argc, argv);
  try {
    if (flood->parsed()) return Flood(domain, pacing, rate, count, wait_readers, settle_s);
    if (bare->parsed()) return Bare(domain, pacing, bare_duration_s);
    return Disk(out, count);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmr_recorder_flood: %s\n", e.what());
    return 2;
  }
}
