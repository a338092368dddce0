#include "wmr/launcher/run.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "wmr/app/process_cpu.hpp"
#include "wmr/control/parameter_change.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/dds/participant_limit.hpp"
#include "wmr/launcher/collector.hpp"
#include "wmr/launcher/plan.hpp"
#include "wmr/launcher/report.hpp"
#include "wmr/launcher/session.hpp"
#include "wmr/launcher/supervisor.hpp"
#include "wmr/metrics/samples.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/scoring/rows.hpp"
#include "wmr/scoring/sample_join.hpp"

namespace wmr::launcher {
namespace fs = std::filesystem;

// session.hpp states the scenario's bound again (wmr_launcher_core does not link the scenario
// reader); a session's duration_s overrides the scenario's, so the two must not drift apart.
static_assert(kMaxSessionSeconds == scenario::kMaxDurationS);
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr auto kDrainAfterPlant = 1s;  // for the last ground truth in flight
constexpr auto kSupervisePeriod = 10ms;
constexpr auto kProgressPeriod = 1s;

std::atomic<int> g_signal{0};
extern "C" void OnSignal(int signal) { g_signal.store(signal); }

// Installs the SIGINT/SIGTERM handlers for the run, restores the previous ones after.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal.store(0);
    struct sigaction sa {};
    sa.sa_handler = &OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

void Say(const std::string& line) { std::cerr << "wmr-hil: " << line << "\n" << std::flush; }

nlohmann::json ReadStats(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return nullptr;
  try {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    return {{"error", std::string("unreadable stats file: ") + e.what()}};
  }
}

// The output folder: stale outputs of an earlier run removed, DIR/session.yaml written.
void PrepareOutputs(const Plan& plan, const fs::path& session_file) {
  const fs::path& dir = plan.out_dir;
  fs::create_directories(dir);
  for (const char* stale : {"samples.csv", "summary.json", "plant.stats.json",
                            "controller.stats.json", "recorder.stats.json", "fleet.csv"}) {
    fs::remove(dir / stale);
  }
  for (const PlannedRobot& robot : plan.robots) {
    fs::create_directories(robot.dir);
    for (const char* stale : {"samples.csv", "summary.json"}) fs::remove(robot.dir / stale);
  }
  // fleet_mode instances: the robots files the one plant and the one controller read.
  for (const char* component : {"plant", "controller"}) {
    if (!plan.instances()) break;
    const fs::path file = RobotsFilePath(plan, component);
    std::ofstream out(file);
    out << RobotsFileText(plan, component);
    if (!out) throw std::runtime_error("cannot write " + file.string());
  }
  for (std::size_t i = 0; i < plan.processes.size(); ++i) {
    const PlannedProcess& p = plan.processes[i];
    fs::remove(p.stats_file);
    // Instances: each robot's counters of a shared process, in the robot's folder.
    const bool shared = plan.instances() && !p.robot && p.component != "recorder";
    for (std::size_t k = 0; shared && k < plan.robots.size(); ++k) {
      fs::remove(RobotStatsFileOf(plan, k, p.stats_file));
    }
    // A restart's files from an earlier run would be taken for this run's.
    const bool restarts = p.restart.when == RestartPolicy::When::kOnFailure;
    for (unsigned n = 1; restarts && n <= p.restart.max_restarts; ++n) {
      const PlannedProcess r = RestartOf(plan, i, n);
      fs::remove(r.stats_file);
      for (std::size_t k = 0; shared && k < plan.robots.size(); ++k) {
        fs::remove(RobotStatsFileOf(plan, k, r.stats_file));
      }
      fs::remove(r.log);
      if (p.component == "recorder") {
        fs::remove(dir / (plan.session.name + ".restart" + std::to_string(n) + ".mcap"));
      }
    }
    // A link left by an earlier run would look like the emulator's pty: only links go.
    if (p.makes_port && fs::is_symlink(p.port)) fs::remove(p.port);
  }
  std::ofstream yaml(dir / "session.yaml");
  yaml << "# The session as wmr-hil ran it (" << session_file.string()
       << " with defaults and command-line overrides); wmr-hil run can run it again.\n"
       << ToYaml(plan.session, plan.duration_s) << "\n";
  if (!yaml) throw std::runtime_error("cannot write " + (dir / "session.yaml").string());
}

void PrintProgress(const Collector& collector, double duration_s) {
  const Progress p = collector.progress();
  char line[256];
  std::snprintf(line, sizeof line,
                "t=%.2f/%.2f s  ground_truth=%llu  deadline_misses=%llu  late_commands=%llu  "
                "safe_state=%s",
                p.last_t_s, duration_s, static_cast<unsigned long long>(p.ground_truth),
                static_cast<unsigned long long>(p.deadline_misses),
                static_cast<unsigned long long>(p.late_samples), p.safe_state ? "yes" : "no");
  Say(line);
}

// Polls the supervisor until every process has been reaped, the progress line once a second.
void Supervise(Supervisor& supervisor, const Collector& collector, const Plan& plan, bool quiet) {
  auto next_progress = Clock::now() + kProgressPeriod;
  for (;;) {
    if (const int sig = g_signal.load(); sig != 0) supervisor.Interrupt(sig);
    supervisor.SetPlantCycle(collector.progress().last_seq);
    const auto now = Clock::now();
    if (supervisor.Poll(now)) return;
    if (!quiet && now >= next_progress) {
      PrintProgress(collector, plan.duration_s);
      next_progress += kProgressPeriod;
      if (next_progress < now) next_progress = now + kProgressPeriod;
    }
    std::this_thread::sleep_for(kSupervisePeriod);
  }
}

// The samples and the summary; the exit code.
// summary.json (samples.csv was written during the run, by the Collector).
int WriteOutputs(const Plan& plan, const Report& report) {
  try {
    std::ofstream out(plan.out_dir / "summary.json");
    out << report.summary.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + (plan.out_dir / "summary.json").string());
  } catch (const std::exception& e) {
    Say(e.what());
    return report.exit_code == app::ToInt(app::ExitCode::kOk) ? app::ToInt(app::ExitCode::kError)
                                                              : report.exit_code;
  }
  return report.exit_code;
}

