#include "orchestrator.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "proc_stats.hpp"
#include "stats.hpp"
#include "wmr/app/child_process.hpp"
#include "wmr/app/log.hpp"
#include "wmr/dds/profiles.hpp"

namespace wmr::latency {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A child of the run (app::ChildProcess): stdout and stderr inherited, in this process's group (a
// Ctrl-C reaches it too), SIGTERM when this process dies, so no child outlives a killed run, and
// without FASTRTPS_DEFAULT_PROFILES_FILE: every child gets its profiles file explicitly.
class Child {
 public:
  explicit Child(const std::vector<std::string>& argv) : process_(argv.at(0), argv, Options()) {}
  ~Child() {
    if (process_.running()) process_.Stop(std::chrono::seconds(5));
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // The shell's exit code (128 + signal), or nullopt if the child still runs after `timeout`.
  std::optional<int> Wait(std::chrono::milliseconds timeout) {
    const auto st = process_.Wait(timeout);
    return st ? std::optional<int>(st->ShellCode()) : std::nullopt;
  }
  pid_t pid() const { return process_.pid(); }
  // SIGTERM, then SIGKILL after `grace`.
  int Stop(std::chrono::milliseconds grace) { return process_.Stop(grace).ShellCode(); }

 private:
  static app::ChildOptions Options() {
    app::ChildOptions o;
    o.own_process_group = false;
    o.die_with_parent = true;
    o.unset_env = {dds::kProfilesEnvVar};
    return o;
  }
  app::ChildProcess process_;
};

json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

fs::path SelfExe() { return fs::read_symlink("/proc/self/exe"); }

std::optional<fs::path> FindInPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string p = path;
  for (std::size_t start = 0;;) {
    const std::size_t colon = p.find(':', start);
    const fs::path dir = p.substr(start, colon == std::string::npos ? colon : colon - start);
    std::error_code ec;
    if (!dir.empty() && fs::is_regular_file(dir / name, ec) &&
        ::access((dir / name).c_str(), X_OK) == 0) {
      return dir / name;
    }
    if (colon == std::string::npos) return std::nullopt;
    start = colon + 1;
  }
}

// Whether each direction was delivered by data sharing, from the two sides' reports (dds_peer.cpp):
// a direction is data-shared when the reading process has mapped the writing endpoint's pool
// (/dev/shm/fast_datasharing_<writer GUID>), which Fast DDS 2.9 does only for a data-sharing
// writer matched with a data-sharing reader on the same host. null where a side did not report.
json DataSharingUse(const json& ping, const json& echo) {
  auto report = [](const json& side) -> const json* {
    return side.is_object() && side.contains("datasharing") && side["datasharing"].is_object()
               ? &side["datasharing"]
               : nullptr;
  };
  const json* p = report(ping);
  const json* e = report(echo);
  auto mapped = [](const json* by, const json* writer) -> json {
    if (by == nullptr || writer == nullptr) return nullptr;
    const auto segments = (*by)["mapped_segments"].get<std::vector<std::string>>();
    return std::find(segments.begin(), segments.end(), (*writer)["writer_segment"]) !=
           segments.end();
  };
  auto qos = [](const json* side) -> json {
    if (side == nullptr) return nullptr;
    return {{"writer", (*side)["writer_qos"]}, {"reader", (*side)["reader_qos"]}};
  };
  return {{"ping_direction", mapped(e, p)},
          {"reply_direction", mapped(p, e)},
          {"qos", {{"ping", qos(p)}, {"echo", qos(e)}}}};
}

struct Config {
  std::string kind;  // wmr, raw_udp, bare_fastdds
  std::string transport;
  std::string reliability;
  std::string dispatch;
  std::string payload;
  fs::path profiles;
  std::uint32_t domain = 0;     // the ping's; relay k links domain + k - 1 and domain + k
  std::string echo{"latency"};  // wmr only: latency or controller
  int relays = 0;               // wmr only
  bool secured = false;         // wmr only: DDS Security on (RunOptions::pki)
  std::string name() const {
    if (kind == "raw_udp") return "raw_udp/" + payload;
    std::string n = kind == "bare_fastdds" ? "bare_fastdds/" : "";
    n += transport + "/" + reliability + "/" + dispatch + "/" + payload;
    if (relays > 0) n += "/relays" + std::to_string(relays);
    if (echo == "controller") n += "/controller";
    if (secured) n += "/secured";
    return n;
  }
  // DDS deliveries per round trip: ping -> (relays) -> echo -> (relays) -> ping.
  int hops() const { return 2 * (relays + 1); }
  std::uint32_t echo_domain() const { return domain + static_cast<std::uint32_t>(relays); }
};

class Runner {
 public:
  explicit Runner(const RunOptions& o) : o_(o) {
    char tmpl[] = "/tmp/wmr-latency.XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp failed");
    tmp_ = tmpl;
    self_ = SelfExe();
    bare_ = self_.parent_path() / "wmr-latency-bare-dds";
  }
  ~Runner() {
    std::error_code ec;
    if (!o_.keep_temp) fs::remove_all(tmp_, ec);
  }
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  fs::path ProfilesFor(const std::string& transport) const {
    if (!o_.profiles.empty()) return fs::absolute(o_.profiles);
    return dds::FindShippedProfilesFile(ProfilesFileName(transport));
  }

