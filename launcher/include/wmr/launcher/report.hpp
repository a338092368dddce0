#pragma once

// The report of a run: summary.json and the console lines after the processes have ended, a pure
// function of the plan, how the run ended and what was collected (nothing here reads a file or
// touches DDS; the caller reads the stats files and writes the outputs).

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wmr/dds/endpoint_status.hpp"
#include "wmr/launcher/collector.hpp"
#include "wmr/launcher/plan.hpp"
#include "wmr/launcher/supervisor.hpp"
#include "wmr/metrics/summary.hpp"
#include "wmr/scoring/sample_join.hpp"

namespace wmr::launcher {

struct ReportInputs {
  const Plan& plan;
  std::filesystem::path session_file;  // as given on the command line
  std::string scenario_name;
  metrics::SummaryOptions summary_options;
  bool potentiometer_sensor{false};  // Eq. (40): e1 not observable
  End end{End::kFailed};
  const std::vector<ProcessOutcome>& outcomes;  // by Plan::processes index
  const std::vector<nlohmann::json>& stats;     // each process's stats file (null if none)
  const scoring::JoinResult& join;
  const std::map<std::string, HealthView>& health;  // by the process's own name
  dds::EndpointCounts ground_truth_counts;
  dds::EndpointCounts controller_state_counts;
  double wall_s{0};
  double cpu_s{0};
  bool quiet{false};
  std::vector<Fault> faults{};  // Supervisor::faults()
  // By faults index: the stats file the failed attempt wrote (null if none: a SIGKILL).
  std::vector<nlohmann::json> fault_stats{};
};

struct Report {
  nlohmann::json summary;  // summary.json
  int exit_code{0};        // app::ExitCode: kOk, kError, kInterrupted
  // Console lines (without "wmr-hil: "), in order: notes (only when not quiet) and failures.
  std::vector<std::string> lines;
};

Report MakeReport(const ReportInputs& inputs);

// The last console line: "NAME: done: 14001 samples (140 s of robot time) in 3.1 s; wrote DIR".
std::string FinalLine(const Plan& plan, const scoring::JoinResult& join, double wall_s, bool ok);

// summary.json faults[k]: the fault, what the launcher did and what the other processes did
// (their safe-state events from their stats files between this fault and the next, whether they
// kept running), and the same in sentences (`consequences`).
nlohmann::json FaultJson(const ReportInputs& inputs, std::size_t k);

// A fleet (Plan::robots): robot k's report is MakeReport over RobotPlan(plan, k) with its
// processes' outcomes and stats, its join, its health and its faults (RobotFaults); the fleet's
// is made from those.
struct RobotReport {
  std::uint16_t robot_id{1};
  std::string scenario_name;
  std::filesystem::path dir;  // where its samples.csv and summary.json are
  Report report;
};

// The faults of the processes `indices` (a RobotPlan's, by index in the whole plan), renumbered
// as in that plan (Fault::process, Fault::running), with their failed attempts' stats.
std::vector<Fault> RobotFaults(const std::vector<Fault>& faults,
                               const std::vector<std::size_t>& indices,
                               const std::vector<nlohmann::json>& fault_stats,
                               std::vector<nlohmann::json>* robot_fault_stats);

// The fleet's summary.json: the session, the runner, every process, every fault (`all`: the
// whole plan, its outcomes, stats and faults; its join and health are not used), the counters
// summed over the robots, and `fleet`: one row per robot (FleetRow). Exit code: the worst of the
// robots'. Console lines: each robot's, prefixed "robot-<id>: ".
Report MakeFleetReport(const ReportInputs& all, const std::vector<RobotReport>& robots);
// One row of the fleet table from a robot's summary.json.
nlohmann::json FleetRow(const RobotReport& robot);
// fleet.csv: a header and one line per row of summary.json `fleet`.
std::string FleetCsv(const nlohmann::json& fleet);

// With the potentiometer sensor (40) the convergence of what the controller sees, e2 and e3
// (summary.json convergence_observable).
nlohmann::json ObservableConvergence(const std::vector<metrics::SampleRow>& rows,
                                     const metrics::SummaryOptions& options);

}  // namespace wmr::launcher
