// A stand-in for wmr-plant and wmr-controller in the launcher's supervision tests. It takes
// their command line (and ignores what it does not use), finds its role in its own file name
// ("...plant..." or "...controller...") and does what the --stand-in-* options say:
//
//   --stand-in-exit N          exit code when it ends by itself (default 0)
//   --stand-in-after S         end by itself after S seconds of wall time (default: never)
//   --stand-in-ignore-sigterm  SIGTERM and SIGINT do nothing (SIGKILL does)
//   --stand-in-publish         plant: wmr/ground_truth seq 0..N (N = duration / 0.01), then end;
//                              controller: wmr/controller_state seq 0..N, then wait
//   --stand-in-skip K          do not publish seq K
//   --stand-in-duration S      the controller's N (it has no --duration; default 1 s)
//
// It logs a few lines to stderr and, on a clean end, writes --stats-file.

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "wmr/dds/node.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/dds/stamp.hpp"

namespace {

using namespace std::chrono_literals;
std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

struct Options {
  std::string role;
  int exit_code{0};
  std::optional<double> after_s;
  bool ignore_sigterm{false};
  bool publish{false};
  std::optional<std::uint64_t> skip;
  std::string pacing{"realtime"};
  std::uint16_t robot_id{1};
  std::uint32_t domain{0};
  std::string profiles;
  double duration_s{1.0};
  std::string stats_file;
};

Options Parse(int argc, char** argv) {
  Options o;
  const std::string self = argv[0];
  o.role = self.find("plant") != std::string::npos ? "plant" : "controller";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--stand-in-exit")
      o.exit_code = std::atoi(next().c_str());
    else if (a == "--stand-in-after")
      o.after_s = std::atof(next().c_str());
    else if (a == "--stand-in-ignore-sigterm")
      o.ignore_sigterm = true;
    else if (a == "--stand-in-publish")
      o.publish = true;
    else if (a == "--stand-in-duration")
      o.duration_s = std::atof(next().c_str());
    else if (a == "--stand-in-skip")
      o.skip = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--pacing")
      o.pacing = next();
    else if (a == "--robot-id")
      o.robot_id = static_cast<std::uint16_t>(std::atoi(next().c_str()));
    else if (a == "--domain")
      o.domain = static_cast<std::uint32_t>(std::atoi(next().c_str()));
    else if (a == "--profiles")
      o.profiles = next();
    else if (a == "--duration")
      o.duration_s = std::atof(next().c_str());
    else if (a == "--stats-file")
      o.stats_file = next();
  }
  return o;
}

void Log(const Options& o, const std::string& line) {
  std::fprintf(stderr, "[stand-in %s] INFO %s\n", o.role.c_str(), line.c_str());
  std::fflush(stderr);
}

wmr::msg::GroundTruth MakeTruth(std::uint16_t robot, std::uint64_t k) {
  wmr::msg::GroundTruth g;
  const double x = static_cast<double>(k);
  g.robot_id(robot);
  g.seq(k);
  g.t_s(x * 0.01);
  g.stamp_ns(wmr::dds::MonotonicNowNs());
  g.x_m(0.1 + 1e-4 * x);
  g.y_m(0.2);
  g.phi_rad(0.26);
  g.xw_m(0.27 + 7.5e-5 * x);
  g.yw_m(0.39);
  g.l_m(0.2);
  g.v_m_s(0.0075);
  g.w_rad_s(0);
  g.w_rw_rad_s(0.4);
  g.w_lw_rad_s(0.4);
  g.e1_m(1e-3 / (1.0 + x));
  g.e2_m(-1e-3 / (1.0 + x));
  g.e3_rad(0.01 / (1.0 + x));
  g.tau_rw_nm(0.1);
  g.tau_lw_nm(-0.1);
  g.ldot_m_s(0);
  g.v_weld_m_s(0.0075);
  g.command_seq(k);
  return g;
}