  std::vector<std::string> PeerArgs(const Config& c, std::uint32_t domain) const {
    std::vector<std::string> a{
        "--profiles",      c.profiles.string(),     "--transport",       c.transport,
        "--reliability",   c.reliability,           "--payload",         c.payload,
        "--domain",        std::to_string(domain),  "--startup-timeout", Fmt(o_.startup_timeout_s),
        "--reply-timeout", Fmt(o_.reply_timeout_s), "--log-level",       o_.log_level};
    AppendSecurity(c, a);
    return a;
  }
  // --security PKI: every wmr-latency side joins as "latency", wmr-controller as "controller".
  void AppendSecurity(const Config& c, std::vector<std::string>& a) const {
    if (c.secured) a.insert(a.end(), {"--security", fs::absolute(o_.pki).string()});
  }

  double MaxSeconds() const {
    const double per_sample = o_.mode == "rate" ? 1.0 / o_.rate_hz : 0.002;
    return o_.startup_timeout_s + 30.0 + static_cast<double>(o_.count + o_.warmup) * per_sample;
  }

  fs::path ControllerExe() const {
    return o_.controller_exe.empty()
               ? fs::weakly_canonical(self_.parent_path() / ".." / "controller" / "wmr-controller")
               : fs::path(o_.controller_exe);
  }
  // Throws std::invalid_argument, before any run, if --echo controller cannot start.
  void CheckController() const {
    if (::access(ControllerExe().c_str(), X_OK) != 0) {
      throw std::invalid_argument("--echo controller: no executable " + ControllerExe().string() +
                                  " (build wmr-controller or pass --controller-exe)");
    }
    if (!fs::is_regular_file(ControllerScenario())) {
      throw std::invalid_argument("--echo controller: no scenario " +
                                  ControllerScenario().string() + " (--controller-scenario)");
    }
  }
  fs::path ControllerScenario() const {
    return o_.controller_scenario.empty()
               ? fs::path(WMR_LATENCY_SOURCE_DIR) / "scenarios" / "paper-controllable-sat.yaml"
               : fs::path(o_.controller_scenario);
  }

