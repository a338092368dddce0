#include "wmr/launcher/run.hpp"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "wmr/app/process_cpu.hpp"
#include "wmr/dds/participant_factory.hpp"
#include "wmr/launcher/collector.hpp"
#include "wmr/launcher/process.hpp"
#include "wmr/launcher/session.hpp"
#include "wmr/metrics/samples.hpp"
#include "wmr/metrics/summary.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/scoring/rows.hpp"
#include "wmr/scoring/sample_join.hpp"

namespace wmr::launcher {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr auto kStopGrace = 3s;        // SIGTERM -> SIGKILL
constexpr auto kDrainAfterPlant = 1s;  // for the last ground truth in flight
constexpr auto kSupervisePeriod = 20ms;
constexpr auto kProgressPeriod = 1s;
constexpr std::size_t kLogTailLines = 5;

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

// What the sim processes' exit codes mean (their contract, issue 3).
std::string Meaning(const ExitStatus& s) {
  if (s.signaled) return "";
  switch (s.code) {
    case 1:
      return " (error)";
    case 2:
      return " (bad configuration or usage)";
    case 3:
      return " (a peer never appeared within the startup timeout)";
    case 4:
      return " (a peer was lost during the lockstep run)";
    default:
      return "";
  }
}

std::string Tail(const ChildProcess& c) {
  std::string out = "last lines of " + c.log().string() + ":";
  const auto lines = TailLines(c.log(), kLogTailLines);
  if (lines.empty()) out += " (empty)";
  for (const auto& l : lines) out += "\n    " + l;
  return out;
}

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

// A counter summed over the processes' stats files (a missing key counts as absent).
std::uint64_t SumStat(const nlohmann::json& processes, const std::string& key) {
  std::uint64_t sum = 0;
  for (const auto& [name, p] : processes.items()) {
    if (!p.is_object() || !p.contains("stats")) continue;
    const auto& stats = p["stats"];
    if (stats.is_object() && stats.contains(key) && stats[key].is_number()) {
      sum += stats[key].get<std::uint64_t>();
    }
  }
  return sum;
}

// One process to start: a component's kind may start several (emulator, then bridge).
struct Launch {
  std::string name;       // "plant", or "plant.board" for a kind with several processes
  std::string component;  // "plant", "controller", "recorder"
  const ComponentSpec* spec;
  const KindRow* kind;
  const ProcessRow* process;
  fs::path executable;
  fs::path port;  // serial kinds: the device or the emulator's pty link
};

std::string ProcessName(const std::string& component, const ProcessRow& p) {
  return p.suffix.empty() ? component : component + "." + std::string{p.suffix};
}

// Waits for the path a process creates (wmr-board-sim's --pty-link); false if the process ended
// or `timeout` passed first.
bool WaitForPort(ChildProcess& child, const fs::path& port, Clock::duration timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline && g_signal.load() == 0) {
    std::error_code ec;
    if (fs::exists(port, ec)) return true;  // follows the symlink: the pty slave exists
    if (!child.running()) return false;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

enum class End { kPlantFinished, kFailed, kWatchdog, kInterrupted };
std::string_view ToString(End e) {
  switch (e) {
    case End::kPlantFinished:
      return "plant-finished";
    case End::kFailed:
      return "process-failed";
    case End::kWatchdog:
      return "watchdog";
    case End::kInterrupted:
      return "interrupted";
  }
  return "?";
}

// With the potentiometer sensor (40) the along-track error e1 is not observable (e1 = -r_s sin e3):
// the summary's convergence (e1, e2, e3 within tolerance) never comes. This is the same rule on
// what the controller can see, e2 and e3: the first time from which both stay within
// tolerance up to the first joint of the path (metrics::Summarize's rule without e1).
nlohmann::json ObservableConvergence(const std::vector<metrics::SampleRow>& rows,
                                     const metrics::SummaryOptions& o) {
  const auto within = [&o](const metrics::SampleRow& r) {
    return std::abs(r.e2) < o.tolerance_e12_m && std::abs(r.e3) < o.tolerance_e3_rad;
  };
  const double first_joint =
      o.joint_times_s.empty() ? std::numeric_limits<double>::infinity() : o.joint_times_s.front();
  std::size_t horizon = 0;
  while (horizon < rows.size() && rows[horizon].t < first_joint) ++horizon;
  nlohmann::json time = nullptr;
  if (horizon > 0 && within(rows[horizon - 1])) {
    std::size_t i = horizon - 1;
    while (i > 0 && within(rows[i - 1])) --i;
    time = rows[i].t;
  }
  return {{"time_s", time},
          {"errors", {"e2", "e3"}},
          {"e2_mm", o.tolerance_e12_m * 1e3},
          {"e3_deg", o.tolerance_e3_rad * 180.0 / 3.14159265358979323846},
          {"held_until_s", std::min(first_joint, rows.empty() ? 0.0 : rows.back().t)},
          {"note",
           "potentiometer sensor (40): e1 is not observable, so convergence_time_s (e1, e2, e3) "
           "stays null; this is the convergence of e2 and e3, what the controller sees"}};
}

}  // namespace

int RunSession(const RunOptions& o) {
  const auto t0 = Clock::now();
  // 1. The session and its scenario (the launcher needs the period, the duration and the path).
  Session session;
  scenario::Scenario scenario;
  try {
    session = LoadSession(o.session_file);
    if (o.domain_id) {
      if (*o.domain_id > 232) throw config::ConfigError("--domain: must be 0..232");
      session.domain_id = *o.domain_id;
    }
    if (o.duration_s) {
      if (!(*o.duration_s > 0)) throw config::ConfigError("--duration: must be > 0");
      session.duration_s = *o.duration_s;
    }
    if (o.watchdog_s) {
      if (!(*o.watchdog_s > 0)) throw config::ConfigError("--watchdog: must be > 0");
      session.watchdog_s = *o.watchdog_s;
    }
    session.plant.set.insert(session.plant.set.end(), o.set_plant.begin(), o.set_plant.end());
    session.controller.set.insert(session.controller.set.end(), o.set_controller.begin(),
                                  o.set_controller.end());
    std::vector<std::string> overrides = session.plant.set;
    if (session.duration_s) overrides.push_back("duration_s=" + FormatDouble(*session.duration_s));
    scenario = scenario::LoadScenario(session.scenario.string(), overrides);
  } catch (const std::exception& e) {
    Say("bad session: " + std::string(e.what()));
    return kExitBadInput;
  }
  const double duration_s = scenario.duration_s;
  const std::uint64_t last_seq = scenario.Steps();
  const bool lockstep = session.pacing == Pacing::kLockstep;

  // 2. The executables, before anything starts.
  std::vector<Launch> components;
  std::vector<std::pair<std::string, const ComponentSpec*>> wanted;
  if (session.recorder_enabled) wanted.emplace_back("recorder", &session.recorder);
  wanted.emplace_back("controller", &session.controller);
  wanted.emplace_back("plant", &session.plant);
  const fs::path dir = o.out_dir;
  TruthSource truth_source = TruthSource::kSimulator;
  for (const auto& [name, spec] : wanted) {
    const KindRow* row = FindKind(name, spec->kind);
    if (row == nullptr) {
      Say("bad session: components." + name + ".kind = '" + spec->kind + "' has no command");
      return kExitBadInput;
    }
    if (name == "plant") truth_source = row->truth;
    if (row->processes.empty()) {
      Say("note: components." + name + " is kind: " + spec->kind + ": not started" +
          (name == "controller" ? "; nothing will answer wmr/sensor, so the plant should stop "
                                  "after its startup timeout"
                                : ""));
      continue;
    }
    fs::path port;
    if (row->serial) port = spec->port.empty() ? dir / (name + ".pty") : spec->port;
    for (const ProcessRow& process : row->processes) {
      const std::string exe_name{process.executable};
      const auto compiled = o.compiled_executables.find(exe_name);
      std::vector<fs::path> looked;
      fs::path exe = FindExecutable(
          exe_name, o.bin_dir,
          compiled == o.compiled_executables.end() ? fs::path{} : compiled->second, &looked);
      if (exe.empty()) {
        std::string where;
        for (const auto& l : looked) where += "\n    " + l.string();
        Say(name + ": no executable " + exe_name +
            " (build it, or pass --bin-dir); looked in:" + where);
        return kExitBadInput;
      }
      components.push_back({ProcessName(name, process), name, spec, row, &process, exe, port});
    }
  }
  const auto ender = std::find_if(components.begin(), components.end(),
                                  [](const Launch& c) { return c.process->ends_session; });
  if (ender == components.end()) {
    Say("bad session: components.plant is not started: the session would never end");
    return kExitBadInput;
  }
  const std::string ender_component = ender->component;
  if (truth_source == TruthSource::kEmulator && !o.quiet) {
    Say("note: plant kind " + session.plant.kind +
        ": wmr/ground_truth is the emulator's true state (wmr-board-sim --publish-truth), for "
        "scoring only; the controller sees only what the board reports");
  }

  // 3. The output folder and the resolved session.
  try {
    fs::create_directories(dir);
    for (const char* stale : {"samples.csv", "summary.json", "plant.stats.json",
                              "controller.stats.json", "recorder.stats.json"}) {
      fs::remove(dir / stale);
    }
    for (const auto& c : components) {
      fs::remove(dir / (c.name + ".stats.json"));
      // A link left by an earlier run would look like the emulator's pty: only links go.
      if (c.process->makes_port && fs::is_symlink(c.port)) fs::remove(c.port);
    }
    std::ofstream yaml(dir / "session.yaml");
    yaml << "# The session as wmr-hil ran it (" << o.session_file.string()
         << " with defaults and command-line overrides); wmr-hil run can run it again.\n"
         << ToYaml(session, duration_s) << "\n";
    if (!yaml) throw std::runtime_error("cannot write " + (dir / "session.yaml").string());
  } catch (const std::exception& e) {
    Say("cannot write the output folder " + dir.string() + ": " + e.what());
    return kExitFailed;
  }

  // 4. The launcher's participant and readers (before any process starts, so no sample is
  // written before they exist).
  std::unique_ptr<dds::ParticipantFactory> factory;
  std::unique_ptr<Collector> collector;
  try {
    dds::ParticipantOptions po;
    po.profiles_file = session.dds_profiles;
    po.domain_id = session.domain_id;
    factory = std::make_unique<dds::ParticipantFactory>(po, [&](std::string_view line) {
      if (!o.quiet) Say(std::string(line));
    });
  } catch (const std::exception& e) {
    Say("bad DDS profiles: " + std::string(e.what()));
    return kExitBadInput;
  }
  try {
    collector = std::make_unique<Collector>(
        *factory, lockstep ? dds::QosVariant::kLockstep : dds::QosVariant::kDefault,
        session.robot_id);
  } catch (const std::exception& e) {
    Say("cannot create the launcher's DDS readers: " + std::string(e.what()));
    return kExitFailed;
  }

  // 5. Start (controller first: the plant waits for it) and supervise.
  SignalGuard signals;
  std::vector<std::unique_ptr<ChildProcess>> children;
  ChildProcess* plant = nullptr;  // the process whose clean exit ends the session
  End end = End::kFailed;
  std::string failure;
  for (const auto& c : components) {
    LaunchContext ctx{session,
                      factory->profiles().file,
                      duration_s,
                      dir / (c.name + ".stats.json"),
                      session.recorder_enabled ? 1 : 0,
                      c.port};
    std::vector<std::string> argv{c.executable.string()};
    const auto rest = c.process->make_args(ctx, *c.spec);
    argv.insert(argv.end(), rest.begin(), rest.end());
    try {
      children.push_back(std::make_unique<ChildProcess>(c.name, argv, dir / (c.name + ".log")));
    } catch (const std::exception& e) {
      failure = e.what();
      break;
    }
    if (c.process->ends_session) plant = children.back().get();
    if (!o.quiet) {
      std::string cmd;
      for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
      Say("started " + c.name + " (pid " + std::to_string(children.back()->pid()) + "): " + cmd);
    }
    if (c.process->makes_port) {
      const auto timeout = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(session.startup_timeout_s));
      if (!WaitForPort(*children.back(), c.port, timeout)) {
        if (g_signal.load() != 0) break;  // the supervision loop reports the interruption
        failure = c.name + " (" + argv[0] + ") did not create " + c.port.string() + " within " +
                  FormatDouble(session.startup_timeout_s) + " s (startup_timeout_s)";
        if (const auto& st = children.back()->Poll(); st) {
          failure += ": it ended with " + st->Describe() + Meaning(*st);
        }
        failure += "; " + Tail(*children.back());
        break;
      }
      if (!o.quiet) Say(c.name + ": " + c.port.string() + " is there; starting the next process");
    }
  }