void Publish(const Options& o) {
  wmr::dds::ParticipantOptions po;
  if (!o.profiles.empty()) po.profiles_file = o.profiles;
  po.domain_id = o.domain;
  wmr::dds::ParticipantFactory factory(po);
  wmr::dds::Node node(factory);
  const auto variant =
      o.pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault;
  const auto n = static_cast<std::uint64_t>(std::llround(o.duration_s / 0.01));
  const auto publish_all = [&](auto writer, auto make) {
    if (!writer.WaitForMatched(1, 5s)) Log(o, "no reader matched within 5 s");
    // Discovery is not symmetric: the writer has matched the reader, but the reader may not have
    // matched the writer yet, and a VOLATILE reader never gets a sample written before its own
    // side of the match (seen: 19 of 51 controller states lost in ~1 run in 10). The real
    // processes write their first sample only after a round trip with their peer, long after
    // discovery settled; this stand-in writes at once, so it waits for discovery to settle.
    std::this_thread::sleep_for(250ms);
    for (std::uint64_t k = 0; k <= n && !g_stop.load(); ++k) {
      if (o.skip && *o.skip == k) continue;
      writer.Write(make(k));
      std::this_thread::sleep_for(200us);
    }
    writer.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
    Log(o, "published seq 0.." + std::to_string(n));
  };
  if (o.role == "plant") {
    // Like the real plant, which steps only on the controller's answer, this one ends only once
    // the controller's states 0..n are out (it reads them, as the launcher does): otherwise it
    // could end, and the launcher stop the controller, before the states were written.
    wmr::dds::Reader<wmr::msg::ControllerState> states =
        node.CreateReader<wmr::msg::ControllerState>(variant);
    publish_all(node.CreateWriter<wmr::msg::GroundTruth>(variant),
                [&](std::uint64_t k) { return MakeTruth(o.robot_id, k); });
    std::set<std::uint64_t> seen;
    wmr::msg::ControllerState c;
    const auto end = std::chrono::steady_clock::now() + 5s;
    while (seen.size() < n + 1 && std::chrono::steady_clock::now() < end && !g_stop.load()) {
      states.WaitForData(10ms);
      while (states.Take(c)) seen.insert(c.seq());
    }
    Log(o, "saw " + std::to_string(seen.size()) + " controller states");
  } else {
    publish_all(node.CreateWriter<wmr::msg::ControllerState>(variant), [&](std::uint64_t k) {
      wmr::msg::ControllerState c;
      c.robot_id(o.robot_id);
      c.seq(k);
      c.t_s(static_cast<double>(k) * 0.01);
      c.s1(0.5 * static_cast<double>(k));
      c.s2(-static_cast<double>(k));
      return c;
    });
    while (!g_stop.load()) std::this_thread::sleep_for(10ms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  struct sigaction sa {};
  sa.sa_handler = o.ignore_sigterm ? SIG_IGN : &OnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  std::string cmd;
  for (int i = 0; i < argc; ++i) cmd += std::string(i ? " " : "") + argv[i];
  Log(o, "pid " + std::to_string(getpid()) + ": " + cmd);
  for (int i = 1; i <= 6; ++i) Log(o, "log line " + std::to_string(i));

  bool ended_by_itself = false;
  try {
    if (o.publish) {
      Publish(o);
      ended_by_itself = o.role == "plant";
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[stand-in %s] ERROR %s\n", o.role.c_str(), e.what());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  while (!ended_by_itself && !g_stop.load()) {
    if (o.after_s &&
        std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(*o.after_s)) {
      ended_by_itself = true;
      break;
    }
    std::this_thread::sleep_for(5ms);
  }
  const int rc = ended_by_itself ? o.exit_code : 0;
  Log(o, ended_by_itself ? "ending by itself with exit code " + std::to_string(rc)
                         : "stopped by a signal");
  if (!o.stats_file.empty()) {
    std::ofstream(o.stats_file) << nlohmann::json{
        {"process", o.role},
        {"cycles", 7},
        {"deadline_misses", 2},
        {"late_commands", o.role == "plant" ? 3 : 0},
        {"safe_state_entries", 1},
        {"jitter_p50_us", 12.5},
        {"exit_reason",
         ended_by_itself ? "done"
                         : "signal"}}.dump();
  }
  return rc;
}