  // Runs one ping-pong; returns the entry (without statistics, with ping/echo JSON).
  json RunOne(const Config& c) {
    const std::string tag = std::to_string(n_++);
    const fs::path ping_out = tmp_ / ("ping" + tag + ".json");
    const fs::path echo_out = tmp_ / ("echo" + tag + ".json");
    const std::string max_s = Fmt(MaxSeconds());
    const std::string count = std::to_string(o_.count);
    const std::string warmup = std::to_string(o_.warmup);
    json entry{{"kind", c.kind}, {"name", c.name()}};
    WMR_LOG_INFO("running %s", c.name().c_str());
    std::unique_ptr<Child> echo;
    std::unique_ptr<Child> ping;
    std::vector<std::unique_ptr<Child>> relays;
    std::vector<fs::path> relay_outs;
    if (c.kind == "raw_udp") {
      const fs::path port_file = tmp_ / ("port" + tag);
      echo = std::make_unique<Child>(std::vector<std::string>{
          self_.string(), "udp-echo", "--port-file", port_file.string(), "--out", echo_out.string(),
          "--max-seconds", max_s, "--log-level", o_.log_level});
      const auto end = Clock::now() + std::chrono::seconds(10);
      while (!fs::exists(port_file) && Clock::now() < end) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      std::string port;
      std::ifstream(port_file) >> port;
      if (port.empty()) {
        entry["error"] = "udp-echo did not report its port";
        return entry;
      }
      ping = std::make_unique<Child>(std::vector<std::string>{
          self_.string(), "udp-ping", "--port", port, "--payload", c.payload, "--count", count,
          "--warmup", warmup, "--reply-timeout", Fmt(o_.reply_timeout_s), "--out",
          ping_out.string(), "--log-level", o_.log_level});
    } else {
      std::vector<std::string> common = PeerArgs(c, c.domain);
      std::vector<std::string> echo_argv;
      std::vector<std::string> ping_argv;
      if (c.kind == "bare_fastdds") {
        echo_argv = {bare_.string(), "pong"};
        ping_argv = {bare_.string(), "ping", "--count", count, "--warmup", warmup};
        // The bare baseline knows no --transport / --log-level: the file says it all.
        common = {"--profiles",        c.profiles.string(),
                  "--reliability",     c.reliability,
                  "--payload",         c.payload,
                  "--plain-blobs",     UsesPlainBlobs(c.transport) ? "1" : "0",
                  "--domain",          std::to_string(c.domain),
                  "--startup-timeout", Fmt(o_.startup_timeout_s),
                  "--reply-timeout",   Fmt(o_.reply_timeout_s)};
      } else {
        echo_argv = {self_.string(), "echo", "--dispatch", c.dispatch};
        ping_argv = {self_.string(), "ping",          "--dispatch", c.dispatch, "--mode",   o_.mode,
                     "--rate",       Fmt(o_.rate_hz), "--count",    count,      "--warmup", warmup};
      }
      const std::vector<std::string> echo_common =
          c.kind == "wmr" ? PeerArgs(c, c.echo_domain()) : common;
      echo_argv.insert(echo_argv.end(), echo_common.begin(), echo_common.end());
      ping_argv.insert(ping_argv.end(), common.begin(), common.end());
      echo_argv.insert(echo_argv.end(), {"--out", echo_out.string(), "--max-seconds", max_s});
      ping_argv.insert(ping_argv.end(), {"--out", ping_out.string(), "--max-seconds", max_s});
      if (c.echo == "controller") {
        // The project's real controller process: the ping plays the plant (SensorSample on
        // wmr/sensor, Command taken on wmr/command); --pacing picks the same QoS profiles.
        echo_argv = {ControllerExe().string(),
                     "--scenario",
                     ControllerScenario().string(),
                     "--pacing",
                     c.reliability == "reliable" ? "lockstep" : "realtime",
                     "--robot-id",
                     "1",
                     "--domain",
                     std::to_string(c.echo_domain()),
                     "--profiles",
                     c.profiles.string(),
                     "--startup-timeout",
                     Fmt(o_.startup_timeout_s),
                     "--log-level",
                     o_.log_level,
                     "--stats-file",
                     echo_out.string()};
        AppendSecurity(c, echo_argv);
      }
      for (int k = 1; k <= c.relays; ++k) {
        relay_outs.push_back(tmp_ / ("relay" + tag + "_" + std::to_string(k) + ".json"));
        std::vector<std::string> argv{self_.string(), "relay"};
        const auto link = PeerArgs(c, c.domain + static_cast<std::uint32_t>(k) - 1);
        argv.insert(argv.end(), link.begin(), link.end());
        argv.insert(argv.end(), {"--to-domain", std::to_string(c.domain + k), "--out",
                                 relay_outs.back().string(), "--max-seconds", max_s});
        relays.push_back(std::make_unique<Child>(argv));
      }
      if (!(c.kind == "wmr" && o_.external_echo)) echo = std::make_unique<Child>(echo_argv);
      ping = std::make_unique<Child>(ping_argv);
    }
    const NetCounters net0 = ReadNetCounters();
    const auto t0 = Clock::now();
    // Another process's CPU: the echo when it is not ours to instrument, and the relays.
    const bool proc_cpu = c.echo == "controller" && echo;
    const double echo_cpu0 = proc_cpu ? ProcCpuSeconds(echo->pid()) : -1;
    std::vector<double> relay_cpu0;
    for (const auto& r : relays) relay_cpu0.push_back(ProcCpuSeconds(r->pid()));
    // The ping writes its results, then tears its DDS entities down. A teardown that hangs (seen
    // once in ~20 runs of the bare RELIABLE baseline, Fast DDS 2.9.1, before the pings emptied
    // their writers' histories first: services/dds/README.md, "Teardown") must neither throw away
    // a complete measurement nor hold the run for MaxSeconds(): once the results file parses,
    // the ping gets kExitGrace to exit, then it is stopped and the entry says so.
    constexpr auto kExitGrace = std::chrono::seconds(5);
    const auto deadline =
        Clock::now() + std::chrono::milliseconds(static_cast<int>(MaxSeconds() * 1e3));
    std::optional<int> rc;
    std::optional<Clock::time_point> results_at;
    bool hung_after_results = false;
    while (!(rc = ping->Wait(std::chrono::milliseconds(100)))) {
      const auto now = Clock::now();
      if (!results_at && ReadJson(ping_out).is_object()) results_at = now;
      if (results_at && now - *results_at > kExitGrace) {
        hung_after_results = true;
        break;
      }
      if (now >= deadline) break;
    }
    if (!rc) ping->Stop(std::chrono::seconds(2));
    entry["net"] = NetJson(net0, ReadNetCounters());
    const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const double echo_cpu1 = proc_cpu ? ProcCpuSeconds(echo->pid()) : -1;
    json relay_entries = json::array();
    for (std::size_t k = 0; k < relays.size(); ++k) {
      relay_entries.push_back(
          {{"cpu", ChildCpuJson(relay_cpu0[k], ProcCpuSeconds(relays[k]->pid()), wall_s)}});
    }
    if (echo) echo->Stop(std::chrono::seconds(5));
    for (std::size_t k = 0; k < relays.size(); ++k) {
      relays[k]->Stop(std::chrono::seconds(5));
      relay_entries[k]["forwarded"] = ReadJson(relay_outs[k]);
    }
    entry["relays"] = relay_entries;
    entry["ping"] = ReadJson(ping_out);
    entry["echo"] = echo ? ReadJson(echo_out) : json(nullptr);
    if (proc_cpu && entry["echo"].is_object()) {
      entry["echo"]["cpu"] = ChildCpuJson(echo_cpu0, echo_cpu1, wall_s);
    }
    if (hung_after_results && entry["ping"].is_object()) {
      entry["warning"] =
          "the ping wrote its results but did not exit within 5 s (DDS teardown); "
          "stopped";
      WMR_LOG_WARN("%s: %s", c.name().c_str(), entry["warning"].get<std::string>().c_str());
    } else if (!rc || *rc != 0 || entry["ping"].is_null()) {
      entry["error"] = "ping side failed (exit " + (rc ? std::to_string(*rc) : "timeout") + ")";
    }
    return entry;
  }

