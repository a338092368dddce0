#pragma once

// `wmr-latency` without a subcommand: runs the matrix of configurations, each as a ping process
// and an echo process (this executable, re-executed), the baselines on request, and reports a
// table, a JSON file and a percentile plot. It creates no DDS entity itself: Fast DDS keeps one
// profile store per process, so each configuration's XML file is loaded by its own processes.

#include <cstdint>
#include <string>
#include <vector>

#include "options.hpp"

namespace wmr::latency {

// One configuration of the ping-pong (the matrix is the product of RunOptions' lists, plus
// RunOptions::extra).
struct Combo {
  std::string transport;
  std::string reliability;
  std::string dispatch;
  std::string payload;
  std::string echo{"latency"};  // latency (wmr-latency echo) or controller (wmr-controller)
  int relays{0};                // relay processes between ping and echo
  bool secured{false};          // DDS Security on every participant of the run (RunOptions::pki)
};

struct RunOptions {
  std::vector<std::string> transports{"udp"};
  std::vector<std::string> reliabilities{"best_effort"};
  std::vector<std::string> dispatches{"listener"};
  std::vector<std::string> payloads{"sensor"};
  std::vector<std::string> echoes{"latency"};
  std::vector<int> relays{0};
  // DDS Security: "off" and/or "on" (each configuration once per value, side by side); "on"
  // needs `pki`, a PKI folder of scripts/make-pki.sh with the identity "latency" (and
  // "controller" for --echo controller).
  std::vector<std::string> security{"off"};
  std::string pki;
  std::string controller_exe;       // default: <this exe's dir>/../controller/wmr-controller
  std::string controller_scenario;  // default: the source tree's paper-controllable-sat.yaml
  std::vector<Combo> extra;
  // ddsperf (with --baselines): its runs' reliabilities (empty: the run's own) and length [s].
  std::vector<std::string> ddsperf_reliabilities;
  double ddsperf_seconds{3.0};  // run after the product (--quick: the data-sharing configurations)
  std::string mode{"afap"};
  double rate_hz{100.0};
  std::uint64_t count{2000};
  std::uint64_t warmup{100};
  std::uint32_t domain{100};  // configuration i uses domain + i
  std::string profiles;       // explicit XML file instead of the transport's shipped one
  std::string json;
  std::string plot;
  bool baselines{false};
  bool quick{false};
  bool external_echo{false};  // the echo is started by the user (e.g. in another netns)
  bool keep_temp{false};
  double reply_timeout_s{1.0};
  double startup_timeout_s{20.0};
  std::string log_level{"info"};
};

// Sets the --quick matrix into `o`: udp,shm x best_effort,reliable x listener x sensor, and
// datasharing x best_effort,reliable x listener x 1k (data sharing needs an unkeyed plain type).
void ApplyQuick(RunOptions& o);

// Returns the exit code: 0 when every configuration produced round trips.
int RunMatrix(const RunOptions& o);

}  // namespace wmr::latency