// What a run needs before anything starts: the session and its scenario (the launcher needs the
// period, the duration and the path), the profiles every participant uses, the plan, the output
// folder. `exit_code` is not kOk when the run cannot start (the message is said).
struct Prepared {
  scenario::Scenario scenario;
  std::vector<scenario::Scenario> robot_scenarios;  // a fleet: by Plan::robots index
  std::unique_ptr<dds::ParticipantFactory> factory;
  Plan plan;
  int exit_code{app::ToInt(app::ExitCode::kOk)};
};

Prepared Prepare(const RunOptions& o) {
  Prepared r;
  const auto fail = [&r](app::ExitCode code, const std::string& why) {
    Say(why);
    r.exit_code = app::ToInt(code);
    return std::move(r);
  };
  Session session;
  try {
    session = ApplyOverrides(LoadSession(o.session_file), o.overrides);
    r.scenario = scenario::LoadScenario(session.scenario.string(), ScenarioOverrides(session));
    // The values, against the controller's parameters (wmr-controller checks them again).
    control::CheckedScheduledChanges(
        session.scheduled_changes,
        scenario::LoadScenario(session.scenario.string(), session.controller.set).controller);
    for (const RobotSpec& robot : session.robots) {
      const Session one = RobotSession(session, robot);
      try {
        r.robot_scenarios.push_back(
            scenario::LoadScenario(one.scenario.string(), ScenarioOverrides(one)));
        control::CheckedScheduledChanges(
            one.scheduled_changes,
            scenario::LoadScenario(one.scenario.string(), one.controller.set).controller);
      } catch (const std::exception& e) {
        throw std::runtime_error(RobotName(robot.robot_id) + ": " + e.what());
      }
    }
  } catch (const std::exception& e) {
    return fail(app::ExitCode::kBadInput, "bad session: " + std::string(e.what()));
  }
  try {
    dds::ParticipantOptions po;
    po.profiles_file = session.dds_profiles;
    po.domain_id = session.domain_id;
    po.security_dir = session.dds_security;
    po.security_identity = "launcher";  // reads wmr/ground_truth, controller_state, health
    r.factory = std::make_unique<dds::ParticipantFactory>(po, [&o](std::string_view line) {
      if (!o.quiet) Say(std::string(line));
    });
  } catch (const std::exception& e) {
    return fail(app::ExitCode::kBadInput,
                std::string(session.dds_security.empty() ? "bad DDS profiles: "
                                                         : "bad DDS profiles or PKI: ") +
                    e.what());
  }
  try {
    PlanInputs inputs{o.out_dir, r.factory->profiles().file, r.scenario.duration_s,
                      r.scenario.Steps(),
                      DefaultExecutableLookup(o.bin_dir, o.compiled_executables)};
    for (const scenario::Scenario& sc : r.robot_scenarios) {
      inputs.robots.emplace_back(sc.duration_s, sc.Steps());
    }
    r.plan = MakePlan(session, inputs);
    CheckParticipantLimit(r.plan, dds::ParticipantLimit(*r.factory), r.factory->profiles().file);
  } catch (const PlanError& e) {
    return fail(app::ExitCode::kBadInput, e.what());
  }
  for (const auto& line : r.plan.notes) Say(line);
  if (r.plan.truth == TruthSource::kEmulator && !o.quiet) {
    Say("note: plant kind " + session.plant.kind +
        ": wmr/ground_truth is the emulator's true state (wmr-board-sim --publish-truth), for "
        "scoring only; the controller sees only what the board reports");
  }
  try {
    PrepareOutputs(r.plan, o.session_file);
  } catch (const std::exception& e) {
    return fail(app::ExitCode::kError,
                "cannot write the output folder " + r.plan.out_dir.string() + ": " + e.what());
  }
  return r;
}