  // The full entry of one run: configuration, samples, statistics, CPU, deadline misses.
  json Complete(const Config& c, json run) {
    json e{{"kind", c.kind},
           {"name", c.name()},
           {"transport", c.kind == "raw_udp" ? "udp_socket" : c.transport},
           {"reliability", c.kind == "raw_udp" ? "none" : c.reliability},
           {"dispatch", c.kind == "wmr" ? c.dispatch : (c.kind == "raw_udp" ? "poll" : "listener")},
           {"payload", c.payload},
           {"mode", c.kind == "wmr" ? o_.mode : "afap"},
           {"rate_hz", c.kind == "wmr" && o_.mode == "rate" ? json(o_.rate_hz) : json(nullptr)},
           {"profiles_file", c.kind == "raw_udp" ? json(nullptr) : json(c.profiles.string())},
           {"domain", c.kind == "raw_udp" ? json(nullptr) : json(c.domain)},
           {"echo", c.kind == "wmr" ? (c.echo == "controller" ? "wmr-controller" : "wmr-latency")
                                    : (c.kind == "raw_udp" ? "udp-echo" : "bare_fastdds")},
           {"relays", c.relays},
           {"security", c.secured},
           {"hops", c.hops()}};
    json chain =
        json::array({c.echo == "controller" ? "ping (plays the plant: wmr/sensor)" : "ping"});
    for (int k = 1; k <= c.relays; ++k) chain.push_back("relay " + std::to_string(k));
    chain.push_back(c.echo == "controller" ? "wmr-controller (Update, wmr/controller_state, "
                                             "wmr/command)"
                                           : "echo");
    e["chain"] = chain;
    e["relay_processes"] = run.value("relays", json::array());
    const json& ping = run["ping"];
    const json& echo = run["echo"];
    std::vector<std::int64_t> rtt;
    if (ping.is_object()) rtt = ping.value("rtt_ns", std::vector<std::int64_t>{});
    const RttSummary s = Summarize(rtt);
    e["payload_bytes"] = ping.is_object() ? ping.value("payload_bytes", 0) : 0;
    e["samples"] = {{"sent", ping.is_object() ? ping.value("sent", 0) : 0},
                    {"received", rtt.size()},
                    {"lost", ping.is_object() ? ping.value("lost", 0) : 0},
                    {"warmup", o_.warmup}};
    e["rtt_us"] = ToJson(s);
    e["one_way_us"] = ToJson(Halve(s));
    // null where a side does not count them (the bare baseline, an external echo).
    auto misses = [](const json& side) -> json {
      return side.is_object() && side.contains("deadline_misses") ? side["deadline_misses"]
                                                                  : json(nullptr);
    };
    const json dl_ping = misses(ping);
    // wmr-controller counts over its whole life, the ping's pauses included (the 100 ms after
    // the handshake: ~7 of its 15 ms deadlines), not over the measurement: kept apart.
    const json dl_echo = c.echo == "controller" ? json(nullptr) : misses(echo);
    if (c.echo == "controller") e["controller_stats"] = echo;
    e["deadline_misses"] = {
        {"ping", dl_ping},
        {"echo", dl_echo},
        {"total", dl_ping.is_number() || dl_echo.is_number()
                      ? json((dl_ping.is_number() ? dl_ping.get<std::uint64_t>() : 0) +
                             (dl_echo.is_number() ? dl_echo.get<std::uint64_t>() : 0))
                      : json(nullptr)}};
    e["loop"] = ping.is_object() ? ping.value("loop", json::object()) : json::object();
    e["cpu"] = {{"ping", ping.is_object() ? ping.value("cpu", json(nullptr)) : json(nullptr)},
                {"echo", echo.is_object() ? echo.value("cpu", json(nullptr)) : json(nullptr)}};
    e["wall_s"] = ping.is_object() ? ping.value("wall_s", 0.0) : 0.0;
    // The namespace's counters over the ping's whole life (discovery included), and over its
    // measurement window only (the DDS ping side reads them; null for raw UDP).
    e["net"] = {
        {"whole_run", run.value("net", json(nullptr))},
        {"measurement", ping.is_object() ? ping.value("net", json(nullptr)) : json(nullptr)}};
    e["datasharing"] = DataSharingUse(ping, echo);
    if (run.contains("warning")) e["warning"] = run["warning"];
    if (run.contains("error")) {
      e["error"] = run["error"];
    } else if (c.kind == "wmr" && UsesPlainBlobs(c.transport) &&
               !(e["datasharing"]["ping_direction"] == true &&
                 e["datasharing"]["reply_direction"] == true)) {
      // The configuration claims data sharing: measured over a transport instead, it is wrong.
      e["error"] = "data sharing was not used in both directions (ping " +
                   e["datasharing"]["ping_direction"].dump() + ", reply " +
                   e["datasharing"]["reply_direction"].dump() + ")";
    }
    rtts_[c.name()] = std::move(rtt);
    return e;
  }