  const auto watchdog =
      t0 + std::chrono::duration_cast<Clock::duration>(
               std::chrono::duration<double>(WatchdogSeconds(session, duration_s)));
  auto next_progress = Clock::now() + kProgressPeriod;
  const auto print_progress = [&] {
    const Progress p = collector->progress();
    char line[256];
    std::snprintf(line, sizeof line,
                  "t=%.2f/%.2f s  ground_truth=%llu  deadline_misses=%llu  late_commands=%llu  "
                  "safe_state=%s",
                  p.last_t_s, duration_s, static_cast<unsigned long long>(p.ground_truth),
                  static_cast<unsigned long long>(p.deadline_misses),
                  static_cast<unsigned long long>(p.late_samples), p.safe_state ? "yes" : "no");
    Say(line);
  };
  while (failure.empty()) {
    if (const int sig = g_signal.load(); sig != 0) {
      end = End::kInterrupted;
      failure = "interrupted by " + SignalName(sig) + ": stopping every process";
      break;
    }
    bool done = false;
    for (auto& c : children) {
      const auto& st = c->Poll();
      if (!st) continue;
      if (c.get() == plant && st->ok()) {
        end = End::kPlantFinished;
        done = true;
      } else if (c.get() == plant || !st->ok()) {
        end = End::kFailed;
        failure =
            c->name() + " (" + c->argv()[0] + ") " +
            (c.get() == plant ? "failed" : "ended before the " + ender_component + " finished") +
            ": " + st->Describe() + Meaning(*st);
        if (c.get() == plant && session.controller.kind == "none") {
          failure += "; the controller is kind: none, so nothing answered wmr/sensor";
        }
        failure += "; " + Tail(*c);
        done = true;
      }
      if (done) break;
    }
    if (done) break;
    const auto now = Clock::now();
    if (now >= watchdog) {
      end = End::kWatchdog;
      failure = "watchdog: the session ran past its wall-clock bound of " +
                FormatDouble(WatchdogSeconds(session, duration_s)) +
                " s (startup_timeout_s + duration_s x " + (lockstep ? "2" : "1.5") +
                " + 30, or watchdog_s): stopping every process";
      for (const auto& c : children) {
        if (c->running()) failure += "\n  " + c->name() + " still running; " + Tail(*c);
      }
      break;
    }
    if (!o.quiet && now >= next_progress) {
      print_progress();
      next_progress += kProgressPeriod;
      if (next_progress < now) next_progress = now + kProgressPeriod;
    }
    std::this_thread::sleep_for(kSupervisePeriod);
  }
  if (!failure.empty()) Say(failure);