// The processes' stats files (each one's last attempt) and the failed attempts' (by fault).
std::vector<nlohmann::json> StatsOf(const Plan& plan, const Supervisor& supervisor) {
  std::vector<nlohmann::json> stats;
  for (std::size_t i = 0; i < plan.processes.size(); ++i) {
    const ProcessOutcome& out = supervisor.outcomes()[i];
    stats.push_back(
        ReadStats(out.stats_file.empty() ? plan.processes[i].stats_file : out.stats_file));
  }
  return stats;
}
std::vector<nlohmann::json> FaultStatsOf(const Supervisor& supervisor) {
  std::vector<nlohmann::json> fault_stats;
  for (const Fault& f : supervisor.faults()) {
    // A stopped process's stats file is its attempt's final one, read with the others.
    fault_stats.push_back(f.kind == Fault::Kind::kDied ? ReadStats(f.stats_file) : nullptr);
  }
  return fault_stats;
}

// A fleet's end: each robot's samples.csv finished and its summary.json from its own processes
// (RobotPlan), then the fleet's summary.json and fleet.csv.
int FinishFleet(const RunOptions& o, const Prepared& run, Collector& collector,
                const Supervisor& supervisor, double wall_s) {
  const Plan& plan = run.plan;
  const std::vector<nlohmann::json> stats = StatsOf(plan, supervisor);
  const std::vector<nlohmann::json> fault_stats = FaultStatsOf(supervisor);
  const auto gt_counts = collector.ground_truth_counts();
  const auto cs_counts = collector.controller_state_counts();
  const double cpu_s = app::ProcessCpuSeconds().total();
  std::vector<RobotReport> robots;
  bool samples_ok = true;
  int rc = app::ToInt(app::ExitCode::kOk);
  for (std::size_t k = 0; k < plan.robots.size(); ++k) {
    const PlannedRobot& robot = plan.robots[k];
    const scenario::Scenario& scenario = run.robot_scenarios.at(k);
    std::vector<std::size_t> indices;
    const Plan one = RobotPlan(plan, k, &indices);
    std::vector<ProcessOutcome> outcomes;
    std::vector<nlohmann::json> one_stats;
    // Instances: a shared plant's or controller's counters of this robot are in its folder.
    const auto shared = [&plan](std::size_t i) {
      return plan.instances() && !plan.processes[i].robot &&
             plan.processes[i].component != "recorder";
    };
    for (std::size_t i : indices) {
      outcomes.push_back(supervisor.outcomes()[i]);
      if (shared(i)) {
        const ProcessOutcome& out = supervisor.outcomes()[i];
        outcomes.back().stats_file = RobotStatsFileOf(
            plan, k, out.stats_file.empty() ? plan.processes[i].stats_file : out.stats_file);
        one_stats.push_back(ReadStats(outcomes.back().stats_file));
      } else {
        one_stats.push_back(stats[i]);
      }
    }
    std::vector<nlohmann::json> one_fault_stats;
    std::vector<Fault> faults =
        RobotFaults(supervisor.faults(), indices, fault_stats, &one_fault_stats);
    for (std::size_t f = 0; f < faults.size(); ++f) {
      const std::size_t i = indices[faults[f].process];
      if (shared(i) && faults[f].kind == Fault::Kind::kDied && !faults[f].stats_file.empty()) {
        one_fault_stats[f] = ReadStats(RobotStatsFileOf(plan, k, faults[f].stats_file));
      }
    }
    scoring::JoinResult join;
    try {
      join = collector.FinishJoin(robot.spec.robot_id);
      if (std::ifstream csv(robot.dir / "samples.csv"); csv) join.rows = metrics::ReadCsv(csv);
    } catch (const std::exception& e) {
      Say(e.what());
      samples_ok = false;
    }
    Report report = MakeReport(
        {one, o.session_file, scenario.name, scoring::SummaryOptionsFor(scenario.plant),
         scenario.plant.sensor.source == model::ErrorSource::kPotentiometer, supervisor.end(),
         outcomes, one_stats, join, collector.health(robot.spec.robot_id), gt_counts, cs_counts,
         wall_s, cpu_s, o.quiet, std::move(faults), std::move(one_fault_stats)});
    std::ofstream out(robot.dir / "summary.json");
    out << report.summary.dump(2) << "\n";
    if (!out) {
      Say("cannot write " + (robot.dir / "summary.json").string());
      rc = app::ToInt(app::ExitCode::kError);
    }
    if (!o.quiet || report.exit_code != app::ToInt(app::ExitCode::kOk)) {
      Plan shown = one;  // the line names the robot's folder
      shown.out_dir = robot.dir;
      Say(RobotName(robot.spec.robot_id) + ": " +
          FinalLine(shown, join, wall_s, report.exit_code == app::ToInt(app::ExitCode::kOk)));
    }
    robots.push_back({robot.spec.robot_id, scenario.name, robot.dir, std::move(report)});
  }
  const scoring::JoinResult no_join;
  const std::map<std::string, HealthView> no_health;
  const Report fleet = MakeFleetReport({plan,
                                        o.session_file,
                                        "",
                                        {},
                                        false,
                                        supervisor.end(),
                                        supervisor.outcomes(),
                                        stats,
                                        no_join,
                                        no_health,
                                        gt_counts,
                                        cs_counts,
                                        wall_s,
                                        cpu_s,
                                        o.quiet,
                                        supervisor.faults(),
                                        fault_stats},
                                       robots);
  for (const auto& line : fleet.lines) Say(line);
  const int written = WriteOutputs(plan, fleet);
  std::ofstream table(plan.out_dir / "fleet.csv");
  table << FleetCsv(fleet.summary["fleet"]);
  if (!table) {
    Say("cannot write " + (plan.out_dir / "fleet.csv").string());
    rc = app::ToInt(app::ExitCode::kError);
  }
  if (rc == app::ToInt(app::ExitCode::kOk)) rc = written;
  if (!samples_ok && rc == app::ToInt(app::ExitCode::kOk)) rc = app::ToInt(app::ExitCode::kError);
  const bool ok = rc == app::ToInt(app::ExitCode::kOk);
  if (!o.quiet || !ok) {
    Say(plan.session.name + ": " + (ok ? "done" : "FAILED") + ": " +
        std::to_string(plan.robots.size()) + " robots in " +
        FormatDouble(static_cast<double>(static_cast<long long>(wall_s * 10)) / 10) + " s; wrote " +
        plan.out_dir.string() + " (fleet.csv, robot-<id>/)");
  }
  return rc;
}

}  // namespace