  // Cyclone DDS's ddsperf (cyclonedds-tools) as a peer: `ddsperf pong` and `ddsperf ping size
  // 104` (the SensorSample's CDR size) in two processes, reliable (ddsperf's default) or best
  // effort (-u), listener dispatch, one ping in flight, on `domain`, for o_.ddsperf_seconds.
  // Returns {"available", "note", "runs": [{reliability, exit_code, output, net}]} and appends
  // one table entry per run to `entries` (its best 1 s window, see ParseDdsperfPing).
  json Ddsperf(const std::vector<std::string>& reliabilities, std::uint32_t domain, json& entries) {
    const auto exe = FindInPath("ddsperf");
    if (!exe) {
      return {{"available", false},
              {"note", "ddsperf (cyclonedds-tools) is not installed: peer comparison skipped"}};
    }
    // Cyclone DDS restricted to loopback: one interface, no multicast, unicast peer 127.0.0.1
    // (participant indices give the unicast ports), on a domain id of this run's own.
    const std::string uri =
        "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface "
        "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>false</AllowMulticast></General>"
        "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer "
        "Address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";
    ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
    json runs = json::array();
    for (const std::string& rel : reliabilities) {
      const std::string opts =
          " -i " + std::to_string(domain) + (rel == "best_effort" ? " -u" : "") + " -D ";
      const fs::path out = tmp_ / ("ddsperf_" + rel + ".txt");
      const std::string seconds = Fmt(o_.ddsperf_seconds);
      // `exec`: the SIGTERM of Stop() must reach ddsperf itself, not only the shell.
      Child pong({"/bin/sh", "-c",
                  "exec " + exe->string() + opts + Fmt(o_.ddsperf_seconds + 3) +
                      " pong > /dev/null 2>&1"});
      const NetCounters net0 = ReadNetCounters();
      Child ping({"/bin/sh", "-c",
                  "exec " + exe->string() + opts + seconds + " ping size 104 > " + out.string() +
                      " 2>&1"});
      const auto rc =
          ping.Wait(std::chrono::milliseconds(static_cast<int>((o_.ddsperf_seconds + 15) * 1e3)));
      if (!rc) ping.Stop(std::chrono::seconds(2));
      const json net = NetJson(net0, ReadNetCounters());
      pong.Stop(std::chrono::seconds(2));
      std::ifstream in(out);
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const auto windows = ParseDdsperfPing(text);
      if (text.size() > 8000) text = text.substr(text.size() - 8000);
      runs.push_back({{"reliability", rel},
                      {"exit_code", rc ? json(*rc) : json(nullptr)},
                      {"windows", windows.size()},
                      {"net", net},
                      {"output", text}});
      if (windows.empty()) continue;
      // The fullest 1 s window (the first one holds discovery and start-up).
      const DdsperfWindow w = *std::max_element(
          windows.begin(), windows.end(),
          [](const DdsperfWindow& a, const DdsperfWindow& b) { return a.count < b.count; });
      auto rtt = [](double one_way_us) { return 2.0 * one_way_us; };
      json e{{"kind", "ddsperf"},
             {"name",
              "ddsperf/cyclone_udp_lo/" + rel + "/listener/" + std::to_string(w.size_bytes) + "B"},
             {"transport", "cyclone_udp_loopback"},
             {"reliability", rel},
             {"dispatch", "listener"},
             {"payload", std::to_string(w.size_bytes) + "B"},
             {"payload_bytes", w.size_bytes},
             {"mode", "afap"},
             {"rate_hz", nullptr},
             {"profiles_file", nullptr},
             {"domain", domain},
             {"echo", "ddsperf pong"},
             {"relays", 0},
             {"hops", 2},
             {"chain", {"ddsperf ping", "ddsperf pong"}},
             {"samples",
              {{"sent", nullptr}, {"received", w.count}, {"lost", nullptr}, {"warmup", nullptr}}},
             {"rtt_us",
              {{"samples", w.count},
               {"min", rtt(w.min_us)},
               {"p50", rtt(w.p50_us)},
               {"p90", rtt(w.p90_us)},
               {"p99", rtt(w.p99_us)},
               {"p99_9", nullptr},
               {"max", rtt(w.max_us)},
               {"mean", rtt(w.mean_us)},
               {"stddev", nullptr}}},
             {"one_way_us",
              {{"samples", w.count},
               {"min", w.min_us},
               {"p50", w.p50_us},
               {"p90", w.p90_us},
               {"p99", w.p99_us},
               {"p99_9", nullptr},
               {"max", w.max_us},
               {"mean", w.mean_us},
               {"stddev", nullptr}}},
             {"ddsperf_window",
              {{"t_s", w.t_s},
               {"seconds", 1},
               {"of_windows", windows.size()},
               {"note", "ddsperf prints (receive - send) / 2 per pong: rtt_us = 2 x its figures"}}},
             {"deadline_misses", {{"ping", nullptr}, {"echo", nullptr}, {"total", nullptr}}},
             {"loop", json::object()},
             {"cpu", {{"ping", nullptr}, {"echo", nullptr}}},
             {"wall_s", o_.ddsperf_seconds},
             {"net", {{"whole_run", net}, {"measurement", nullptr}}},
             {"datasharing", {{"ping_direction", nullptr}, {"reply_direction", nullptr}}}};
      entries.push_back(std::move(e));
    }
    ::unsetenv("CYCLONEDDS_URI");
    return {{"available", true},
            {"note",
             "Cyclone DDS ddsperf ping/pong, loopback-only configuration (127.0.0.1, no "
             "multicast); its best 1 s window per run is an entry of `configurations`"},
            {"cyclonedds_uri", uri},
            {"runs", runs}};
  }

