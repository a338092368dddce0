// wmr-serial-truth-observer: a test tool that subscribes wmr/ground_truth and, at exit (SIGTERM
// or --duration), writes the final errors and the largest errors after --settle seconds of
// simulated time as JSON. Used by tests/serial/hil_controller.py.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "wmr/app/log.hpp"
#include "wmr/app/stop_signal.hpp"
#include "wmr/dds/node.hpp"

int main(int argc, char** argv) {
  using wmr::app::StopSignal;
  namespace app = wmr::app;
  namespace msg = wmr::msg;
  StopSignal stop;
  CLI::App cli_app{"wmr-serial-truth-observer: final and settled errors of wmr/ground_truth"};
  std::uint32_t domain = 0;
  std::string out;
  std::string pacing = "realtime";
  double settle_s = 5.0;
  cli_app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  cli_app.add_option("--out", out, "JSON output file")->required();
  cli_app.add_option("--settle", settle_s, "score errors from this simulated time on [s]");
  cli_app.add_option("--pacing", pacing, "lockstep or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  try {
    cli_app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli_app.exit(e) == 0 ? 0 : 2;
  }
  app::InitLog("wmr-serial-truth-observer", app::LogLevel::kWarn);
  try {
    wmr::dds::ParticipantOptions po;
    po.domain_id = domain;
    wmr::dds::ParticipantFactory factory(po, [](std::string_view) {});
    wmr::dds::Node node(factory);
    auto reader = node.CreateReader<msg::GroundTruth>(
        pacing == "lockstep" ? wmr::dds::QosVariant::kLockstep : wmr::dds::QosVariant::kDefault);
    std::uint64_t samples = 0, safe = 0;
    double max_e1 = 0, max_e2 = 0, max_e3 = 0;
    msg::GroundTruth g, last;
    while (!stop.requested()) {
      reader.WaitForData(std::chrono::milliseconds(100));
      while (reader.Take(g)) {
        ++samples;
        if (g.safe_state()) ++safe;
        if (g.t_s() >= settle_s) {
          max_e1 = std::max(max_e1, std::abs(g.e1_m()));
          max_e2 = std::max(max_e2, std::abs(g.e2_m()));
          max_e3 = std::max(max_e3, std::abs(g.e3_rad()));
        }
        last = g;
      }
    }
    nlohmann::json j = {
        {"samples", samples},
        {"safe_state_samples", safe},
        {"t_s", last.t_s()},
        {"final",
         {{"e1_m", last.e1_m()},
          {"e2_m", last.e2_m()},
          {"e3_rad", last.e3_rad()},
          {"l_m", last.l_m()}}},
        {"max_abs_after_settle", {{"e1_m", max_e1}, {"e2_m", max_e2}, {"e3_rad", max_e3}}}};
    std::ofstream(out) << j.dump(2) << "\n";
  } catch (const std::exception& e) {
    WMR_LOG_ERROR("%s", e.what());
    return 1;
  }
  return 0;
}