int RunSession(const RunOptions& o) {
  const auto t0 = Clock::now();
  Prepared run = Prepare(o);
  if (run.exit_code != app::ToInt(app::ExitCode::kOk)) return run.exit_code;
  const Plan& plan = run.plan;
  const scenario::Scenario& scenario = run.scenario;

  // The launcher's readers exist before any process starts, so no sample is written before.
  std::unique_ptr<Collector> collector;
  try {
    std::vector<CollectedRobot> robots;
    for (const PlannedRobot& r : plan.robots) {
      robots.push_back({r.spec.robot_id, r.dir / "samples.csv", r.last_seq});
    }
    if (robots.empty()) {
      robots.push_back({plan.session.robot_id, plan.out_dir / "samples.csv", plan.last_seq});
    }
    collector = std::make_unique<Collector>(*run.factory,
                                            plan.session.pacing == Pacing::kLockstep
                                                ? dds::QosVariant::kLockstep
                                                : dds::QosVariant::kDefault,
                                            std::move(robots));
  } catch (const std::exception& e) {
    Say("cannot create the launcher's DDS readers: " + std::string(e.what()));
    return app::ToInt(app::ExitCode::kError);
  }

  SignalGuard signals;
  ChildProcessHost host(plan.processes.size());
  Supervisor supervisor(plan, host, t0, &Say, o.quiet);
  supervisor.WatchExternal(collector.get());  // kind external: seen through wmr/health
  Supervise(supervisor, *collector, plan, o.quiet);
  if (supervisor.end() == End::kPlantFinished && plan.truth != TruthSource::kNone) {
    const auto drain_end = Clock::now() + kDrainAfterPlant;
    while (!collector->complete() && Clock::now() < drain_end) {
      std::this_thread::sleep_for(10ms);
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!o.quiet) PrintProgress(*collector, plan.duration_s);

  if (plan.session.fleet()) {
    return FinishFleet(o, run, *collector, supervisor, wall_s);
  }
  const auto health = collector->health();
  const auto gt_counts = collector->ground_truth_counts();
  const auto cs_counts = collector->controller_state_counts();
  scoring::JoinResult join;
  bool samples_ok = true;
  try {
    join = collector->FinishJoin();
    // The rows went to samples.csv as they came; the summary is computed from the file as
    // written (metrics::WriteCsv's doubles read back exactly).
    if (std::ifstream csv(plan.out_dir / "samples.csv"); csv) join.rows = metrics::ReadCsv(csv);
  } catch (const std::exception& e) {
    Say(e.what());
    samples_ok = false;
  }
  collector.reset();
  const std::vector<nlohmann::json> stats = StatsOf(plan, supervisor);
  const std::vector<nlohmann::json> fault_stats = FaultStatsOf(supervisor);
  const Report report = MakeReport(
      {plan, o.session_file, scenario.name, scoring::SummaryOptionsFor(scenario.plant),
       scenario.plant.sensor.source == model::ErrorSource::kPotentiometer, supervisor.end(),
       supervisor.outcomes(), stats, join, health, gt_counts, cs_counts, wall_s,
       app::ProcessCpuSeconds().total(), o.quiet, supervisor.faults(), fault_stats});
  for (const auto& line : report.lines) Say(line);
  int rc = WriteOutputs(plan, report);
  if (!samples_ok && rc == app::ToInt(app::ExitCode::kOk)) rc = app::ToInt(app::ExitCode::kError);
  const bool ok = rc == app::ToInt(app::ExitCode::kOk);
  if (!o.quiet || !ok) Say(FinalLine(plan, join, wall_s, ok));
  return rc;
}

}  // namespace wmr::launcher