  const std::map<std::string, std::vector<std::int64_t>>& rtts() const { return rtts_; }
  const fs::path& tmp() const { return tmp_; }

 private:
  const RunOptions& o_;
  fs::path tmp_;
  fs::path self_;
  fs::path bare_;
  int n_ = 0;
  std::map<std::string, std::vector<std::int64_t>> rtts_;
};

// What security costs: the secured entry's RTT over the same configuration's without security
// in this run (the entry named the same without "/secured"), if there is one.
void AddSecurityCost(json& secured, const json& entries) {
  std::string plain = secured["name"].get<std::string>();
  plain.erase(plain.size() - std::string{"/secured"}.size());
  for (const json& e : entries) {
    if (e["name"] != plain || !e.contains("rtt_us") || !secured.contains("rtt_us")) continue;
    auto ratio = [&](const char* key) -> json {
      const double den = e["rtt_us"][key].is_number() ? e["rtt_us"][key].get<double>() : 0.0;
      return den > 0 && secured["rtt_us"][key].is_number()
                 ? json(secured["rtt_us"][key].get<double>() / den)
                 : json(nullptr);
    };
    secured["vs_unsecured"] = {{"configuration", plain},
                               {"p50_ratio", ratio("p50")},
                               {"p90_ratio", ratio("p90")},
                               {"p99_ratio", ratio("p99")}};
  }
}

void AddRatios(json& e, const json* udp, const json* bare) {
  auto ratio = [](const json& a, const json* b, const char* key) -> json {
    if (b == nullptr) return nullptr;
    const double den = (*b)["rtt_us"][key].get<double>();
    return den > 0 ? json(a["rtt_us"][key].get<double>() / den) : json(nullptr);
  };
  e["vs_baselines"] = {{"raw_udp", udp ? json((*udp)["name"]) : json(nullptr)},
                       {"bare_fastdds", bare ? json((*bare)["name"]) : json(nullptr)},
                       {"p50_over_raw_udp", ratio(e, udp, "p50")},
                       {"p99_over_raw_udp", ratio(e, udp, "p99")},
                       {"p50_over_bare_fastdds", ratio(e, bare, "p50")},
                       {"p99_over_bare_fastdds", ratio(e, bare, "p99")}};
}

std::string Cell(const json& v, const char* fmt = "%.1f") {
  if (!v.is_number()) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v.get<double>());
  return buf;
}

void PrintTable(const json& report) {
  std::printf("\nRTT in microseconds (one way = RTT / 2); cpu = %% of one core over the run\n");
  std::printf("%-46s %6s %5s %7s %7s %7s %7s %7s %8s %7s %7s %6s %6s %5s %6s %6s\n",
              "configuration", "recv", "lost", "min", "p50", "p90", "p99", "p99.9", "max", "mean",
              "stddev", "xUDP", "xbare", "dl", "cpuP", "cpuE");
  for (const json& e : report["configurations"]) {
    const json& r = e["rtt_us"];
    const json& vs = e.value("vs_baselines", json::object());
    const json& cpu = e["cpu"];
    auto pct = [](const json& c) {
      return c.is_object() ? Cell(c["percent_of_one_core"], "%.0f") : std::string("-");
    };
    std::printf(
        "%-46s %6s %5s %7s %7s %7s %7s %7s %8s %7s %7s %6s %6s %5s %6s %6s\n",
        e["name"].get<std::string>().c_str(), Cell(e["samples"]["received"], "%.0f").c_str(),
        Cell(e["samples"]["lost"], "%.0f").c_str(), Cell(r["min"]).c_str(), Cell(r["p50"]).c_str(),
        Cell(r["p90"]).c_str(), Cell(r["p99"]).c_str(), Cell(r["p99_9"]).c_str(),
        Cell(r["max"]).c_str(), Cell(r["mean"]).c_str(), Cell(r["stddev"]).c_str(),
        Cell(vs.value("p50_over_raw_udp", json()), "%.2f").c_str(),
        Cell(vs.value("p50_over_bare_fastdds", json()), "%.2f").c_str(),
        Cell(e["deadline_misses"]["total"], "%.0f").c_str(), pct(cpu["ping"]).c_str(),
        pct(cpu["echo"]).c_str());
    if (e.contains("vs_unsecured")) {
      const json& v = e["vs_unsecured"];
      std::printf("  security costs: p50 x%s, p90 x%s, p99 x%s (vs %s)\n",
                  Cell(v["p50_ratio"], "%.2f").c_str(), Cell(v["p90_ratio"], "%.2f").c_str(),
                  Cell(v["p99_ratio"], "%.2f").c_str(),
                  v["configuration"].get<std::string>().c_str());
    }
    if (e.contains("error")) std::printf("  ! %s\n", e["error"].get<std::string>().c_str());
    if (e.contains("warning")) std::printf("  ~ %s\n", e["warning"].get<std::string>().c_str());
  }
  const json& m = report["machine"];
  std::printf(
      "\nmachine: %s, %s CPUs, %s, governor %s, load %s\n",
      m.value("cpu_model", json("?")).is_string() ? m["cpu_model"].get<std::string>().c_str() : "?",
      std::to_string(m.value("nproc", 0)).c_str(), m.value("kernel", std::string("?")).c_str(),
      m["governor"].is_string() ? m["governor"].get<std::string>().c_str() : "unreadable",
      m.value("loadavg", std::string("?")).c_str());
  if (report.contains("ddsperf")) {
    const json& d = report["ddsperf"];
    std::printf("ddsperf: %s\n", d.value("note", std::string()).c_str());
  }
}