  // 6. Stop what still runs (the controller runs until told), reap everything.
  {
    std::vector<ChildProcess*> running;
    for (auto& c : children) running.push_back(c.get());
    StopAll(running, kStopGrace);
    for (auto& c : children) {
      if (c->killed_after_grace()) {
        Say(c->name() + " did not stop within " + std::to_string(kStopGrace.count()) +
            " s of SIGTERM: killed (SIGKILL)");
      }
    }
  }
  if (end == End::kPlantFinished && truth_source != TruthSource::kNone) {
    const auto drain_end = Clock::now() + kDrainAfterPlant;
    while (collector->ground_truth_count() < last_seq + 1 && Clock::now() < drain_end) {
      std::this_thread::sleep_for(10ms);
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!o.quiet) print_progress();

  // 7. The tables.
  const dds::EndpointCounts gt_counts = collector->ground_truth_counts();
  const dds::EndpointCounts cs_counts = collector->controller_state_counts();
  const std::map<std::string, HealthView> health = collector->health();
  const scoring::JoinResult join = scoring::JoinSamples(collector->TakeGroundTruth(),
                                                        collector->TakeControllerState(), last_seq);
  collector.reset();

  int rc = end == End::kInterrupted     ? kExitInterrupted
           : end == End::kPlantFinished ? kExitOk
                                        : kExitFailed;
  const auto fail = [&](const std::string& why) {
    Say(why);
    if (rc == kExitOk) rc = kExitFailed;
  };

  nlohmann::json j;
  const metrics::SummaryOptions summary_options = scoring::SummaryOptionsFor(scenario.plant);
  if (!join.rows.empty()) {
    j = metrics::ToJson(metrics::Summarize(join.rows, summary_options), summary_options);
    if (scenario.plant.sensor.source == model::ErrorSource::kPotentiometer) {
      j["convergence_observable"] = ObservableConvergence(join.rows, summary_options);
    }
  } else if (truth_source == TruthSource::kNone) {
    // A real robot: nothing measures its true state, so there is no table to score.
    j = nlohmann::json::object();
    if (!o.quiet) {
      Say("note: plant kind " + session.plant.kind +
          ": a real robot publishes no wmr/ground_truth; no samples.csv, and summary.json holds "
          "the processes, their stats and health only");
    }
  } else {
    j = nlohmann::json::object();
    fail("no ground-truth sample of robot " + std::to_string(session.robot_id) +
         " was received on wmr/ground_truth (domain " + std::to_string(session.domain_id) + ")");
  }
  j["session"] = {{"name", session.name},
                  {"file", o.session_file.string()},
                  {"scenario", session.scenario.string()},
                  {"scenario_name", scenario.name},
                  {"pacing", std::string(ToString(session.pacing))},
                  {"domain", session.domain_id},
                  {"robot_id", session.robot_id},
                  {"profiles", factory->profiles().file.string()}};
  double last_t = join.rows.empty() ? 0.0 : join.rows.back().t;
  if (session.recorder_enabled) {
    j["recording"] = (dir / (session.name + ".mcap")).string();
  }
  j["ground_truth_source"] = std::string{ToString(truth_source)};
  if (truth_source == TruthSource::kEmulator) {
    j["ground_truth_note"] =
        "wmr/ground_truth is the emulated robot's true state, published by wmr-board-sim "
        "--publish-truth for scoring only; a real robot has none. The controller saw only the "
        "board's SENSOR_REPORT (Eq. (40) from 10-bit potentiometers) through the bridge.";
  } else if (truth_source == TruthSource::kNone) {
    j["ground_truth_note"] = "a real robot: no wmr/ground_truth, so no samples.csv";
  }
  j["runner"] = {{"kind", "dds-session"},
                 {"wall_time_s", wall_s},
                 {"cpu_s", app::ProcessCpuSeconds().total()},
                 {"speed_vs_real_time", wall_s > 0 ? last_t / wall_s : 0.0},
                 {"end", std::string(ToString(end))}};
  nlohmann::json processes = nlohmann::json::object();
  for (const auto& c : components) {
    processes[c.name] = {
        {"component", c.component}, {"kind", c.spec->kind}, {"executable", c.executable.string()}};
    if (!c.port.empty()) processes[c.name]["port"] = c.port.string();
  }
  if (session.controller.kind == "none") processes["controller"] = {{"kind", "none"}};
  for (const auto& c : children) {
    nlohmann::json& p = processes[c->name()];
    p["command"] = c->argv();
    p["log"] = c->log().string();
    const auto& st = c->status();
    p["exit_code"] = st && !st->signaled ? nlohmann::json(st->code) : nlohmann::json(nullptr);
    p["signal"] =
        st && st->signaled ? nlohmann::json(SignalName(st->code)) : nlohmann::json(nullptr);
    p["killed_after_sigterm_timeout"] = c->killed_after_grace();
    p["stats"] = ReadStats(dir / (c->name() + ".stats.json"));
  }
  nlohmann::json health_json = nlohmann::json::object();
  for (const auto& [name, h] : health) {
    // Health is keyed by the process's own name (e.g. plant_server), not the component's.
    health_json[name] = {{"cycles", h.cycles},
                         {"deadline_misses", h.deadline_misses},
                         {"late_samples", h.late_samples},
                         {"message", h.message}};
  }
  std::uint64_t health_deadline = 0;
  std::uint64_t health_late = 0;
  for (const auto& [name, h] : health) {
    health_deadline += h.deadline_misses;
    health_late += h.late_samples;
  }
  const bool have_stats = std::any_of(children.begin(), children.end(), [&](const auto& c) {
    return processes[c->name()]["stats"].is_object();
  });
  j["processes"] = processes;
  j["health"] = health_json;
  j["dds"] = {
      {"ground_truth_expected", last_seq + 1},
      {"ground_truth_received", join.ground_truth_received},
      {"ground_truth_missing", join.ground_truth_missing},
      {"ground_truth_duplicates", join.ground_truth_duplicates},
      {"controller_state_received", join.rows.size() - join.controller_state_missing},
      {"controller_state_missing", join.controller_state_missing},
      {"deadline_misses", have_stats ? SumStat(processes, "deadline_misses") : health_deadline},
      {"late_commands", have_stats ? SumStat(processes, "late_commands") : health_late},
      {"safe_state_entries", SumStat(processes, "safe_state_entries")},
      {"counters_from", have_stats ? "stats-files" : "health"},
      {"launcher_readers",
       {{"ground_truth_samples_lost", gt_counts.samples_lost},
        {"ground_truth_samples_rejected", gt_counts.samples_rejected},
        {"controller_state_samples_lost", cs_counts.samples_lost},
        {"incompatible_qos", gt_counts.incompatible_qos + cs_counts.incompatible_qos}}}};

  if (end == End::kPlantFinished && truth_source != TruthSource::kNone &&
      join.ground_truth_missing > 0) {
    std::string seqs;
    for (auto s : join.missing_seqs) seqs += (seqs.empty() ? "" : ", ") + std::to_string(s);
    const std::string what =
        std::to_string(join.ground_truth_missing) + " of " + std::to_string(last_seq + 1) +
        " ground-truth samples missing (seq " + seqs +
        (join.ground_truth_missing > join.missing_seqs.size() ? ", ..." : "") + ")";
    if (lockstep) {
      fail("lockstep run incomplete: " + what);
    } else if (!o.quiet) {
      Say("note: " + what + " (realtime: counted, not an error)");
    }
  }

  try {
    if (!join.rows.empty()) {
      std::ofstream csv(dir / "samples.csv");
      metrics::WriteCsv(csv, join.rows);
      if (!csv) throw std::runtime_error("cannot write " + (dir / "samples.csv").string());
    }
    std::ofstream out(dir / "summary.json");
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + (dir / "summary.json").string());
  } catch (const std::exception& e) {
    Say(e.what());
    if (rc == kExitOk) rc = kExitFailed;
  }
  if (!o.quiet || rc != kExitOk) {
    Say(session.name + ": " + (rc == kExitOk ? "done" : "FAILED") + ": " +
        std::to_string(join.rows.size()) + " samples (" + FormatDouble(last_t) +
        " s of robot time) in " +
        FormatDouble(static_cast<double>(static_cast<long long>(wall_s * 10)) / 10) + " s; wrote " +
        dir.string());
  }
  return rc;
}

}  // namespace wmr::launcher