// Percentile plot: x = percentile on a "nines" axis (-log10(1 - p)), y = RTT [us], log scale.
std::string Plot(const json& report, const std::map<std::string, std::vector<std::int64_t>>& rtts,
                 const fs::path& tmp, const std::string& png) {
  const auto gnuplot = FindInPath("gnuplot");
  if (!gnuplot) return "gnuplot not found: no plot";
  std::string plots;
  int i = 0;
  for (const json& e : report["configurations"]) {
    const std::string name = e["name"];
    const auto it = rtts.find(name);
    if (it == rtts.end() || it->second.empty()) continue;
    std::vector<std::int64_t> v = it->second;
    std::sort(v.begin(), v.end());
    const fs::path dat = tmp / ("plot" + std::to_string(i++) + ".dat");
    std::ofstream out(dat);
    const double n = static_cast<double>(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      const double p = static_cast<double>(k + 1) / n;
      const double nines = p >= 1.0 ? std::log10(n) : -std::log10(1.0 - p);
      out << nines << ' ' << static_cast<double>(v[k]) / 1e3 << '\n';
    }
    if (!plots.empty()) plots += ", ";
    plots += "'" + dat.string() + "' using 1:2 with lines lw 2 title '" + name + "'";
  }
  if (plots.empty()) return "no samples: no plot";
  const fs::path script = tmp / "plot.gp";
  std::ofstream(script) << "set terminal pngcairo size 1280,800 noenhanced\n"
                        << "set output '" << png << "'\n"
                        << "set title 'wmr-latency: round-trip time percentiles'\n"
                        << "set xlabel 'percentile'\nset ylabel 'RTT [us]'\n"
                        << "set logscale y\nset grid\nset key top left\n"
                        << "set xtics ('0' 0, '50' 0.30103, '90' 1, '99' 2, '99.9' 3, '99.99' 4)\n"
                        << "plot " << plots << "\n";
  Child g({gnuplot->string(), script.string()});
  const auto rc = g.Wait(std::chrono::seconds(30));
  return rc && *rc == 0 ? "plot written to " + png : "gnuplot failed";
}

}  // namespace

void ApplyQuick(RunOptions& o) {
  o.transports = {"udp", "shm"};
  o.reliabilities = {"best_effort", "reliable"};
  o.dispatches = {"listener"};
  o.payloads = {"sensor"};
  o.extra = {{"datasharing", "best_effort", "listener", "1k"},
             {"datasharing", "reliable", "listener", "1k"}};
  o.mode = "afap";
  o.count = 2000;
  o.warmup = 100;
  o.baselines = true;
  o.ddsperf_reliabilities = {"reliable"};  // one ddsperf run of 3 s, if it is installed
}

int RunMatrix(const RunOptions& o) {
  std::vector<Combo> combos;
  for (const auto& t : o.transports) {
    for (const auto& r : o.reliabilities) {
      for (const auto& d : o.dispatches) {
        for (const auto& p : o.payloads) {
          for (const auto& echo : o.echoes) {
            for (const int n : o.relays) {
              for (const auto& s : o.security) combos.push_back({t, r, d, p, echo, n, s == "on"});
            }
          }
        }
      }
    }
  }
  combos.insert(combos.end(), o.extra.begin(), o.extra.end());
  // Throws on a bad size, or a payload data sharing cannot carry, before any run.
  std::vector<std::string> payloads;  // of the raw UDP baselines, in order of first use
  for (const Combo& c : combos) {
    CheckPayloadForTransport(c.transport, c.payload);
    if (c.echo == "controller" && c.payload != "sensor") {
      throw std::invalid_argument("--echo controller answers wmr/sensor only: payload '" +
                                  c.payload + "' needs --echo latency");
    }
    if (o.external_echo && (c.echo != "latency" || c.relays != 0)) {
      throw std::invalid_argument("--external-echo runs no controller and no relays");
    }
    if (std::find(payloads.begin(), payloads.end(), c.payload) == payloads.end()) {
      payloads.push_back(c.payload);
    }
  }
  if (std::any_of(combos.begin(), combos.end(), [](const Combo& c) { return c.secured; })) {
    if (o.pki.empty()) throw std::invalid_argument("--security on needs --pki DIR");
    for (const char* id : {"latency", "controller"}) {
      if (!fs::is_regular_file(fs::path(o.pki) / id / "cert.pem")) {
        throw std::invalid_argument("--pki " + o.pki + ": no identity '" + id +
                                    "' (make it with scripts/make-pki.sh " + o.pki +
                                    " --components latency,controller)");
      }
    }
  }
  if (o.external_echo && combos.size() != 1) {
    throw std::invalid_argument("--external-echo runs exactly one configuration");
  }
  Runner runner(o);
  if (std::any_of(combos.begin(), combos.end(),
                  [](const Combo& c) { return c.echo == "controller"; })) {
    runner.CheckController();
  }
  json report{{"tool", "wmr-latency"},
              {"schema", 1},
              {"machine", MachineJson()},
              {"method",
               {{"rtt", "CLOCK_MONOTONIC from just before write() to when the answer is taken"},
                {"one_way", "RTT / 2"},
                {"percentiles", "nearest rank"},
                {"count", o.count},
                {"warmup", o.warmup}}}};
  json entries = json::array();
  std::map<std::string, std::size_t> udp_by_payload;
  std::map<std::string, std::size_t> bare_by_key;
  std::uint32_t domain = o.domain;
  auto next_domain = [&] {
    if (domain > 232) throw std::invalid_argument("out of DDS domain ids (max 232)");
    return domain++;
  };
  bool all_ok = true;
  if (o.baselines) {
    for (const auto& p : payloads) {
      Config c{"raw_udp", "udp", "none", "poll", p, {}, 0, "latency", 0};
      udp_by_payload[p] = entries.size();
      entries.push_back(runner.Complete(c, runner.RunOne(c)));
      all_ok = all_ok && !entries.back().contains("error");
    }
  }
  for (const Combo& k : combos) {
    const fs::path profiles = runner.ProfilesFor(k.transport);
    Config c{"wmr",
             k.transport,
             k.reliability,
             k.dispatch,
             k.payload,
             profiles,
             o.external_echo ? o.domain : next_domain(),
             k.echo,
             k.relays,
             k.secured};
    for (int n = 0; n < k.relays; ++n) next_domain();  // the chain's further domains
    json e = runner.Complete(c, runner.RunOne(c));
    all_ok = all_ok && !e.contains("error") && e["samples"]["received"].get<int>() > 0;
    const std::string key = k.transport + "/" + k.reliability + "/" + k.payload;
    if (k.secured) AddSecurityCost(e, entries);
    entries.push_back(std::move(e));
    if (o.baselines && !bare_by_key.contains(key)) {
      Config b{"bare_fastdds", k.transport,   k.reliability, "listener", k.payload,
               profiles,       next_domain(), "latency",     0};
      bare_by_key[key] = entries.size();
      entries.push_back(runner.Complete(b, runner.RunOne(b)));
      all_ok = all_ok && !entries.back().contains("error");
    }
  }
  for (json& e : entries) {
    if (e["kind"] != "wmr") continue;
    const std::string key = e["transport"].get<std::string>() + "/" +
                            e["reliability"].get<std::string>() + "/" +
                            e["payload"].get<std::string>();
    const auto u = udp_by_payload.find(e["payload"].get<std::string>());
    const auto b = bare_by_key.find(key);
    AddRatios(e, u == udp_by_payload.end() ? nullptr : &entries[u->second],
              b == bare_by_key.end() ? nullptr : &entries[b->second]);
  }
  if (o.baselines) {
    const std::size_t before = entries.size();
    report["ddsperf"] =
        runner.Ddsperf(o.ddsperf_reliabilities.empty() ? o.reliabilities : o.ddsperf_reliabilities,
                       next_domain(), entries);
    const auto u = udp_by_payload.find("sensor");  // the same size on the wire (104 B)
    for (std::size_t i = before; i < entries.size(); ++i) {
      AddRatios(entries[i], u == udp_by_payload.end() ? nullptr : &entries[u->second], nullptr);
    }
  }
  report["configurations"] = std::move(entries);
  PrintTable(report);
  if (!o.plot.empty()) {
    const std::string note = Plot(report, runner.rtts(), runner.tmp(), o.plot);
    std::printf("%s\n", note.c_str());
    report["plot"] = {{"file", o.plot}, {"note", note}};
  }
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    out << report.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write " + o.json);
    std::printf("JSON written to %s\n", o.json.c_str());
  }
  return all_ok ? 0 : 1;
}

}  // namespace wmr::latency
